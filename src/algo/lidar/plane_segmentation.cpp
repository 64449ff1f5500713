#include "algo/lidar/plane_segmentation.h"

#include "model/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace fenestra::lidar {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMinRegionCells = 30;
constexpr std::size_t kMinSegmentPoints = 30;

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// Running sums of the xy coordinates of a region's cell centroids: the vertical total-least-squares
// plane of a region is updated in O(1) per added cell (walls are vertical, so z carries no information
// about the plane and only noise would tilt it).
struct XySums {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    void add(const glm::dvec3& p) {
        n += 1;
        sx += p.x;
        sy += p.y;
        sxx += p.x * p.x;
        sxy += p.x * p.y;
        syy += p.y * p.y;
    }
    void add(const XySums& o) {
        n += o.n;
        sx += o.sx;
        sy += o.sy;
        sxx += o.sxx;
        sxy += o.sxy;
        syy += o.syy;
    }
    // Normal (horizontal, unit) and offset of the best vertical plane; `hint` fixes the normal's sign.
    void plane(const glm::dvec3& hint, glm::dvec3& nrm, double& d) const {
        const double cx = sx / n, cy = sy / n;
        const double a = sxx / n - cx * cx, b = sxy / n - cx * cy, c = syy / n - cy * cy;
        const double theta = 0.5 * std::atan2(2 * b, a - c);  // direction of the line in xy
        nrm = glm::dvec3(-std::sin(theta), std::cos(theta), 0.0);
        if (glm::dot(nrm, hint) < 0) nrm = -nrm;
        d = -(nrm.x * cx + nrm.y * cy);
    }
};

glm::dvec3 horizontal(const glm::dvec3& n) {
    const glm::dvec3 h(n.x, n.y, 0.0);
    const double l = glm::length(h);
    return l > 0 ? h / l : glm::dvec3(1, 0, 0);
}

}  // namespace

const char* toString(SegmentationMethod m) { return m == SegmentationMethod::RegionGrowing ? "region-growing" : "ransac"; }

SegmentationMethod segmentationMethodFromString(const std::string& s) {
    if (s == "ransac") return SegmentationMethod::Ransac;
    if (s == "region-growing") return SegmentationMethod::RegionGrowing;
    throw InvalidArgumentError("unknown plane segmentation method '" + s + "' (expected ransac or region-growing)");
}

namespace {

std::vector<PlaneSegment> regionGrowing(const PointCloud& cloud, const PlaneSegmentationParams& prm, bool adapt);

}  // namespace

std::vector<PlaneSegment> detectVerticalPlanesRegionGrowing(const PointCloud& cloud, const PlaneSegmentationParams& prm) {
    if (cloud.empty()) throw InvalidArgumentError("plane segmentation: the scan has no points");
    if (!(prm.voxel > 0) || prm.maxPlanes < 1 || prm.inlierTolerance < 0 || !(prm.growAngleDeg > 0) || prm.growDistance < 0 ||
        !(prm.growCurvature > 0) || prm.mergeAngleDeg < 0)
        throw InvalidArgumentError("plane segmentation: voxel, angles, curvature and plane count must be positive");
    return regionGrowing(cloud, prm, true);
}

namespace {

std::vector<PlaneSegment> regionGrowing(const PointCloud& cloud, const PlaneSegmentationParams& prm, bool adapt) {

    // ---- voxel grid: one centroid per occupied cell ----
    const std::size_t n = cloud.size();
    std::unordered_map<std::uint64_t, std::uint32_t> cellIndex;
    cellIndex.reserve(n / 4 + 16);
    std::vector<std::uint32_t> cellOfPoint(n);
    std::vector<glm::dvec3> sum;
    std::vector<std::uint32_t> count;
    std::vector<std::array<int, 3>> ijk;
    const double inv = 1.0 / prm.voxel;
    auto key = [](long i, long j, long k) {
        const auto q = [](long c) { return static_cast<std::uint64_t>(c + (1 << 20)) & 0x1FFFFF; };
        return q(i) | (q(j) << 21) | (q(k) << 42);
    };
    for (std::size_t p = 0; p < n; ++p) {
        const glm::vec3& v = cloud.positions[p];
        const long i = static_cast<long>(std::floor(v.x * inv)), j = static_cast<long>(std::floor(v.y * inv)),
                   k = static_cast<long>(std::floor(v.z * inv));
        auto [it, fresh] = cellIndex.try_emplace(key(i, j, k), static_cast<std::uint32_t>(sum.size()));
        if (fresh) {
            sum.emplace_back(0.0);
            count.push_back(0);
            ijk.push_back({static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)});
        }
        sum[it->second] += glm::dvec3(v);
        ++count[it->second];
        cellOfPoint[p] = it->second;
    }
    const std::size_t nc = sum.size();
    // Growing needs the cells of one surface to touch: on a sparse scan (the far top of a wall, a
    // 25 k-point wall of 200 m²) cells of 10 cm hold one point or none and break apart. So the cell
    // grows until the cells hold about kTargetPerCell points on average (a surface's count grows with
    // the square of the cell), at most 4 × the given voxel.
    constexpr double kTargetPerCell = 8.0;
    const double perCell = static_cast<double>(n) / static_cast<double>(nc);
    if (adapt && perCell < kTargetPerCell) {
        PlaneSegmentationParams coarser = prm;
        coarser.voxel = prm.voxel * std::min(4.0, std::sqrt(kTargetPerCell / perCell));
        if (prm.growDistance <= 0) coarser.growDistance = 1.5 * prm.voxel;  // the band is about noise, not cell size
        return regionGrowing(cloud, coarser, false);
    }
    std::vector<glm::dvec3> centroid(nc);
    for (std::size_t c = 0; c < nc; ++c) centroid[c] = sum[c] / static_cast<double>(count[c]);

    // ---- 26-neighbourhoods (CSR) ----
    std::vector<std::uint32_t> nbStart(nc + 1, 0), nb;
    nb.reserve(nc * 12);
    for (std::size_t c = 0; c < nc; ++c) {
        nbStart[c] = static_cast<std::uint32_t>(nb.size());
        const auto& a = ijk[c];
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    if (!dx && !dy && !dz) continue;
                    const auto it = cellIndex.find(key(a[0] + dx, a[1] + dy, a[2] + dz));
                    if (it != cellIndex.end()) nb.push_back(it->second);
                }
    }
    nbStart[nc] = static_cast<std::uint32_t>(nb.size());

    // ---- normals and curvature by local PCA of the neighbouring centroids ----
    const double sinTilt = std::sin(prm.maxTiltDeg * kPi / 180.0);
    std::vector<glm::dvec3> normal(nc, glm::dvec3(0, 0, 1));
    std::vector<float> curvature(nc, 1.0f);
    std::vector<char> candidate(nc, 0);
    for (std::size_t c = 0; c < nc; ++c) {
        const std::uint32_t b = nbStart[c], e = nbStart[c + 1];
        if (e - b < 3) continue;
        Eigen::Vector3d mean = Eigen::Vector3d(centroid[c].x, centroid[c].y, centroid[c].z);
        for (std::uint32_t q = b; q < e; ++q) mean += Eigen::Vector3d(centroid[nb[q]].x, centroid[nb[q]].y, centroid[nb[q]].z);
        mean /= static_cast<double>(e - b + 1);
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        auto acc = [&](const glm::dvec3& p) {
            const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
            cov += d * d.transpose();
        };
        acc(centroid[c]);
        for (std::uint32_t q = b; q < e; ++q) acc(centroid[nb[q]]);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
        es.computeDirect(cov);
        const Eigen::Vector3d ev = es.eigenvalues();
        const double tot = ev.sum();
        if (!(tot > 0)) continue;
        const Eigen::Vector3d nv = es.eigenvectors().col(0);
        normal[c] = glm::dvec3(nv.x(), nv.y(), nv.z());
        curvature[c] = static_cast<float>(std::max(0.0, ev[0]) / tot);
        // A line of cells (an edge) has two small eigenvalues: its normal is arbitrary, so not a seed.
        candidate[c] = std::abs(normal[c].z) < sinTilt && curvature[c] < prm.growCurvature && ev[1] > 0.1 * ev[2];
    }

    // ---- region growing, flattest seed first ----
    std::vector<std::uint32_t> order;
    for (std::uint32_t c = 0; c < nc; ++c)
        if (candidate[c]) order.push_back(c);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return curvature[a] < curvature[b] || (curvature[a] == curvature[b] && a < b); });
    const double cosGrow = std::cos(prm.growAngleDeg * kPi / 180.0);
    const double growDist = prm.growDistance > 0 ? prm.growDistance : 1.5 * prm.voxel;
    std::vector<int> region(nc, -1);
    struct Region {
        std::vector<std::uint32_t> cells;
        XySums sums;
        glm::dvec3 n{1, 0, 0};
        double d = 0;
    };
    std::vector<Region> regions;
    std::vector<std::uint32_t> queue;
    int tried = 0;
    for (std::uint32_t seed : order) {
        if (region[seed] != -1) continue;
        Region r;
        r.n = horizontal(normal[seed]);
        r.d = -glm::dot(r.n, centroid[seed]);
        const int id = static_cast<int>(regions.size());
        const int mark = -2 - tried++;  // provisional label while growing
        queue.assign(1, seed);
        region[seed] = mark;
        std::size_t head = 0;
        double nextRefit = 8;
        while (head < queue.size()) {
            const std::uint32_t c = queue[head++];
            r.sums.add(centroid[c]);
            if (r.sums.n >= nextRefit) {  // refit at doubling sizes: O(1) amortised, stable early on
                r.sums.plane(r.n, r.n, r.d);
                nextRefit *= 2;
            }
            for (std::uint32_t q = nbStart[c]; q < nbStart[c + 1]; ++q) {
                const std::uint32_t m = nb[q];
                if (region[m] != -1 || !candidate[m]) continue;
                if (std::abs(glm::dot(horizontal(normal[m]), r.n)) < cosGrow) continue;
                if (std::abs(glm::dot(r.n, centroid[m]) + r.d) > growDist) continue;
                region[m] = mark;
                queue.push_back(m);
            }
        }
        if (queue.size() >= kMinRegionCells) {
            r.cells = queue;
            r.sums.plane(r.n, r.n, r.d);
            for (std::uint32_t c : r.cells) region[c] = id;
            regions.push_back(std::move(r));
        }
        // Small regions keep their provisional (negative) label: they are not re-grown from another seed.
    }
    if (regions.empty()) return {};

    // ---- merge regions on one plane (a wall cut into pieces by windows, doors and occluders) ----
    std::sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) { return a.cells.size() > b.cells.size(); });
    // Merge test on the spread of the centroids about their plane (robust σ): two pieces of one wall
    // lie within a few of those of each other's plane, a parallel wall a window reveal behind does not.
    auto centroidSpread = [&](const Region& r) {
        std::vector<double> res;
        res.reserve(r.cells.size());
        for (std::uint32_t c : r.cells) res.push_back(std::abs(glm::dot(r.n, centroid[c]) + r.d));
        return 1.4826 * median(res);
    };
    const double cosMerge = std::cos(prm.mergeAngleDeg * kPi / 180.0);
    std::vector<int> into(regions.size(), -1);
    std::vector<double> centroidSigma(regions.size());
    for (std::size_t i = 0; i < regions.size(); ++i) centroidSigma[i] = centroidSpread(regions[i]);
    for (std::size_t i = 0; i < regions.size(); ++i) {
        if (into[i] >= 0) continue;
        for (std::size_t j = i + 1; j < regions.size(); ++j) {
            if (into[j] >= 0) continue;
            if (std::abs(glm::dot(regions[i].n, regions[j].n)) < cosMerge) continue;
            const double cj = std::abs(glm::dot(regions[i].n, glm::dvec3(regions[j].sums.sx / regions[j].sums.n, regions[j].sums.sy / regions[j].sums.n, 0.0)) + regions[i].d);
            if (cj > std::max(0.05, 3.0 * std::max(centroidSigma[i], centroidSigma[j]))) continue;
            into[j] = static_cast<int>(i);
            regions[i].sums.add(regions[j].sums);
            regions[i].cells.insert(regions[i].cells.end(), regions[j].cells.begin(), regions[j].cells.end());
        }
        regions[i].sums.plane(regions[i].n, regions[i].n, regions[i].d);
    }
    std::vector<Region> planes;
    for (std::size_t i = 0; i < regions.size(); ++i)
        if (into[i] < 0) planes.push_back(std::move(regions[i]));
    std::sort(planes.begin(), planes.end(), [](const Region& a, const Region& b) { return a.cells.size() > b.cells.size(); });
    if (static_cast<int>(planes.size()) > prm.maxPlanes) planes.resize(static_cast<std::size_t>(prm.maxPlanes));

    // ---- cell labels, grown by one cell (edge cells next to windows are not planar but hold wall
    // points), then the points within each plane's band ----
    std::vector<int> label(nc, -1);
    for (std::size_t s = 0; s < planes.size(); ++s)
        for (std::uint32_t c : planes[s].cells) label[c] = static_cast<int>(s);
    // The band: 3 × the robust σ of the point residuals of the plane's own cells.
    std::vector<std::vector<double>> res(planes.size());
    {
        std::vector<std::size_t> pts(planes.size(), 0);
        for (std::size_t c = 0; c < nc; ++c)
            if (label[c] >= 0) pts[static_cast<std::size_t>(label[c])] += count[c];
        std::vector<std::size_t> stride(planes.size()), seen(planes.size(), 0);
        for (std::size_t s = 0; s < planes.size(); ++s) stride[s] = std::max<std::size_t>(1, pts[s] / 20000);
        for (std::size_t p = 0; p < n; ++p) {
            const int s = label[cellOfPoint[p]];
            if (s < 0 || seen[static_cast<std::size_t>(s)]++ % stride[static_cast<std::size_t>(s)]) continue;
            res[static_cast<std::size_t>(s)].push_back(std::abs(glm::dot(planes[s].n, glm::dvec3(cloud.positions[p])) + planes[s].d));
        }
    }
    std::vector<double> tol(planes.size());
    for (std::size_t s = 0; s < planes.size(); ++s)
        tol[s] = prm.inlierTolerance > 0 ? prm.inlierTolerance : std::clamp(3.0 * 1.4826 * median(res[s]), 0.05, 0.3);
    std::vector<int> grown = label;
    for (std::size_t c = 0; c < nc; ++c) {
        if (label[c] >= 0) continue;
        int best = -1;
        for (std::uint32_t q = nbStart[c]; q < nbStart[c + 1]; ++q) {
            const int s = label[nb[q]];
            if (s >= 0 && (best < 0 || s < best)) best = s;  // lower index = larger plane
        }
        grown[c] = best;
    }
    std::vector<PlaneSegment> segs(planes.size());
    for (std::size_t s = 0; s < planes.size(); ++s) {
        segs[s].normal = planes[s].n;
        segs[s].offset = planes[s].d;
        segs[s].tolerance = tol[s];
    }
    for (std::size_t p = 0; p < n; ++p) {
        const int s = grown[cellOfPoint[p]];
        if (s < 0) continue;
        if (std::abs(glm::dot(planes[s].n, glm::dvec3(cloud.positions[p])) + planes[s].d) <= tol[s])
            segs[static_cast<std::size_t>(s)].points.push_back(static_cast<std::uint32_t>(p));
    }
    std::stable_sort(segs.begin(), segs.end(), [](const PlaneSegment& a, const PlaneSegment& b) { return a.points.size() > b.points.size(); });
    while (!segs.empty() && segs.back().points.size() < kMinSegmentPoints) segs.pop_back();
    return segs;
}

}  // namespace

SegmentationScore scoreSegmentation(const PointCloud& cloud, const std::vector<PlaneSegment>& segments, const glm::dvec3& truthNormal,
                                    double truthOffset, const std::vector<std::uint32_t>& truthPoints) {
    SegmentationScore sc;
    if (truthPoints.empty()) return sc;
    std::vector<char> isTruth(cloud.size(), 0);
    glm::dvec3 c(0.0);
    for (std::uint32_t i : truthPoints) {
        isTruth[i] = 1;
        c += glm::dvec3(cloud.positions[i]);
    }
    c /= static_cast<double>(truthPoints.size());
    std::size_t best = 0;
    for (std::size_t s = 0; s < segments.size(); ++s) {
        std::size_t k = 0;
        for (std::uint32_t i : segments[s].points) k += isTruth[i];
        if (k > best) {
            best = k;
            sc.segment = static_cast<int>(s);
        }
    }
    if (sc.segment < 0) return sc;
    const PlaneSegment& seg = segments[static_cast<std::size_t>(sc.segment)];
    sc.assignedShare = static_cast<double>(best) / static_cast<double>(truthPoints.size());
    sc.purity = static_cast<double>(best) / static_cast<double>(seg.points.size());
    sc.normalErrorDeg = std::acos(std::clamp(std::abs(glm::dot(seg.normal, truthNormal)), 0.0, 1.0)) * 180.0 / kPi;
    // The truth plane's point nearest to the truth points' centroid, measured against the segment.
    const glm::dvec3 onTruth = c - (glm::dot(truthNormal, c) + truthOffset) * truthNormal;
    sc.offsetError = std::abs(glm::dot(seg.normal, onTruth) + seg.offset);
    return sc;
}

}  // namespace fenestra::lidar
