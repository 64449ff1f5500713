#pragma once
// Baseline comparison for render tests (after f3d's image tests): compare an offscreen image with
// tests/baselines/NAME.png within a tolerance. A missing baseline is WRITTEN there and the test
// FAILS, so a person looks at the image before committing it. A mismatch writes NAME.actual.png
// into the working directory for inspection.
#include "io/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace fenestra::testing {

struct ImageDiff {
    double meanAbs = 0;      // mean |a-b| over all channels, grey levels
    double fractionOff = 0;  // fraction of pixels with a channel off by more than 48
};

inline ImageDiff compareImages(const ImageRgb8& a, const ImageRgb8& b) {
    ImageDiff d;
    if (a.width != b.width || a.height != b.height) return {255, 1};
    double sum = 0;
    std::size_t off = 0;
    for (std::size_t i = 0; i < a.data.size(); i += 3) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int e = std::abs(int(a.data[i + c]) - int(b.data[i + c]));
            sum += e;
            worst = std::max(worst, e);
        }
        if (worst > 48) ++off;
    }
    d.meanAbs = sum / double(a.data.size());
    d.fractionOff = double(off) / double(a.data.size() / 3);
    return d;
}

inline void expectMatchesBaseline(const ImageRgb8& actual, const std::string& name, double maxMean = 1.5, double maxFraction = 0.005) {
    namespace fs = std::filesystem;
    const fs::path baseline = fs::path(FENESTRA_SOURCE_DIR) / "tests/baselines" / (name + ".png");
    if (!fs::exists(baseline)) {
        saveImage(baseline.string(), actual);
        FAIL() << "no baseline " << baseline << ": wrote the rendered image there; look at it, then commit it";
    }
    const ImageRgb8 expected = loadImage(baseline.string());
    const ImageDiff d = compareImages(actual, expected);
    if (d.meanAbs > maxMean || d.fractionOff > maxFraction) {
        saveImage(name + ".actual.png", actual);
        ADD_FAILURE() << name << ": differs from " << baseline << " (mean " << d.meanAbs << ", " << d.fractionOff * 100
                      << "% pixels off); wrote " << fs::absolute(name + ".actual.png");
    }
}

}  // namespace fenestra::testing
