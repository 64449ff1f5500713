#include "algo/photo/image_filters.h"

#include "model/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace fenestra {
namespace {

// Index of sample i of an n-sample signal mirrored about its end samples (…2 1 | 0 1 … n-1 | n-2…).
int reflect101(int i, int n) {
    if (n == 1) return 0;
    const int period = 2 * n - 2;
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - i;
}

std::vector<float> gaussianKernel(int taps, double sigma) {
    std::vector<double> k(static_cast<std::size_t>(taps));
    const double centre = (taps - 1) / 2.0;
    double sum = 0.0;
    for (int i = 0; i < taps; ++i) {
        const double x = i - centre;
        k[static_cast<std::size_t>(i)] = std::exp(-x * x / (2.0 * sigma * sigma));
        sum += k[static_cast<std::size_t>(i)];
    }
    std::vector<float> out(k.size());
    for (std::size_t i = 0; i < k.size(); ++i) out[i] = static_cast<float>(k[i] / sum);
    return out;
}

// Resamples the columns of `in` to the taps' output height (row by row, so the inner loop runs
// along contiguous memory).
ImageRgbF resampleColumns(const ImageRgbF& in, const ResamplingTaps& taps) {
    const int outHeight = static_cast<int>(taps.begin.size()) - 1;
    ImageRgbF out(in.width, outHeight);
    const int n = 3 * in.width;
    for (int y = 0; y < outHeight; ++y) {
        float* dst = out.row(y);
        for (int t = taps.begin[static_cast<std::size_t>(y)]; t < taps.begin[static_cast<std::size_t>(y) + 1]; ++t) {
            const float* src = in.row(taps.index[static_cast<std::size_t>(t)]);
            const float w = taps.weight[static_cast<std::size_t>(t)];
            for (int i = 0; i < n; ++i) dst[i] += w * src[i];
        }
    }
    return out;
}

template <typename T>
ImageRgbF resampleRowsOf(const T* data, std::size_t stride, int rows, const ResamplingTaps& taps) {
    const int outWidth = static_cast<int>(taps.begin.size()) - 1;
    ImageRgbF out(outWidth, rows);
    for (int y = 0; y < rows; ++y) {
        const T* src = data + static_cast<std::size_t>(y) * stride;
        float* dst = out.row(y);
        for (int j = 0; j < outWidth; ++j) {
            float a0 = 0, a1 = 0, a2 = 0;
            for (int t = taps.begin[static_cast<std::size_t>(j)]; t < taps.begin[static_cast<std::size_t>(j) + 1]; ++t) {
                const T* px = src + 3 * static_cast<std::size_t>(taps.index[static_cast<std::size_t>(t)]);
                const float w = taps.weight[static_cast<std::size_t>(t)];
                a0 += w * static_cast<float>(px[0]);
                a1 += w * static_cast<float>(px[1]);
                a2 += w * static_cast<float>(px[2]);
            }
            dst[3 * j] = a0;
            dst[3 * j + 1] = a1;
            dst[3 * j + 2] = a2;
        }
    }
    return out;
}

void requireSize(int width, int height, const char* what) {
    if (width <= 0 || height <= 0)
        throw InvalidArgumentError(std::string(what) + ": size " + std::to_string(width) + "x" + std::to_string(height) +
                                   " is not positive");
}

}  // namespace

ResamplingTaps resamplingTaps(int inLen, int outLen, Resampling mode) {
    ResamplingTaps t;
    t.begin.push_back(0);
    const double scale = static_cast<double>(inLen) / outLen;
    const bool area = mode == Resampling::Area && outLen <= inLen;
    for (int j = 0; j < outLen; ++j) {
        if (area) {
            const double a = j * scale, b = (j + 1) * scale;
            for (int i = static_cast<int>(std::floor(a)); i < std::min(inLen, static_cast<int>(std::ceil(b))); ++i) {
                const double overlap = std::min(b, i + 1.0) - std::max(a, static_cast<double>(i));
                if (overlap <= 1e-12) continue;
                t.index.push_back(i);
                t.weight.push_back(static_cast<float>(overlap / scale));
            }
        } else {
            const double src = std::clamp((j + 0.5) * scale - 0.5, 0.0, inLen - 1.0);
            const int i0 = static_cast<int>(std::floor(src));
            const int i1 = std::min(i0 + 1, inLen - 1);
            const float w1 = static_cast<float>(src - i0);
            t.index.push_back(i0);
            t.weight.push_back(1.0f - w1);
            t.index.push_back(i1);
            t.weight.push_back(w1);
        }
        t.begin.push_back(static_cast<int>(t.index.size()));
    }
    return t;
}

ImageRgbF resampleRows(const std::uint8_t* data, std::size_t stride, int rows, const ResamplingTaps& taps) {
    return resampleRowsOf(data, stride, rows, taps);
}

ImageRgbF resampleRows(const float* data, std::size_t stride, int rows, const ResamplingTaps& taps) {
    return resampleRowsOf(data, stride, rows, taps);
}

ImageRgbF resize(const ImageRgb8& image, const PixelRect& region, int width, int height, Resampling mode) {
    requireSize(width, height, "resize");
    if (region.w <= 0 || region.h <= 0 || region.x < 0 || region.y < 0 || region.x + region.w > image.width ||
        region.y + region.h > image.height)
        throw InvalidArgumentError("resize: the region is empty or outside the image");
    const std::size_t stride = 3 * static_cast<std::size_t>(image.width);
    const ImageRgbF rows = resampleRows(image.at(region.x, region.y), stride, region.h, resamplingTaps(region.w, width, mode));
    return resampleColumns(rows, resamplingTaps(region.h, height, mode));
}

ImageRgbF resize(const ImageRgbF& image, int width, int height, Resampling mode) {
    requireSize(width, height, "resize");
    requireSize(image.width, image.height, "resize (source)");
    const ImageRgbF rows =
        resampleRows(image.data.data(), 3 * static_cast<std::size_t>(image.width), image.height, resamplingTaps(image.width, width, mode));
    return resampleColumns(rows, resamplingTaps(image.height, height, mode));
}

ImageRgbF gaussianBlur(const ImageRgbF& image, int kx, int ky, double sx, double sy) {
    requireSize(image.width, image.height, "gaussian blur");
    if (kx <= 0 || ky <= 0 || kx % 2 == 0 || ky % 2 == 0 || !(sx > 0.0) || !(sy > 0.0))
        throw InvalidArgumentError("gaussian blur: kernel sizes must be odd and positive, sigmas positive");
    const int w = image.width, h = image.height;
    const std::vector<float> gx = gaussianKernel(kx, sx);
    const std::vector<float> gy = gaussianKernel(ky, sy);
    const int rx = kx / 2, ry = ky / 2;

    // Along rows: each row padded by reflection, then one dot product per output value.
    ImageRgbF across(w, h);
    std::vector<float> padded(3 * static_cast<std::size_t>(w + 2 * rx));
    for (int y = 0; y < h; ++y) {
        const float* src = image.row(y);
        for (int i = -rx; i < w + rx; ++i) {
            const float* px = src + 3 * reflect101(i, w);
            std::copy(px, px + 3, padded.data() + 3 * static_cast<std::size_t>(i + rx));
        }
        float* dst = across.row(y);
        for (int x = 0; x < w; ++x) {
            float a0 = 0, a1 = 0, a2 = 0;
            const float* p = padded.data() + 3 * static_cast<std::size_t>(x);
            for (int k = 0; k < kx; ++k) {
                const float g = gx[static_cast<std::size_t>(k)];
                a0 += g * p[3 * k];
                a1 += g * p[3 * k + 1];
                a2 += g * p[3 * k + 2];
            }
            dst[3 * x] = a0;
            dst[3 * x + 1] = a1;
            dst[3 * x + 2] = a2;
        }
    }
    // Along columns: whole rows weighted and summed, contiguous in memory.
    ImageRgbF out(w, h);
    const int n = 3 * w;
    for (int y = 0; y < h; ++y) {
        float* dst = out.row(y);
        for (int k = 0; k < ky; ++k) {
            const float* src = across.row(reflect101(y + k - ry, h));
            const float g = gy[static_cast<std::size_t>(k)];
            for (int i = 0; i < n; ++i) dst[i] += g * src[i];
        }
    }
    return out;
}

ImageRgbF transposed(const ImageRgbF& image) {
    ImageRgbF out(image.height, image.width);
    for (int y = 0; y < image.height; ++y) {
        const float* src = image.row(y);
        for (int x = 0; x < image.width; ++x) std::copy(src + 3 * x, src + 3 * x + 3, out.row(x) + 3 * y);
    }
    return out;
}

std::array<double, 9> perspectiveTransform(const std::array<Vec2, 4>& src, const std::array<Vec2, 4>& dst) {
    // h33 = 1; each pair gives two rows of the 8 × 8 system A · h = b.
    Eigen::Matrix<double, 8, 8> A;
    Eigen::Matrix<double, 8, 1> b;
    for (int i = 0; i < 4; ++i) {
        const double x = src[static_cast<std::size_t>(i)].x, y = src[static_cast<std::size_t>(i)].y;
        const double u = dst[static_cast<std::size_t>(i)].x, v = dst[static_cast<std::size_t>(i)].y;
        A.row(2 * i) << x, y, 1, 0, 0, 0, -x * u, -y * u;
        A.row(2 * i + 1) << 0, 0, 0, x, y, 1, -x * v, -y * v;
        b(2 * i) = u;
        b(2 * i + 1) = v;
    }
    const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
    if (!lu.isInvertible()) throw InvalidArgumentError("perspective transform: the points are degenerate");
    const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
    return {h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0};
}

ImageRgb8 warpPerspective(const ImageRgb8& source, const std::array<double, 9>& H, int width, int height) {
    requireSize(width, height, "warp");
    const Eigen::Matrix3d M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(H.data()).inverse();
    if (!M.allFinite()) throw InvalidArgumentError("warp: the homography is not invertible");
    ImageRgb8 out(width, height);
    const int sw = source.width, sh = source.height;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const double wz = M(2, 0) * x + M(2, 1) * y + M(2, 2);
            if (std::abs(wz) < 1e-12) continue;
            const double sxf = (M(0, 0) * x + M(0, 1) * y + M(0, 2)) / wz;
            const double syf = (M(1, 0) * x + M(1, 1) * y + M(1, 2)) / wz;
            if (!(sxf > -1.0 && syf > -1.0 && sxf < sw && syf < sh)) continue;  // no tap inside
            const int x0 = static_cast<int>(std::floor(sxf)), y0 = static_cast<int>(std::floor(syf));
            const float fx = static_cast<float>(sxf - x0), fy = static_cast<float>(syf - y0);
            float acc[3] = {0, 0, 0};
            // Taps outside the source take the border value, black.
            auto tap = [&](int tx, int ty, float w) {
                if (tx < 0 || ty < 0 || tx >= sw || ty >= sh) return;
                const std::uint8_t* p = source.at(tx, ty);
                for (int c = 0; c < 3; ++c) acc[c] += w * p[c];
            };
            tap(x0, y0, (1 - fx) * (1 - fy));
            tap(x0 + 1, y0, fx * (1 - fy));
            tap(x0, y0 + 1, (1 - fx) * fy);
            tap(x0 + 1, y0 + 1, fx * fy);
            std::uint8_t* d = out.at(x, y);
            for (int c = 0; c < 3; ++c) d[c] = toByte(acc[c]);
        }
    }
    return out;
}

std::uint8_t toByte(float v) {
    return static_cast<std::uint8_t>(std::clamp(std::lrint(v), 0L, 255L));
}

}  // namespace fenestra
