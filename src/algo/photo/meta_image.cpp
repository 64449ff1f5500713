#include "algo/photo/meta_image.h"

#include "model/error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace fenestra {

PixelRect pixelRectOf(const Rect& r, int imageWidth, int imageHeight) {
    const int x0 = std::clamp(static_cast<int>(std::lround(r.x)), 0, imageWidth);
    const int y0 = std::clamp(static_cast<int>(std::lround(r.y)), 0, imageHeight);
    const int x1 = std::clamp(static_cast<int>(std::lround(r.right())), 0, imageWidth);
    const int y1 = std::clamp(static_cast<int>(std::lround(r.bottom())), 0, imageHeight);
    return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

ImageRgb8 averageRegions(const ImageRgb8& image, std::span<const PixelRect> regions, int width, int height) {
    if (regions.empty()) throw InvalidArgumentError("a meta-image needs at least one region");
    if (width <= 0 || height <= 0) throw InvalidArgumentError("a meta-image needs a positive size");
    const cv::Mat src(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
    cv::Mat sum = cv::Mat::zeros(height, width, CV_32FC3);
    for (const PixelRect& r : regions) {
        if (r.w <= 0 || r.h <= 0 || r.x < 0 || r.y < 0 || r.x + r.w > image.width || r.y + r.h > image.height)
            throw InvalidArgumentError("meta-image region is empty or outside the image");
        cv::Mat resized;
        cv::resize(src(cv::Rect(r.x, r.y, r.w, r.h)), resized, cv::Size(width, height), 0, 0,
                   r.w >= width && r.h >= height ? cv::INTER_AREA : cv::INTER_LINEAR);
        cv::accumulate(resized, sum);
    }
    ImageRgb8 out(width, height);
    cv::Mat dst(height, width, CV_8UC3, out.data.data());
    sum.convertTo(dst, CV_8UC3, 1.0 / static_cast<double>(regions.size()));
    return out;
}

}  // namespace fenestra
