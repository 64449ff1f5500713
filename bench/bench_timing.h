#pragma once
// Timing helpers of the benchmarks: a stopwatch and the in-run baseline every LiDAR benchmark prints
// beside its numbers. The scenes they time are in tests/scenes/ (shared with the tests).
#include "model/point_cloud.h"

#include <glm/glm.hpp>

#include <chrono>
#include <cstdio>
#include <functional>

namespace fenestra::bench {

// Baseline measured in the same run: one pass over the points computing their bounding box.
inline double baselineMs(const PointCloud& c) {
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

inline double msOf(const std::function<void()>& f) {
    const auto t = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace fenestra::bench
