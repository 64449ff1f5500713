#pragma once
// Image files: PNG (libpng), JPEG (libjpeg-turbo) and, for reading only, BMP, TGA, GIF, PNM, PSD
// and HDR (stb_image). The format is told by the file's first bytes when reading and by the
// extension when writing (.png, .jpg/.jpeg; anything else is refused). No OpenCV here: its
// imgcodecs module links GDAL and a dozen codecs, ~70 ms at every process start
// (bench/bench_startup.cpp).
//
// Errors name the file: IoError (missing, unreadable, cannot write), ParseError (does not decode,
// truncated), UnsupportedError (a format this build does not read or write).

#include "model/geometry.h"
#include "model/image.h"

#include <string>

namespace fenestra {

/// Reads an image as 8-bit RGB. Grey is replicated to three channels, alpha is dropped (not
/// composited), 16-bit samples are reduced to their high byte, palette images are expanded, and
/// a JPEG's EXIF orientation is NOT applied (photos are rectified before they get here).
ImageRgb8 loadImage(const std::string& path);

/// Reads a label map: a PNG whose pixel values are class ids — the palette INDEX of a palette PNG
/// (CMP's annotations are stored this way) or the value of an 8-bit (or 1/2/4-bit) grey PNG (what
/// export-labels writes). Any other PNG (RGB, grey with alpha, 16-bit) and any JPEG or other
/// format is refused with a ParseError saying what the file is, since its values are not ids.
ImageGray8 loadLabelMap(const std::string& path);

/// The size of an image from its header only (PNG, JPEG; other formats are decoded). Throws like loadImage.
PixelRect imageBounds(const std::string& path);

struct ImageWriteOptions {
    int pngCompression = 3;      ///< zlib level 0–9 (PNG)
    bool pngFiltered = false;    ///< zlib Z_FILTERED strategy (PNG; smaller for photos at level 9)
    int jpegQuality = 95;        ///< 1–100 (JPEG)
};

/// Writes by extension (.png; .jpg/.jpeg), atomically (temporary file, then rename). Grey images
/// are written as 8-bit grey PNGs (loadLabelMap reads them back unchanged). Throws IoError when the
/// file cannot be written, UnsupportedError for another extension, InvalidArgumentError for an
/// empty image or one whose data does not match its size.
void saveImage(const std::string& path, const ImageRgb8& image, const ImageWriteOptions& options = {});
void saveImage(const std::string& path, const ImageGray8& image, const ImageWriteOptions& options = {});

/// The PNG file bytes of `image` (what saveImage writes to a .png), for embedding (the textured glTF
/// export puts them in its binary buffer). `what` names the image in errors. Throws
/// InvalidArgumentError for an empty image or one whose data does not match its size, IoError when
/// libpng fails.
std::string encodePngBytes(const ImageRgb8& image, const std::string& what, const ImageWriteOptions& options = {});

}  // namespace fenestra
