// Synthetic scanner throughput: points per second for about 50 k, 500 k and 5 M points of the
// default building with the paper occluders (single thread; run with taskset -c 0).
//
// BM_SynthTarget includes the pilot scans that choose the angular step for --points; BM_SynthFixedStep
// casts one pass at the step the target needs. The baseline BM_SynthPlainBox scans the same building
// without openings, balconies or occluders at the same step, so the ratio shows what the details cost.

#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "algo/synth/occlusion.h"
#include "algo/synth/synthetic_scanner.h"

#include <benchmark/benchmark.h>

#include <map>

using namespace fenestra::synth;

namespace {

BuildingSpec paperBuilding() {
    BuildingSpec s = defaultBuilding();
    applyOccluderPreset(s, OccluderPreset::Paper, 0.25, s.scanner.mode);
    return s;
}

BuildingSpec plainBox() {
    BuildingSpec s = defaultBuilding();
    for (auto& w : s.walls) w = WallSpec{};
    s.occluders.clear();
    return s;
}

double stepFor(std::size_t points) {
    static std::map<std::size_t, double> cache;
    if (auto it = cache.find(points); it != cache.end()) return it->second;
    ScanOptions o;
    o.targetPoints = points;
    return cache[points] = scanBuilding(paperBuilding(), o).angularStepDeg;
}

void run(benchmark::State& state, const BuildingSpec& spec, bool fixedStep) {
    const auto target = static_cast<std::size_t>(state.range(0));
    ScanOptions o;
    o.sigma = 0.02;
    if (fixedStep) {
        o.targetPoints = 0;
        o.angularStepDeg = stepFor(target);
    } else {
        o.targetPoints = target;
    }
    std::size_t points = 0, rays = 0;
    for (auto _ : state) {
        ScanResult r = scanBuilding(spec, o);
        points += r.cloud.size();
        rays += r.raysCast;
        benchmark::DoNotOptimize(r.cloud.positions.data());
    }
    state.counters["points/s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsRate);
    state.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
    state.counters["points"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kAvgIterations);
}

void BM_SynthTarget(benchmark::State& state) { run(state, paperBuilding(), false); }
void BM_SynthFixedStep(benchmark::State& state) { run(state, paperBuilding(), true); }
void BM_SynthPlainBox(benchmark::State& state) { run(state, plainBox(), true); }

}  // namespace

BENCHMARK(BM_SynthTarget)->Arg(50000)->Arg(500000)->Arg(5000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthFixedStep)->Arg(50000)->Arg(500000)->Arg(5000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthPlainBox)->Arg(50000)->Arg(500000)->Arg(5000000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
