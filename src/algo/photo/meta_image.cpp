#include "algo/photo/meta_image.h"

#include "algo/photo/image_filters.h"
#include "model/error.h"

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
    std::vector<float> sum(static_cast<std::size_t>(width) * height * 3, 0.0f);
    for (const PixelRect& r : regions) {
        if (r.w <= 0 || r.h <= 0 || r.x < 0 || r.y < 0 || r.x + r.w > image.width || r.y + r.h > image.height)
            throw InvalidArgumentError("meta-image region is empty or outside the image");
        const ImageRgbF resized =
            resize(image, r, width, height, r.w >= width && r.h >= height ? Resampling::Area : Resampling::Linear);
        for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += resized.data[i];
    }
    ImageRgb8 out(width, height);
    const float scale = 1.0f / static_cast<float>(regions.size());
    for (std::size_t i = 0; i < sum.size(); ++i) out.data[i] = toByte(sum[i] * scale);
    return out;
}

}  // namespace fenestra
