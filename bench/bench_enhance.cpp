// The whole LiDAR enhancement (issue 6: mapping → splitting → template fitting → sculpting,
// lidar/enhance_pipeline.h) on synthetic scans, each stage beside Peethambaran & Wang 2017, Table 2
// (3.6 GHz CPU, minutes):
//   Fig. 15: 4736K points, 520 elements, 3 walls: map 0.874, split 69.05, fit 1.59, sculpt 3.068
//   Fig. 16:  410K points, 189 elements, 3 walls: map 0.169, split 7.395, fit 0.93, sculpt 1.115
// Our scans come from the synthetic scanner (src/algo/synth), generated in memory (not timed):
//   "fig15": a 72 × 24 m high-rise, 13 floors; 24 window columns in front, 8 on each side wall
//            (312 + 104 + 104 = 520 windows of 1.4 × 1.8 m), crossed mobile profilers so the side walls
//            are seen, ~4.7 M points, sigma 0.02 m;
//   "fig16": the five-floor 24 × 12 m grid building of the LiDAR tests with the paper's occluders
//            (a quarter of the front hidden), ~410 k points, 3 walls.
// Templates: the true window of each wall plus two decoys (0.8× and 1.2×). Baseline in the same run:
// one pass over the points computing their bounding box. Single core: taskset -c 0.
//
//   taskset -c 0 build/bench/bench_enhance [--quick]     (--quick: fig16 only)

#include "algo/lidar/enhance_pipeline.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "bench_timing.h"
#include "scenes/lidar_scenes.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

using namespace fenestra;
using namespace fenestra::bench;
using namespace fenestra::scenes;

namespace {


synth::BuildingSpec fig16Building() {
    synth::BuildingSpec b;
    b.name = "fig16";
    b.width = 24.0;
    b.depth = 12.0;
    b.floorHeights = {3.2, 3.2, 3.2, 3.2, 3.2};
    b.walls[0].grid = {6, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[1].grid = {3, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[2].grid = {6, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.walls[3].grid = {3, 1.4, 1.8, 0.7, 0.25, {}, {}};
    b.scanner.crossedProfiles = true;
    b.scanner.profileYawDeg = 35.0;
    b.scanner.extend = 14.0;
    return b;
}


struct Paper {
    const char* name;
    double points;
    int elements;
    double map, split, fit, sculpt;  // minutes
};

void runCase(const synth::BuildingSpec& spec, std::size_t points, synth::OccluderPreset occ, int walls, const Paper& paper) {
    synth::SynthSettings s;
    s.scan.targetPoints = points;
    s.scan.sigma = 0.02;
    s.occluders = occ;
    const auto t0 = std::chrono::steady_clock::now();
    const synth::SynthOutput out = synth::synthesize(spec, s);
    const double scanS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const FaceCode recess{SculptOp::Difference, 0.25, 0.0, SculptDirection::Into};
    const std::vector<CodedPlanarMesh> templates{rectangleTemplate("window", 1.4, 1.8, {recess}),
                                                 scaledTemplate(rectangleTemplate("window", 1.4, 1.8, {recess}), 0.8, 0.8, "window_x0.8"),
                                                 scaledTemplate(rectangleTemplate("window", 1.4, 1.8, {recess}), 1.2, 1.2, "window_x1.2")};
    lidar::EnhanceParams p;
    p.split.mapping.walls = walls;
    const double base = baselineMs(out.scan.cloud);
    const lidar::EnhanceResult r = lidar::runEnhance(out.scan.cloud, out.coarse, templates, p);
    std::size_t placed = 0, right = 0, truth = 0;
    for (const auto& w : r.placements)
        for (const auto& e : w) {
            ++placed;
            right += e.templateName == "window";
        }
    // The scanner drives along the front (wall 0); with crossed profilers it also sees the two side
    // walls (1 and 3): those are the walls mapped, the back wall (2) is never scanned.
    for (int w : {0, 1, 3}) truth += static_cast<std::size_t>(spec.walls[w].grid.columns) * spec.floorHeights.size();
    std::printf("\n%s: %zu points (scan generated in %.1f s, not timed), %zu wall(s) mapped, %zu of %zu windows of the scanned walls placed, %zu with the true template\n",
                spec.name.c_str(), out.scan.cloud.size(), scanS, r.split.walls.size(), placed, truth, right);
    // Per mapped wall, so a drop in "placed" shows whether floors, columns or the fitting lost it.
    for (std::size_t i = 0; i < r.split.walls.size() && i < r.placements.size(); ++i) {
        const lidar::FacadeGrid& g = r.split.walls[i].grid;
        int replicated = 0;
        for (const auto& f : g.floors) replicated += f.replicated ? 1 : 0;
        std::printf("  wall %zu: %.1f x %.1f m, %zu floors (%d replicated), %zu column lines, %zu placed\n", i, g.width, g.height,
                    g.floors.size(), replicated, g.columnLines.size(), r.placements[i].size());
    }
    std::printf("  sculpt: %zu boxes, %s; mesh %s\n", r.sculpted.stats.boxCount, r.sculpted.stats.path.c_str(), r.check.summary().c_str());
    std::printf("  %-8s %12s %14s %12s\n", "stage", "ours (s)", "paper (min)", "paper/ours");
    const std::pair<const char*, double> rows[] = {{"map", paper.map}, {"split", paper.split}, {"fit", paper.fit}, {"sculpt", paper.sculpt}};
    for (const auto& [stage, minutes] : rows)
        std::printf("  %-8s %12.3f %14.3f %12.0f\n", stage, r.seconds.at(stage), minutes, 60.0 * minutes / std::max(1e-9, r.seconds.at(stage)));
    std::printf("  %-8s %12.3f\n", "check", r.seconds.at("check"));
    std::printf("  %-8s %12.3f %14.3f   (paper: %.0fK points, %d elements)\n", "total", r.seconds.at("total"), paper.map + paper.split + paper.fit + paper.sculpt,
                paper.points, paper.elements);
    std::printf("  baseline: one bounding-box pass over the points %.2f ms; total = %.0f passes\n", base, 1e3 * r.seconds.at("total") / std::max(1e-9, base));
}

}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    std::printf("bench_enhance: mapping, splitting, fitting, sculpting (lidar/enhance_pipeline.h) beside Table 2 of Peethambaran & Wang 2017\n");
    runCase(fig16Building(), 410000, synth::OccluderPreset::Paper, 3, {"Fig. 16", 410, 189, 0.169, 7.395, 0.93, 1.115});
    if (!quick) runCase(fig15Building(), 4736000, synth::OccluderPreset::None, 3, {"Fig. 15", 4736, 520, 0.874, 69.05, 1.59, 3.068});
    return 0;
}
