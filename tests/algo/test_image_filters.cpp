// The photo pipeline's own raster operations (algo/photo/image_filters.h) against answers worked
// out by hand or by a direct, unseparated evaluation in this file.
#include "algo/photo/image_filters.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fenestra {
namespace {

ImageRgbF ramp(int w, int h) {
    ImageRgbF im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) im.row(y)[3 * x + c] = static_cast<float>(10 * x + 100 * y + c + ((x * 7 + y * 3) % 5));
    return im;
}

int mirror(int i, int n) {  // …2 1 | 0 1 2…, by walking, not by formula
    while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
    return i;
}

TEST(ImageFilters, AreaShrinkByTwoAveragesEachBlock) {
    const ImageRgbF in = ramp(4, 4);
    const ImageRgbF out = resize(in, 2, 2, Resampling::Area);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x)
            for (int c = 0; c < 3; ++c) {
                float mean = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) mean += in.row(2 * y + dy)[3 * (2 * x + dx) + c] / 4.0f;
                EXPECT_NEAR(out.row(y)[3 * x + c], mean, 1e-4);
            }
}

TEST(ImageFilters, AreaShrinkByAFractionWeighsPartialPixels) {
    // 3 -> 2: output 0 covers [0, 1.5): pixel 0 whole, pixel 1 half, i.e. (2 a + b) / 3.
    ImageRgbF in(3, 1);
    const float v[3] = {3, 6, 12};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 3; ++c) in.row(0)[3 * x + c] = v[x];
    const ImageRgbF out = resize(in, 2, 1, Resampling::Area);
    EXPECT_NEAR(out.row(0)[0], (2 * 3 + 6) / 3.0, 1e-5);
    EXPECT_NEAR(out.row(0)[3], (6 + 2 * 12) / 3.0, 1e-5);
}

TEST(ImageFilters, LinearGrowthInterpolatesBetweenPixelCentres) {
    // 2 -> 4: output centres map to -0.25 (clamped to 0), 0.25, 0.75, 1.25 (clamped to 1).
    ImageRgbF in(2, 1);
    for (int c = 0; c < 3; ++c) {
        in.row(0)[c] = 0;
        in.row(0)[3 + c] = 8;
    }
    const ImageRgbF out = resize(in, 4, 1, Resampling::Linear);
    const float expected[4] = {0, 2, 6, 8};
    for (int x = 0; x < 4; ++x) EXPECT_NEAR(out.row(0)[3 * x], expected[x], 1e-5) << x;
    // Area growing falls back to linear, as cv::resize's INTER_AREA does for the common case.
    const ImageRgbF area = resize(in, 4, 1, Resampling::Area);
    for (int x = 0; x < 4; ++x) EXPECT_NEAR(area.row(0)[3 * x], expected[x], 1e-5) << x;
}

TEST(ImageFilters, ResizeOfAnEightBitRegionReadsOnlyThatRegion) {
    ImageRgb8 im(6, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x) im.at(x, y)[1] = static_cast<std::uint8_t>(x >= 2 && x < 4 && y >= 1 && y < 3 ? 200 : 7);
    const ImageRgbF out = resize(im, {2, 1, 2, 2}, 1, 1, Resampling::Area);
    EXPECT_FLOAT_EQ(out.row(0)[1], 200.0f);
    EXPECT_THROW(resize(im, {5, 0, 2, 2}, 1, 1, Resampling::Area), InvalidArgumentError);
}

TEST(ImageFilters, GaussianBlurEqualsTheDirectTwoDimensionalSumWithMirroredBorders) {
    const ImageRgbF in = ramp(9, 7);
    const int kx = 7, ky = 5;
    const double sx = 1.7, sy = 1.1;
    const ImageRgbF out = gaussianBlur(in, kx, ky, sx, sy);
    auto g = [](int i, int taps, double s) {
        double sum = 0;
        for (int j = 0; j < taps; ++j) sum += std::exp(-std::pow(j - (taps - 1) / 2.0, 2) / (2 * s * s));
        return std::exp(-std::pow(i - (taps - 1) / 2.0, 2) / (2 * s * s)) / sum;
    };
    double worst = 0;
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x)
            for (int c = 0; c < 3; ++c) {
                double direct = 0;
                for (int j = 0; j < ky; ++j)
                    for (int i = 0; i < kx; ++i)
                        direct += g(i, kx, sx) * g(j, ky, sy) *
                                  in.row(mirror(y + j - ky / 2, in.height))[3 * mirror(x + i - kx / 2, in.width) + c];
                worst = std::max(worst, std::abs(direct - out.row(y)[3 * x + c]));
            }
    EXPECT_LT(worst, 1e-3);
}

TEST(ImageFilters, GaussianBlurKeepsAConstantImageAndHandlesKernelsWiderThanTheImage) {
    ImageRgbF in(3, 2);
    std::fill(in.data.begin(), in.data.end(), 42.0f);
    const ImageRgbF out = gaussianBlur(in, 11, 9, 4.0, 3.0);
    for (float v : out.data) EXPECT_NEAR(v, 42.0f, 1e-4);
    EXPECT_THROW(gaussianBlur(in, 4, 3, 1.0, 1.0), InvalidArgumentError);
    EXPECT_THROW(gaussianBlur(in, 3, 3, 0.0, 1.0), InvalidArgumentError);
}

TEST(ImageFilters, TransposeExchangesRowsAndColumns) {
    const ImageRgbF in = ramp(5, 3);
    const ImageRgbF t = transposed(in);
    ASSERT_EQ(t.width, 3);
    ASSERT_EQ(t.height, 5);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            for (int c = 0; c < 3; ++c) EXPECT_EQ(t.row(x)[3 * y + c], in.row(y)[3 * x + c]);
}

TEST(ImageFilters, PerspectiveTransformMapsTheFourPoints) {
    const std::array<Vec2, 4> src{Vec2{10, 20}, Vec2{310, 5}, Vec2{330, 260}, Vec2{-4, 240}};
    const std::array<Vec2, 4> dst{Vec2{0, 0}, Vec2{200, 0}, Vec2{200, 100}, Vec2{0, 100}};
    const std::array<double, 9> H = perspectiveTransform(src, dst);
    for (int i = 0; i < 4; ++i) {
        const Vec2 p = src[static_cast<std::size_t>(i)];
        const double w = H[6] * p.x + H[7] * p.y + H[8];
        EXPECT_NEAR((H[0] * p.x + H[1] * p.y + H[2]) / w, dst[static_cast<std::size_t>(i)].x, 1e-9);
        EXPECT_NEAR((H[3] * p.x + H[4] * p.y + H[5]) / w, dst[static_cast<std::size_t>(i)].y, 1e-9);
    }
    const std::array<Vec2, 4> line{Vec2{0, 0}, Vec2{1, 1}, Vec2{2, 2}, Vec2{3, 3}};
    EXPECT_THROW(perspectiveTransform(line, dst), InvalidArgumentError);
}

TEST(ImageFilters, WarpSamplesBilinearlyAndIsBlackOutsideTheSource) {
    ImageRgb8 src(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) src.at(x, y)[0] = static_cast<std::uint8_t>(40 * x + 10 * y);
    // Destination pixel p shows source p + (0.5, 0.25): H maps source to destination.
    const std::array<double, 9> shift{1, 0, -0.5, 0, 1, -0.25, 0, 0, 1};
    const ImageRgb8 out = warpPerspective(src, shift, 6, 6);
    EXPECT_EQ(out.at(0, 0)[0], toByte(0.75f * (0.5f * 0 + 0.5f * 40) + 0.25f * (0.5f * 10 + 0.5f * 50)));
    EXPECT_EQ(out.at(1, 2)[0], toByte(40 * 1.5f + 10 * 2.25f));
    // Source x = 3.5 lies between the last column and the black border: half of it.
    EXPECT_EQ(out.at(3, 0)[0], toByte(0.5f * (0.75f * 120 + 0.25f * 130)));
    EXPECT_EQ(out.at(5, 5)[0], 0);
}

}  // namespace
}  // namespace fenestra
