// Rectification against a known homography (issue 15): a generated façade is viewed in perspective
// through a homography H written here (solved from four correspondences by this file's own
// elimination, the view sampled bilinearly by this file — neither through OpenCV), rectifyImage
// is given the four corners H put the façade's corners at, and its output must give the façade back
// pixel by pixel. A crop of the quadrilateral's bounding box — what a test of the output size alone
// would pass — is measured beside it and must be far off.

#include "algo/photo/facade_generator.h"
#include "algo/photo/rectify.h"
#include "common/small_facade.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>

using namespace fenestra;

namespace {

using H3 = std::array<double, 9>;  // row-major, h[8] = 1

/// The homography mapping src[i] to dst[i] (i = 0..3): 8 x 8 linear system, partial pivoting.
H3 homography(const std::array<Vec2, 4>& src, const std::array<Vec2, 4>& dst) {
    double a[8][9] = {};
    for (int i = 0; i < 4; ++i) {
        const double x = src[i].x, y = src[i].y, u = dst[i].x, v = dst[i].y;
        const double r0[9] = {x, y, 1, 0, 0, 0, -u * x, -u * y, u};
        const double r1[9] = {0, 0, 0, x, y, 1, -v * x, -v * y, v};
        for (int k = 0; k < 9; ++k) a[2 * i][k] = r0[k], a[2 * i + 1][k] = r1[k];
    }
    for (int c = 0; c < 8; ++c) {
        int p = c;
        for (int r = c + 1; r < 8; ++r)
            if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
        for (int k = 0; k < 9; ++k) std::swap(a[c][k], a[p][k]);
        for (int r = 0; r < 8; ++r) {
            if (r == c) continue;
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < 9; ++k) a[r][k] -= f * a[c][k];
        }
    }
    H3 h{};
    for (int i = 0; i < 8; ++i) h[i] = a[i][8] / a[i][i];
    h[8] = 1;
    return h;
}

Vec2 apply(const H3& h, Vec2 p) {
    const double w = h[6] * p.x + h[7] * p.y + h[8];
    return {(h[0] * p.x + h[1] * p.y + h[2]) / w, (h[3] * p.x + h[4] * p.y + h[5]) / w};
}

/// Bilinear sample at continuous pixel coordinates (pixel centres at +0.5); black outside.
std::array<double, 3> sample(const ImageRgb8& img, Vec2 p) {
    const double x = p.x - 0.5, y = p.y - 0.5;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    std::array<double, 3> out{0, 0, 0};
    if (x0 < 0 || y0 < 0 || x0 + 1 >= img.width || y0 + 1 >= img.height) return out;
    const double fx = x - x0, fy = y - y0;
    for (int c = 0; c < 3; ++c)
        out[c] = (1 - fx) * (1 - fy) * img.at(x0, y0)[c] + fx * (1 - fy) * img.at(x0 + 1, y0)[c] + (1 - fx) * fy * img.at(x0, y0 + 1)[c] +
                 fx * fy * img.at(x0 + 1, y0 + 1)[c];
    return out;
}

/// Mean absolute difference per channel over the pixels at least `border` from the edge.
double meanDifference(const ImageRgb8& a, const ImageRgb8& b, int border) {
    double sum = 0;
    long n = 0;
    for (int y = border; y < a.height - border; ++y)
        for (int x = border; x < a.width - border; ++x)
            for (int c = 0; c < 3; ++c, ++n) sum += std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
    return sum / static_cast<double>(n);
}

}  // namespace

TEST(RectifyHomography, APerspectiveViewOfAKnownFacadeIsRectifiedBackPixelByPixel) {
    FacadeParams p = fenestra::test::smallFacadeParams();
    p.noiseSigma = 0;  // edges and the pane gradient carry the structure; noise would only blur the comparison
    const ImageRgb8 facade = generateFacade(p).image;
    const int W = facade.width, H = facade.height;
    // A strong, non-affine perspective: the right side is nearer (taller) than the left.
    const std::array<Vec2, 4> rect = {Vec2{0, 0}, Vec2{double(W), 0}, Vec2{double(W), double(H)}, Vec2{0, double(H)}};
    const std::array<Vec2, 4> quad = {Vec2{90, 70}, Vec2{590, 25}, Vec2{610, 460}, Vec2{75, 395}};
    const H3 toView = homography(rect, quad), toFacade = homography(quad, rect);
    for (int i = 0; i < 4; ++i) {
        ASSERT_NEAR(apply(toView, rect[i]).x, quad[i].x, 1e-6);
        ASSERT_NEAR(apply(toView, rect[i]).y, quad[i].y, 1e-6);
    }
    ImageRgb8 view(700, 500);
    for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x) {
            const auto c = sample(facade, apply(toFacade, {x + 0.5, y + 0.5}));
            for (int k = 0; k < 3; ++k) view.at(x, y)[k] = static_cast<std::uint8_t>(std::lround(c[k]));
        }

    const ImageRgb8 rectified = rectifyImage(view, quad, W, H);
    ASSERT_EQ(rectified.width, W);
    ASSERT_EQ(rectified.height, H);
    const double err = meanDifference(rectified, facade, 3);

    // What a plain crop of the quadrilateral's bounding box gives (nearest neighbour, same size).
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Vec2& q : quad) x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    ImageRgb8 crop(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const int sx = static_cast<int>(x0 + (x + 0.5) * (x1 - x0) / W), sy = static_cast<int>(y0 + (y + 0.5) * (y1 - y0) / H);
            for (int k = 0; k < 3; ++k) crop.at(x, y)[k] = view.at(sx, sy)[k];
        }
    const double cropErr = meanDifference(crop, facade, 3);
    std::cout << "mean |rectified - facade| = " << err << " grey levels; a bounding-box crop: " << cropErr << "\n";
    EXPECT_LT(err, 4.0) << "two bilinear resamplings of a sharp-edged image; a misplaced corner gives tens";
    EXPECT_GT(cropErr, 5 * err);

    // Window positions survive exactly: the first window's pane centre has the facade's colour.
    const int wx = p.marginLeft + (W - p.marginLeft - p.marginRight) / p.columns / 2, wy = p.marginTop + 35;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rectified.at(wx, wy)[k], facade.at(wx, wy)[k], 12) << "channel " << k;
}
