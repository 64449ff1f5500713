#pragma once
// Fenestra's own raster types, so no OpenCV (or codec) type appears in a public header. Reading
// and writing files: io/image_io.h.
// Pixels are 8-bit, row-major, origin top-left, no padding: pixel (x, y) of an ImageRgb8 starts at
// data[3 * (y * width + x)] (R, G, B), of an ImageGray8 at data[y * width + x].

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fenestra {

struct ImageRgb8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> data;

    ImageRgb8() = default;
    ImageRgb8(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h * 3, 0) {}
    bool empty() const { return width <= 0 || height <= 0; }
    std::uint8_t* at(int x, int y) { return data.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
    const std::uint8_t* at(int x, int y) const {
        return data.data() + 3 * (static_cast<std::size_t>(y) * width + x);
    }
};

/// Single-channel 8-bit image (label maps, masks), same layout with one byte per pixel.
struct ImageGray8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> data;

    ImageGray8() = default;
    ImageGray8(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h, 0) {}
    bool empty() const { return width <= 0 || height <= 0; }
    std::uint8_t at(int x, int y) const { return data[static_cast<std::size_t>(y) * width + x]; }
};

}  // namespace fenestra
