#pragma once
// Fenestra's own image type, so no OpenCV type appears in a public header.
// Pixels are 8-bit RGB, row-major, origin top-left, no padding: pixel (x, y) starts at
// data[3 * (y * width + x)].

#include "model/geometry.h"

#include <cstdint>
#include <string>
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
};

/// Reads PNG, JPEG, BMP, TIFF … (whatever OpenCV's imgcodecs reads).
/// Throws IoError if the file is missing or unreadable, ParseError if it does not decode.
ImageRgb8 loadImage(const std::string& path);

/// Reads only the size of an image. Throws like loadImage.
PixelRect imageBounds(const std::string& path);

/// Writes by extension (.png, .jpg …), atomically (temporary file, then rename).
/// Throws IoError when the file cannot be written.
void saveImage(const std::string& path, const ImageRgb8& image);
void saveImage(const std::string& path, const ImageGray8& image);

}  // namespace fenestra
