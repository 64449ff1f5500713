#pragma once
// Whether a thin feature (a line, an outline) is drawn where it belongs (issue 15): an image
// rendered with the feature is compared with one rendered without it, and the pixels that changed
// are split into those within 2 px of the feature's expected screen segments and the others, and
// the segments are walked to see how much of their length has a changed pixel beside them.
// Whole-image baselines with a tolerance let a missing 1-pixel line pass; this does not.

#include "model/geometry.h"
#include "model/image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

namespace fenestra::test {

struct Coverage {
    int onFeature = 0;     // changed pixels within 2 px of the expected segments
    int offFeature = 0;    // changed pixels elsewhere (inside the clip box)
    double covered = 0.0;  // fraction of the segments' screen length with a changed pixel beside it
};

inline double distanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/// Where `with` differs from `without` (sum of channel differences > 24), relative to the screen
/// segments `screen` (pixel coordinates of the images, y down). Only pixels with clipX0 <= x < clipX1
/// and clipY0 <= y < clipY1 count (default: the whole image).
inline Coverage featureCoverage(const ImageRgb8& with, const ImageRgb8& without, const std::vector<std::pair<Vec2, Vec2>>& screen,
                                int clipX0 = 0, int clipY0 = 0, int clipX1 = 1 << 30, int clipY1 = 1 << 30) {
    clipX1 = std::min(clipX1, with.width);
    clipY1 = std::min(clipY1, with.height);
    auto changed = [&](int x, int y) {
        if (x < clipX0 || y < clipY0 || x >= clipX1 || y >= clipY1) return false;
        const std::uint8_t *p = with.at(x, y), *q = without.at(x, y);
        return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24;
    };
    Coverage c;
    for (int y = clipY0; y < clipY1; ++y)
        for (int x = clipX0; x < clipX1; ++x) {
            if (!changed(x, y)) continue;
            double d = 1e9;
            for (const auto& [a, b] : screen) d = std::min(d, distanceToSegment({x + 0.5, y + 0.5}, a, b));
            (d <= 2.0 ? c.onFeature : c.offFeature)++;
        }
    int samples = 0, hit = 0;
    for (const auto& [a, b] : screen) {
        const int n = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y));
        for (int i = 2; i < n - 2; ++i) {
            const double t = static_cast<double>(i) / n;
            const int x = static_cast<int>(a.x + t * (b.x - a.x)), y = static_cast<int>(a.y + t * (b.y - a.y));
            bool any = false;
            for (int dy = -2; dy <= 2 && !any; ++dy)
                for (int dx = -2; dx <= 2 && !any; ++dx) any = changed(x + dx, y + dy);
            ++samples;
            hit += any;
        }
    }
    c.covered = samples ? static_cast<double>(hit) / samples : 0.0;
    return c;
}

}  // namespace fenestra::test
