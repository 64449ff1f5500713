#pragma once
// The few raster operations the photo pipeline needs: resampling (area and linear), a separable
// Gaussian blur and a perspective warp, on Fenestra's own image types. They used to be OpenCV's
// imgproc calls; linking OpenCV cost every process ~7 ms of start-up (opencv_core pulls in
// lapack, blas, gfortran, tbb, GLX and X11) for five function calls, against the 10 ms
// start-up budget (docs/startup.md). The semantics follow cv::resize, cv::GaussianBlur
// (BORDER_REFLECT_101) and cv::warpPerspective (bilinear, black outside), computed in float.

#include "model/geometry.h"
#include "model/image.h"

#include <array>
#include <cstddef>
#include <vector>

namespace fenestra {

/// Interleaved RGB float image, row-major, no padding: pixel (x, y) starts at data[3 * (y * width + x)].
struct ImageRgbF {
    int width = 0;
    int height = 0;
    std::vector<float> data;

    ImageRgbF() = default;
    ImageRgbF(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h * 3, 0.0f) {}
    float* row(int y) { return data.data() + 3 * static_cast<std::size_t>(y) * width; }
    const float* row(int y) const { return data.data() + 3 * static_cast<std::size_t>(y) * width; }
};

enum class Resampling {
    Area,    ///< average over each output pixel's footprint when shrinking (cv::INTER_AREA); linear when growing
    Linear,  ///< linear interpolation between pixel centres (cv::INTER_LINEAR), also when shrinking
};

/// One axis of a resampling: output j is the sum over t in [begin[j], begin[j+1]) of
/// weight[t] · input[index[t]].
struct ResamplingTaps {
    std::vector<int> begin;
    std::vector<int> index;
    std::vector<float> weight;
};

/// The taps that resample `inLen` samples to `outLen` (both > 0).
ResamplingTaps resamplingTaps(int inLen, int outLen, Resampling mode);

/// `rows` rows of interleaved RGB samples, `stride` values apart starting at `data`, each resampled
/// along the row by `taps` (output width: the taps' output length).
ImageRgbF resampleRows(const std::uint8_t* data, std::size_t stride, int rows, const ResamplingTaps& taps);
ImageRgbF resampleRows(const float* data, std::size_t stride, int rows, const ResamplingTaps& taps);

/// `region` of an 8-bit image resampled to width × height (separable: along rows, then columns).
ImageRgbF resize(const ImageRgb8& image, const PixelRect& region, int width, int height, Resampling mode);
ImageRgbF resize(const ImageRgbF& image, int width, int height, Resampling mode);

/// Separable Gaussian blur with kernels of kx × ky taps (odd) and standard deviations sx, sy
/// (pixels, > 0), borders reflected without repeating the edge pixel (…2 1 | 0 1 2…).
ImageRgbF gaussianBlur(const ImageRgbF& image, int kx, int ky, double sx, double sy);

/// The image with rows and columns exchanged.
ImageRgbF transposed(const ImageRgbF& image);

/// Row-major 3 × 3 homography H with H · (src[i], 1) ∝ (dst[i], 1) for the four point pairs.
/// Throws InvalidArgumentError when the points are degenerate (three on a line).
std::array<double, 9> perspectiveTransform(const std::array<Vec2, 4>& src, const std::array<Vec2, 4>& dst);

/// The width × height image whose pixel centre p shows the source at H⁻¹ · p, sampled bilinearly
/// (pixel centres at integer coordinates, as OpenCV); black where that lies outside the source.
ImageRgb8 warpPerspective(const ImageRgb8& source, const std::array<double, 9>& H, int width, int height);

/// Rounds and clamps to 0..255.
std::uint8_t toByte(float v);

}  // namespace fenestra
