// LiDAR façade pipeline speed (issue 5) beside Peethambaran & Wang 2017, Table 2 (3.6 GHz CPU):
// 4.7 million points mapped in 0.874 min and split in 69.05 min; 410 thousand in 0.169 and 7.395 min.
// Targets here: mapping + splitting of 4.7 M points under 10 s, 410 k under 1 s, single core
// (run with taskset -c 0). Scans come from the synthetic scanner (five-floor grid building, paper
// occluders: 25 % of wall 0 hidden, sigma 0.02 m), generated in memory; the scan time is not counted.
// Baseline in the same run: one pass over the points computing their bounding box, so the ratio says
// how many such passes the pipeline costs. Each size runs 3 times; the table shows the fastest run.
//
//   taskset -c 0 build/bench/bench_lidar [--quick]     (--quick: 410 k only)

#include "algo/lidar/lidar_pipeline.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

using namespace fenestra;

namespace {

synth::BuildingSpec gridBuilding() {
    synth::BuildingSpec b;
    b.name = "grid";
    b.width = 24.0;
    b.depth = 12.0;
    b.floorHeights = {3.2, 3.2, 3.2, 3.2, 3.2};
    b.walls[0].grid = {6, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[1].grid = {3, 1.2, 1.6, 0.8, 0.2, {}, {}};
    b.walls[2].grid = {6, 1.2, 1.6, 0.8, 0.2, {}, {}};
    b.walls[3].grid = {3, 1.2, 1.6, 0.8, 0.2, {}, {}};
    return b;
}

double baselineMs(const PointCloud& c) {
    const auto t = std::chrono::steady_clock::now();
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : c.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    if (lo.x > hi.x) std::printf("(empty)\n");  // keeps the loop from being optimised away
    return ms;
}

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    struct Case {
        const char* name;
        std::size_t points;
        double paperMapMin, paperSplitMin;
    };
    std::vector<Case> cases{{"410 k", 410000, 0.169, 7.395}};
    if (!quick) cases.push_back({"4.7 M", 4700000, 0.874, 69.05});
    std::printf("%-6s %9s | %10s %10s %10s %10s %10s %10s | %9s %9s | %11s %11s | %8s %7s\n", "case", "points", "segment", "mapping",
                "boundary", "horizontal", "vertical", "confidence", "map ms", "split ms", "paper map", "paper split", "baseline", "ratio");
    for (const Case& c : cases) {
        synth::SynthSettings s;
        s.scan.targetPoints = c.points;
        s.scan.sigma = 0.02;
        s.occluders = synth::OccluderPreset::Paper;
        const synth::SynthOutput out = synth::synthesize(gridBuilding(), s);
        const PointCloud& cloud = out.scan.cloud;
        std::map<std::string, double> best;
        double bestTotal = 1e300, base = 1e300;
        std::size_t floors = 0;
        for (int run = 0; run < 3; ++run) {
            base = std::min(base, baselineMs(cloud));
            const lidar::PipelineResult r = lidar::runFacadeSplit(cloud, out.coarse, lidar::PipelineParams{});
            floors = r.walls.empty() ? 0 : r.walls[0].grid.floors.size();
            if (r.ms.at("total") < bestTotal) {
                bestTotal = r.ms.at("total");
                best = r.ms;
            }
        }
        const double map = best["segmentation"] + best["mapping"];
        const double split = best["boundary"] + best["horizontal"] + best["vertical"] + best["confidence"];
        std::printf("%-6s %9zu | %10.1f %10.1f %10.1f %10.1f %10.1f %10.1f | %9.1f %9.1f | %9.0f s %9.0f s | %6.2f ms %6.0fx\n", c.name,
                    cloud.size(), best["segmentation"], best["mapping"], best["boundary"], best["horizontal"], best["vertical"],
                    best["confidence"], map, split, c.paperMapMin * 60, c.paperSplitMin * 60, base, bestTotal / std::max(base, 1e-9));
        std::printf("       total %.1f ms (%zu floors on wall 0); paper %.1f s -> speed-up %.0fx\n", bestTotal, floors,
                    (c.paperMapMin + c.paperSplitMin) * 60, (c.paperMapMin + c.paperSplitMin) * 60000 / bestTotal);
    }
    return 0;
}
