// LiDAR façade pipeline (issue 5) beside Peethambaran & Wang 2017, Table 2 (3.6 GHz CPU):
// 4.7 million points mapped in 0.874 min and split in 69.05 min; 410 thousand in 0.169 and 7.395 min.
// Targets here: mapping + splitting of 4.7 M points under 10 s, 410 k under 1 s, single core
// (run with taskset -c 0). Scans come from the synthetic scanner (five-floor grid building, paper
// occluders: 25 % of wall 0 hidden, sigma 0.02 m), generated in memory; the scan time is not counted.
// Baseline in the same run: one pass over the points computing their bounding box, so the ratio says
// how many such passes the pipeline costs. Each size and plane segmentation method runs 3 times; the
// table shows the fastest run.
//
// A second table scores the two plane segmentations (RANSAC, region growing) against labelled truth:
// the synthetic scanner's per-point labels (class wall, wall 0) and its wall plane, and the NUIST walls
// (../shared/data/nuist: wall_1.txt merged with its window and door files; the wall's own points are
// the truth, its plane their vertical least-squares fit). bench_lidar_cgal adds CGAL's shape detection.
//
// A third table: the "fig15" high-rise of bench_enhance (72 × 24 m, 13 floors of 3.2 m, 24 window
// columns in front and 8 on each side wall, crossed mobile profilers, no occluders, ~4.7 M points,
// sigma 0.02 m) mapped (k = 3 walls) and split once, every split sub-stage per wall, beside Table 2's
// 4.7 M points (Fig. 15: map 0.874 min, split 69.05 min). The target (map + split < 10 s)
// is for this scan too.
//
//   taskset -c 0 build/bench/bench_lidar [--quick | --fig15]   (--quick: 410 k only; --fig15: only the high-rise)

#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/plane_segmentation.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "io/point_cloud_io.h"
#include "bench_timing.h"
#include "scenes/lidar_scenes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

using namespace fenestra;
using namespace fenestra::bench;
using namespace fenestra::scenes;

namespace {




void runFig15() {
    synth::SynthSettings s;
    s.scan.targetPoints = 4736000;
    s.scan.sigma = 0.02;
    s.occluders = synth::OccluderPreset::None;
    const auto t0 = std::chrono::steady_clock::now();
    const synth::SynthOutput out = synth::synthesize(fig15Building(), s);
    const double scanS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PointCloud& cloud = out.scan.cloud;
    lidar::PipelineParams prm;
    prm.mapping.walls = 3;
    const double base = baselineMs(cloud);
    const lidar::PipelineResult r = lidar::runFacadeSplit(cloud, out.coarse, prm);
    std::printf("\nfig15 high-rise (bench_enhance's scan): %zu points (generated in %.1f s, not timed), %zu walls mapped, one run\n", cloud.size(), scanS,
                r.walls.size());
    std::printf("%-5s %9s %9s %7s %7s | %9s %7s %7s %7s | %7s %7s\n", "wall", "points", "size m", "floors", "columns", "boundary", "F(L_H)", "conf",
                "F(L_V)", "alpha", "bpts");
    for (std::size_t w = 0; w < r.walls.size(); ++w) {
        const lidar::FacadeGrid& g = r.walls[w].grid;
        std::printf("%-5zu %9zu %4.0fx%-4.0f %7zu %7zu | %9.1f %7.1f %7.1f %7.1f | %7.3f %7zu\n", w, r.walls[w].wall.points.size(), g.width, g.height,
                    g.floors.size(), g.columnLines.size(), g.ms.boundary, g.ms.horizontal, g.ms.confidence, g.ms.vertical, g.alpha, g.boundary.size());
    }
    const double map = r.ms.at("segmentation") + r.ms.at("mapping");
    const double split = r.ms.at("boundary") + r.ms.at("horizontal") + r.ms.at("vertical") + r.ms.at("confidence");
    std::printf("ms: segment %.1f, mapping %.1f, boundary %.1f, F(L_H) %.1f, conf %.1f, F(L_V)+replication %.1f\n", r.ms.at("segmentation"),
                r.ms.at("mapping"), r.ms.at("boundary"), r.ms.at("horizontal"), r.ms.at("confidence"), r.ms.at("vertical"));
    std::printf("map %.2f s (paper 0.874 min = %.1f s), split %.2f s (paper 69.05 min = %.0f s), map + split %.2f s (target < 10 s), total %.2f s\n",
                map / 1e3, 0.874 * 60, split / 1e3, 69.05 * 60, (map + split) / 1e3, r.ms.at("total") / 1e3);
    std::printf("baseline: one bounding-box pass %.2f ms; total = %.0f passes\n", base, r.ms.at("total") / std::max(base, 1e-9));
}



const lidar::SegmentationMethod kMethods[] = {lidar::SegmentationMethod::Ransac, lidar::SegmentationMethod::RegionGrowing};

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    if (argc > 1 && std::strcmp(argv[1], "--fig15") == 0) {
        runFig15();
        return 0;
    }

    // ---- plane segmentation quality and speed ----
    std::printf("Plane segmentation against labelled truth (fastest of 3 runs of detectVerticalPlanes)\n");
    std::printf("%-22s %9s %-15s | %8s %8s %9s %9s | %9s %5s\n", "scan", "points", "method", "recall", "purity", "normal", "offset",
                "ms", "segs");
    std::vector<LabelledScan> scans;
    scans.push_back(syntheticLabelledScan("synth 150k s=0.05", 150000, 0.05, synth::OccluderPreset::None));
    scans.push_back(syntheticLabelledScan("synth 410k paper occl", 410000, 0.02, synth::OccluderPreset::Paper));
    if (!quick) scans.push_back(syntheticLabelledScan("synth 4.7M paper occl", 4700000, 0.02, synth::OccluderPreset::Paper));
    for (const char* b : {"building_1", "building_2"}) {
        LabelledScan l;
        l.name = std::string("NUIST ") + b;
        if (nuistLabelledScan(std::filesystem::path(FENESTRA_SHARED_DATA) / "nuist" / b / "facade_1", l)) scans.push_back(std::move(l));
    }
    for (const LabelledScan& l : scans) {
        for (lidar::SegmentationMethod m : kMethods) {
            lidar::PlaneSegmentationParams p;
            p.method = m;
            std::vector<lidar::PlaneSegment> segs;
            double best = 1e300;
            for (int run = 0; run < 3; ++run) best = std::min(best, msOf([&] { segs = lidar::detectVerticalPlanes(l.cloud, p); }));
            const lidar::SegmentationScore s = lidar::scoreSegmentation(l.cloud, segs, l.normal, l.offset, l.wallPoints);
            std::printf("%-22s %9zu %-15s | %7.1f%% %7.1f%% %7.3f d %7.1f mm | %9.1f %5zu\n", l.name.c_str(), l.cloud.size(), lidar::toString(m),
                        100 * s.assignedShare, 100 * s.purity, s.normalErrorDeg, 1000 * s.offsetError, best, segs.size());
        }
    }
    std::printf("(recall: share of the wall's points in the segment holding most of them; purity: share of that segment's points\n"
                " that are the wall's; normal: angle to the truth normal; offset: segment plane to the truth plane at the wall's centroid)\n\n");

    // ---- pipeline stages beside Table 2 ----
    struct Case {
        const char* name;
        std::size_t points;
        double paperMapMin, paperSplitMin;
    };
    std::vector<Case> cases{{"410 k", 410000, 0.169, 7.395}};
    if (!quick) cases.push_back({"4.7 M", 4700000, 0.874, 69.05});
    std::printf("Pipeline stages, ms (fastest of 3), beside the paper's Table 2\n");
    std::printf("%-6s %9s %-15s | %8s %8s %9s %7s %7s %7s | %9s %9s | %9s %11s | %8s %7s\n", "case", "points", "segmentation", "segment",
                "mapping", "boundary", "F(L_H)", "F(L_V)", "conf", "map", "split", "paper map", "paper split", "baseline", "ratio");
    for (const Case& c : cases) {
        synth::SynthSettings s;
        s.scan.targetPoints = c.points;
        s.scan.sigma = 0.02;
        s.occluders = synth::OccluderPreset::Paper;
        const synth::SynthOutput out = synth::synthesize(gridBuilding(), s);
        const PointCloud& cloud = out.scan.cloud;
        for (lidar::SegmentationMethod m : kMethods) {
            std::map<std::string, double> best;
            double bestTotal = 1e300, base = 1e300;
            std::size_t floors = 0, columns = 0;
            lidar::PipelineParams prm;
            prm.segmentation.method = m;
            for (int run = 0; run < 3; ++run) {
                base = std::min(base, baselineMs(cloud));
                const lidar::PipelineResult r = lidar::runFacadeSplit(cloud, out.coarse, prm);
                floors = r.walls.empty() ? 0 : r.walls[0].grid.floors.size();
                columns = r.walls.empty() ? 0 : r.walls[0].grid.columnLines.size();
                if (r.ms.at("total") < bestTotal) {
                    bestTotal = r.ms.at("total");
                    best = r.ms;
                }
            }
            const double map = best["segmentation"] + best["mapping"];
            const double split = best["boundary"] + best["horizontal"] + best["vertical"] + best["confidence"];
            std::printf("%-6s %9zu %-15s | %8.1f %8.1f %9.1f %7.1f %7.1f %7.1f | %9.1f %9.1f | %7.1f s %9.1f s | %5.2f ms %6.0fx\n", c.name,
                        cloud.size(), lidar::toString(m), best["segmentation"], best["mapping"], best["boundary"], best["horizontal"],
                        best["vertical"], best["confidence"], map, split, c.paperMapMin * 60, c.paperSplitMin * 60, base,
                        bestTotal / std::max(base, 1e-9));
            std::printf("       total %.1f ms (%zu floors, %zu column lines on wall 0); paper %.1f s -> speed-up %.0fx\n", bestTotal, floors, columns,
                        (c.paperMapMin + c.paperSplitMin) * 60, (c.paperMapMin + c.paperSplitMin) * 60000 / bestTotal);
        }
    }
    if (!quick) runFig15();
    return 0;
}
