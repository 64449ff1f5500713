// Embree picking on a synthetic street scan of ~4.7 M points (issue 4: BVH under 2.5 s, a pick
// under 1 ms median). Prints a table; run single-core: taskset -c 0 ./bench_picking [points].
//
// Rows: the synthetic scanner (for scale), the spacing estimate that sizes the spheres, filling the
// Embree buffers, the BVH build at low quality (what the studio uses) and at medium quality (the
// baseline in the same run), then 1,000 picks of random cloud points from random eye positions in
// front of the façade, and 1,000 pickAt() calls into empty sky with a 6 px radius (the worst case:
// every ring is cast).

#include "algo/scan_tools.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/synthetic_scanner.h"
#include "render/embree_picking.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <thread>
#include <vector>

using namespace fenestra;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Stats {
    double median = 0, p95 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return {v[v.size() / 2], v[v.size() * 95 / 100], v.back()};
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t target = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 4700000;
    std::printf("bench_picking: Embree %s build, single thread (Embree threads=1)\n", "3");

    auto t0 = Clock::now();
    synth::ScanOptions so;
    so.targetPoints = target;
    so.sigma = 0.01;
    auto cloud = std::make_shared<PointCloud>(synth::scanBuilding(synth::defaultBuilding(), so).cloud);
    const double tSynth = since(t0);
    std::printf("%-44s %10zu points %9.3f s\n", "synthetic scan (default building)", cloud->size(), tSynth);

    t0 = Clock::now();
    const double spacing = estimatePointSpacing(*cloud, 4, 1000);
    std::printf("%-44s %10.4f m     %9.3f s\n", "spacing (median 4th-NN distance, 1000 samples)", spacing, since(t0));

    double lowBuild = 0.0;
    std::unique_ptr<render::PickingScene> scene;
    for (bool fast : {false, true}) {
        auto s = std::make_unique<render::PickingScene>(render::PickingOptions{1, fast});
        t0 = Clock::now();
        s->addPoints(1, cloud, static_cast<float>(0.5 * spacing));
        const double tFill = since(t0);
        t0 = Clock::now();
        s->buildAsync();  // as the studio does; the main thread polls progress
        int polls = 0;
        while (!s->ready()) {
            ++polls;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        s->wait();
        const double tBuild = since(t0);
        std::printf("%-44s %9.3f s fill + %6.3f s BVH = %6.3f s  (%d progress polls)\n",
                    fast ? "BVH build, low quality (studio)" : "BVH build, medium quality (baseline)", tFill, tBuild,
                    tFill + tBuild, polls);
        if (fast) {
            lowBuild = tFill + tBuild;
            scene = std::move(s);
        }
    }

    // Picks of random cloud points from eyes 5–30 m in front of them (street side, -y) and above.
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::size_t> anyPoint(0, cloud->size() - 1);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    std::vector<double> times;
    std::size_t hits = 0, exact = 0, near = 0;
    for (int i = 0; i < 1000; ++i) {
        const glm::dvec3 aim = cloud->world(anyPoint(rng));
        const glm::dvec3 eye = aim + glm::dvec3(uni(rng) * 10.0, -5.0 - 12.5 * (uni(rng) + 1.0), 1.5 + uni(rng));
        render::PickRay ray;
        ray.origin = eye;
        ray.direction = glm::normalize(aim - eye);
        const auto tp = Clock::now();
        const render::PickResult r = scene->pick(ray);
        times.push_back(since(tp) * 1e3);
        if (r.hit) {
            ++hits;
            if (glm::length(r.position - aim) < 1e-6) ++exact;
            if (glm::length(r.position - aim) < 3.0 * spacing) ++near;
        }
    }
    Stats s = stats(times);
    const double pickMedian = s.median;
    std::printf("%-44s median %.4f ms  p95 %.4f ms  max %.4f ms  (hits %zu/1000, aim %zu, within 3 spacings %zu)\n",
                "pick(ray) x1000", s.median, s.p95, s.max, hits, exact, near);

    // Worst case for pickAt: the cursor ray and all rings up to 6 px miss (sky above the building).
    const glm::dmat4 view = glm::lookAt(glm::dvec3(12.0, -20.0, 40.0), glm::dvec3(12.0, -20.0, 80.0), glm::dvec3(0, 1, 0));
    const glm::dmat4 proj = glm::perspective(glm::radians(40.0), 1280.0 / 800.0, 0.1, 1000.0);
    render::PickCamera cam{proj * view, cloud->origin, 1280.0, 800.0};
    times.clear();
    std::size_t skyHits = 0;
    for (int i = 0; i < 1000; ++i) {
        const auto tp = Clock::now();
        const auto r = scene->pickAt(cam, 640.0 + uni(rng) * 300.0, 400.0 + uni(rng) * 200.0, render::pickRadiusPixels(3.0, 2.0));
        times.push_back(since(tp) * 1e3);
        skyHits += r.hit;
    }
    s = stats(times);
    std::printf("%-44s median %.4f ms  p95 %.4f ms  max %.4f ms  (hits %zu)\n", "pickAt 6 px into empty sky x1000",
                s.median, s.p95, s.max, skyHits);
    std::printf("targets: BVH (low, incl. fill) %.3f s < 2.5 s: %s; pick median %.4f ms < 1 ms: %s\n", lowBuild,
                lowBuild < 2.5 ? "yes" : "NO", pickMedian, pickMedian < 1.0 ? "yes" : "NO");
    return 0;
}
