// bench_lidar_cgal: CGAL's shape detection (Efficient RANSAC and region growing on point sets) beside
// Fenestra's two plane segmentations (lidar::detectVerticalPlanes: sequential RANSAC, region growing)
// on the same labelled scans and in the same run: share of the wall's points in its segment (recall),
// purity, normal and offset error against the truth plane, and time, single core. The only CGAL
// translation unit of the LiDAR benchmarks (~90 s to compile); CGAL is not in the library's
// segmentation because it did not win (docs/lidar_facade_split.md has the table).
//
// For a like-for-like input the CGAL methods run on the same 10 cm voxel centroids as ours (normals by
// CGAL::pca_estimate_normals, k = 12, counted in the time); a detected near-vertical plane (normal within
// 10 degrees of horizontal) then takes the original points of its voxels within 3 robust sigma
// (0.05 ... 0.3 m), as ours do, and region-growing pieces on one plane (3 degrees, 5 cm) are merged, as
// ours are. --full also runs Efficient RANSAC on all points of the 410 k scan.
//
//   taskset -c 0 build/bench/bench_lidar_cgal [--quick] [--full]

#include "algo/lidar/plane_segmentation.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "io/point_cloud_io.h"
#include "bench_timing.h"
#include "scenes/lidar_scenes.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Shape_detection/Efficient_RANSAC.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing.h>
#include <CGAL/Shape_detection/Region_growing/Region_growing_on_point_set.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

using namespace fenestra;
using namespace fenestra::bench;
using namespace fenestra::scenes;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Pwn = std::pair<Kernel::Point_3, Kernel::Vector_3>;
using PwnVector = std::vector<Pwn>;
using PointMap = CGAL::First_of_pair_property_map<Pwn>;
using NormalMap = CGAL::Second_of_pair_property_map<Pwn>;
using RansacTraits = CGAL::Shape_detection::Efficient_RANSAC_traits<Kernel, PwnVector, PointMap, NormalMap>;
using EfficientRansac = CGAL::Shape_detection::Efficient_RANSAC<RansacTraits>;
using RansacPlane = CGAL::Shape_detection::Plane<RansacTraits>;
namespace RG = CGAL::Shape_detection::Point_set;
using NeighborQuery = RG::K_neighbor_query<Kernel, PwnVector, PointMap>;
using PlaneRegion = RG::Least_squares_plane_fit_region<Kernel, PwnVector, PointMap, NormalMap>;
using PlaneSorting = RG::Least_squares_plane_fit_sorting<Kernel, PwnVector, NeighborQuery, PointMap>;
using RegionGrowing = CGAL::Shape_detection::Region_growing<PwnVector, NeighborQuery, PlaneRegion, typename PlaneSorting::Seed_map>;

constexpr double kPi = 3.14159265358979323846;



// Voxel centroids (the same 10 cm grid as lidar::detectVerticalPlanes) and the cell of every point.
struct Voxels {
    std::vector<glm::dvec3> centroid;
    std::vector<std::uint32_t> cellOfPoint;
};

Voxels voxelize(const PointCloud& c, double voxel) {
    Voxels v;
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    index.reserve(c.size() / 4 + 16);
    std::vector<std::uint32_t> count;
    v.cellOfPoint.resize(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        const glm::vec3& p = c.positions[i];
        const auto q = [&](float x) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / voxel)) + (1 << 20)) & 0x1FFFFF; };
        auto [it, fresh] = index.try_emplace(q(p.x) | (q(p.y) << 21) | (q(p.z) << 42), static_cast<std::uint32_t>(v.centroid.size()));
        if (fresh) {
            v.centroid.emplace_back(0.0);
            count.push_back(0);
        }
        v.centroid[it->second] += glm::dvec3(p);
        ++count[it->second];
        v.cellOfPoint[i] = it->second;
    }
    for (std::size_t k = 0; k < v.centroid.size(); ++k) v.centroid[k] /= static_cast<double>(count[k]);
    return v;
}

struct RawPlane {
    glm::dvec3 n;
    double d;
    std::vector<std::size_t> items;  // indices into the CGAL input
};

// PCA plane of some centroids.
bool fitPlane(const PwnVector& pts, const std::vector<std::size_t>& items, glm::dvec3& n, double& d) {
    if (items.size() < 3) return false;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (auto i : items) m += Eigen::Vector3d(pts[i].first.x(), pts[i].first.y(), pts[i].first.z());
    m /= static_cast<double>(items.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (auto i : items) {
        const Eigen::Vector3d q = Eigen::Vector3d(pts[i].first.x(), pts[i].first.y(), pts[i].first.z()) - m;
        cov += q * q.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Eigen::Vector3d v = es.eigenvectors().col(0);
    n = glm::dvec3(v.x(), v.y(), v.z());
    d = -n.x * m.x() - n.y * m.y() - n.z * m.z();
    return true;
}

// Near-vertical planes of centroid items → segments of original points (band from the point residuals).
std::vector<lidar::PlaneSegment> toSegments(const PointCloud& cloud, const std::vector<std::uint32_t>& cellOfPoint, std::size_t cells,
                                            std::vector<RawPlane> planes, bool mergeCoplanar) {
    const double sinTilt = std::sin(10.0 * kPi / 180.0);
    planes.erase(std::remove_if(planes.begin(), planes.end(), [&](const RawPlane& p) { return std::abs(p.n.z) >= sinTilt; }), planes.end());
    std::sort(planes.begin(), planes.end(), [](const RawPlane& a, const RawPlane& b) { return a.items.size() > b.items.size(); });
    if (mergeCoplanar) {
        std::vector<RawPlane> merged;
        for (RawPlane& p : planes) {
            bool done = false;
            for (RawPlane& m : merged) {
                if (std::abs(glm::dot(m.n, p.n)) < std::cos(3.0 * kPi / 180.0)) continue;
                // offset of p's plane from m's, at p's first item's centroid would need the points; use the d's
                const double dp = glm::dot(m.n, p.n) > 0 ? p.d : -p.d;
                if (std::abs(dp - m.d) > 0.05) continue;
                m.items.insert(m.items.end(), p.items.begin(), p.items.end());
                done = true;
                break;
            }
            if (!done) merged.push_back(std::move(p));
        }
        planes = std::move(merged);
    }
    std::vector<int> label(cells, -1);
    for (std::size_t s = 0; s < planes.size(); ++s)
        for (auto i : planes[s].items)
            if (label[i] < 0) label[i] = static_cast<int>(s);
    std::vector<std::vector<double>> res(planes.size());
    for (std::size_t p = 0; p < cloud.size(); ++p) {
        const int s = label[cellOfPoint[p]];
        if (s >= 0 && res[static_cast<std::size_t>(s)].size() < 200000)
            res[static_cast<std::size_t>(s)].push_back(std::abs(glm::dot(planes[s].n, glm::dvec3(cloud.positions[p])) + planes[s].d));
    }
    std::vector<lidar::PlaneSegment> segs(planes.size());
    for (std::size_t s = 0; s < planes.size(); ++s) {
        std::vector<double>& r = res[s];
        double med = 0;
        if (!r.empty()) {
            std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
            med = r[r.size() / 2];
        }
        segs[s].normal = planes[s].n;
        segs[s].offset = planes[s].d;
        segs[s].tolerance = std::clamp(3.0 * 1.4826 * med, 0.05, 0.3);
    }
    for (std::size_t p = 0; p < cloud.size(); ++p) {
        const int s = label[cellOfPoint[p]];
        if (s >= 0 && std::abs(glm::dot(segs[s].normal, glm::dvec3(cloud.positions[p])) + segs[s].offset) <= segs[s].tolerance)
            segs[static_cast<std::size_t>(s)].points.push_back(static_cast<std::uint32_t>(p));
    }
    std::stable_sort(segs.begin(), segs.end(), [](const lidar::PlaneSegment& a, const lidar::PlaneSegment& b) { return a.points.size() > b.points.size(); });
    return segs;
}

PwnVector withNormals(const std::vector<glm::dvec3>& pts) {
    PwnVector v;
    v.reserve(pts.size());
    for (const auto& p : pts) v.push_back({Kernel::Point_3(p.x, p.y, p.z), Kernel::Vector_3(0, 0, 1)});
    CGAL::pca_estimate_normals<CGAL::Sequential_tag>(v, 12, CGAL::parameters::point_map(PointMap()).normal_map(NormalMap()));
    return v;
}

std::vector<lidar::PlaneSegment> cgalEfficientRansac(const PointCloud& cloud, const std::vector<glm::dvec3>& pts,
                                                     const std::vector<std::uint32_t>& cellOfPoint, double epsilon, double clusterEpsilon) {
    PwnVector v = withNormals(pts);
    EfficientRansac ransac;
    ransac.set_input(v);
    ransac.add_shape_factory<RansacPlane>();
    EfficientRansac::Parameters prm;
    prm.probability = 0.01;
    prm.min_points = 30;
    prm.epsilon = epsilon;
    prm.cluster_epsilon = clusterEpsilon;
    prm.normal_threshold = std::cos(20.0 * kPi / 180.0);
    ransac.detect(prm);
    std::vector<RawPlane> planes;
    for (const auto& shape : ransac.shapes()) {
        const auto* pl = dynamic_cast<const RansacPlane*>(shape.get());
        if (!pl) continue;
        RawPlane r;
        const Kernel::Vector_3 n = pl->plane_normal();
        const double len = std::sqrt(CGAL::to_double(n.squared_length()));
        r.n = glm::dvec3(CGAL::to_double(n.x()), CGAL::to_double(n.y()), CGAL::to_double(n.z())) / len;
        r.d = CGAL::to_double(pl->d()) / len;
        r.items.assign(shape->indices_of_assigned_points().begin(), shape->indices_of_assigned_points().end());
        planes.push_back(std::move(r));
    }
    return toSegments(cloud, cellOfPoint, pts.size(), std::move(planes), false);
}

std::vector<lidar::PlaneSegment> cgalRegionGrowing(const PointCloud& cloud, const std::vector<glm::dvec3>& pts,
                                                   const std::vector<std::uint32_t>& cellOfPoint) {
    PwnVector v = withNormals(pts);
    NeighborQuery nq(v, 12, PointMap());
    PlaneRegion region(v, 0.15, 20.0, 30, PointMap(), NormalMap());
    PlaneSorting sorting(v, nq, PointMap());
    sorting.sort();
    RegionGrowing rg(v, nq, region, sorting.seed_map());
    std::vector<std::vector<std::size_t>> regions;
    rg.detect(std::back_inserter(regions));
    std::vector<RawPlane> planes;
    for (auto& items : regions) {
        RawPlane r;
        if (!fitPlane(v, items, r.n, r.d)) continue;
        r.items = std::move(items);
        planes.push_back(std::move(r));
    }
    return toSegments(cloud, cellOfPoint, pts.size(), std::move(planes), true);
}

}  // namespace

int main(int argc, char** argv) {
    bool quick = false, full = false;
    for (int i = 1; i < argc; ++i) {
        quick = quick || std::strcmp(argv[i], "--quick") == 0;
        full = full || std::strcmp(argv[i], "--full") == 0;
    }
    std::vector<LabelledScan> scans;
    scans.push_back(syntheticLabelledScan("synth 150k s=0.05", 150000, 0.05, synth::OccluderPreset::None));
    scans.push_back(syntheticLabelledScan("synth 410k paper occl", 410000, 0.02, synth::OccluderPreset::Paper));
    if (!quick) scans.push_back(syntheticLabelledScan("synth 4.7M paper occl", 4700000, 0.02, synth::OccluderPreset::Paper));
    for (const char* b : {"building_1", "building_2"}) {
        LabelledScan l;
        l.name = std::string("NUIST ") + b;
        if (nuistLabelledScan(std::filesystem::path(FENESTRA_SHARED_DATA) / "nuist" / b / "facade_1", l)) scans.push_back(std::move(l));
    }
    std::printf("%-22s %9s %-24s | %8s %8s %9s %10s | %9s %5s\n", "scan", "points", "method", "recall", "purity", "normal", "offset", "ms",
                "segs");
    for (const LabelledScan& l : scans) {
        const int runs = l.cloud.size() > 1000000 ? 1 : 2;
        auto row = [&](const char* name, const std::function<std::vector<lidar::PlaneSegment>()>& f) {
            std::vector<lidar::PlaneSegment> segs;
            double best = 1e300;
            for (int r = 0; r < runs; ++r) best = std::min(best, msOf([&] { segs = f(); }));
            const lidar::SegmentationScore s = lidar::scoreSegmentation(l.cloud, segs, l.normal, l.offset, l.wallPoints);
            std::printf("%-22s %9zu %-24s | %7.1f%% %7.1f%% %7.3f d %7.1f mm | %9.1f %5zu\n", l.name.c_str(), l.cloud.size(), name,
                        100 * s.assignedShare, 100 * s.purity, s.normalErrorDeg, 1000 * s.offsetError, best, segs.size());
            std::fflush(stdout);
        };
        for (lidar::SegmentationMethod m : {lidar::SegmentationMethod::Ransac, lidar::SegmentationMethod::RegionGrowing}) {
            lidar::PlaneSegmentationParams p;
            p.method = m;
            row((std::string("fenestra ") + lidar::toString(m)).c_str(), [&] { return lidar::detectVerticalPlanes(l.cloud, p); });
        }
        row("CGAL Efficient_RANSAC", [&] {
            const Voxels v = voxelize(l.cloud, 0.1);
            return cgalEfficientRansac(l.cloud, v.centroid, v.cellOfPoint, 0.05, 0.25);
        });
        row("CGAL Region_growing", [&] {
            const Voxels v = voxelize(l.cloud, 0.1);
            return cgalRegionGrowing(l.cloud, v.centroid, v.cellOfPoint);
        });
        if (full && l.cloud.size() > 300000 && l.cloud.size() < 1000000)
            row("CGAL Eff_RANSAC all pts", [&] {
                std::vector<glm::dvec3> all(l.cloud.size());
                std::vector<std::uint32_t> self(l.cloud.size());
                for (std::size_t i = 0; i < all.size(); ++i) {
                    all[i] = glm::dvec3(l.cloud.positions[i]);
                    self[i] = static_cast<std::uint32_t>(i);
                }
                return cgalEfficientRansac(l.cloud, all, self, 0.03, 0.1);
            });
    }
    std::printf("(recall: share of the wall's points in the segment holding most of them; purity: share of that segment's points\n"
                " that are the wall's; normal: angle to the truth normal; offset: segment plane to the truth plane at the wall's centroid)\n");
    return 0;
}
