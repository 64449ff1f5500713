// Image decoding and encoding with the codec libraries themselves (libpng, libjpeg-turbo, stb_image
// for the rare formats) rather than OpenCV's imgcodecs, whose GDAL/codec dependencies dominated the
// start-up of every Fenestra process.
//
// libpng and libjpeg report errors by longjmp. Each decode/encode runs in one function whose
// setjmp frame holds only plain pointers and libpng/libjpeg state (declared before setjmp and
// volatile where read after a jump); the jumps only skip C frames and our error callbacks, so no
// C++ destructor is bypassed. C++ objects (vectors, strings) are owned by the callers.

#include "io/image_io.h"

#include "io/io_detail.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <jpeglib.h>
#include <jerror.h>
#include <png.h>
#include <stb_image.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

namespace fenestra {
namespace {

// Larger than any façade photo, small enough that width * height * 3 fits comfortably in memory
// and in a std::size_t computation.
constexpr std::uint64_t kMaxPixels = 1ull << 28;

enum class Codec { Png, Jpeg, Other };

Codec sniff(std::string_view bytes) {
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) return Codec::Png;
    if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xff && static_cast<unsigned char>(bytes[1]) == 0xd8 &&
        static_cast<unsigned char>(bytes[2]) == 0xff)
        return Codec::Jpeg;
    return Codec::Other;
}

io_detail::MappedFile openImage(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "no such image file");
    return io_detail::MappedFile(path);  // IoError when unreadable
}

void checkSize(const std::string& path, std::uint64_t w, std::uint64_t h) {
    if (w == 0 || h == 0) throw ParseError(path, "", "image has no pixels (" + std::to_string(w) + "x" + std::to_string(h) + ")");
    if (w * h > kMaxPixels)
        throw UnsupportedError(path, "image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels is larger than this build reads");
}

// ---- PNG ---------------------------------------------------------------------------------------

enum class PngWant { Header, Rgb, Indices };

struct PngJob {
    // in
    const unsigned char* data = nullptr;
    std::size_t size = 0;
    PngWant want = PngWant::Header;
    // state
    std::size_t pos = 0;
    char error[256] = {};
    // out
    png_uint_32 width = 0, height = 0;
    int colorType = 0, bitDepth = 0;
    bool refused = false;            // Indices asked, but the file holds colours, not ids
    std::vector<std::uint8_t>* pixels = nullptr;  // sized by runPng before decoding
};

void pngError(png_structp png, png_const_charp message) {
    auto* job = static_cast<PngJob*>(png_get_error_ptr(png));
    std::snprintf(job->error, sizeof job->error, "%s", message);
    png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

void pngRead(png_structp png, png_bytep out, png_size_t n) {
    auto* job = static_cast<PngJob*>(png_get_io_ptr(png));
    if (job->pos + n > job->size) png_error(png, "file ends early (truncated)");
    std::memcpy(out, job->data + job->pos, n);
    job->pos += n;
}

bool allocate(std::vector<std::uint8_t>& v, std::size_t n) noexcept {
    try {
        v.assign(n, 0);
        return true;
    } catch (...) {
        return false;
    }
}

/// false: job.error says why (or job.refused is set, with the header filled).
bool runPng(PngJob& job) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &job, pngError, pngWarning);
    if (!png) {
        std::snprintf(job.error, sizeof job.error, "out of memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    png_bytepp volatile rows = nullptr;
    if (!info || setjmp(png_jmpbuf(png))) {
        if (rows) png_free(png, rows);
        png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        if (!job.error[0]) std::snprintf(job.error, sizeof job.error, "out of memory");
        return false;
    }
    png_set_read_fn(png, &job, pngRead);
    png_read_info(png, info);
    job.width = png_get_image_width(png, info);
    job.height = png_get_image_height(png, info);
    job.colorType = png_get_color_type(png, info);
    job.bitDepth = png_get_bit_depth(png, info);
    bool ok = true;
    if (job.want == PngWant::Header) {
        // done
    } else if (static_cast<std::uint64_t>(job.width) * job.height > kMaxPixels) {
        std::snprintf(job.error, sizeof job.error, "image too large");
        ok = false;
    } else {
        int channels = 3;
        if (job.want == PngWant::Indices) {
            const bool ids = job.colorType == PNG_COLOR_TYPE_PALETTE || (job.colorType == PNG_COLOR_TYPE_GRAY && job.bitDepth <= 8);
            if (!ids) {
                job.refused = true;
                ok = false;
            } else if (job.bitDepth < 8) {
                png_set_packing(png);  // 1/2/4-bit indices or greys as one byte each, values unchanged
            }
            channels = 1;
        } else {
            if (job.colorType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
            if (job.colorType == PNG_COLOR_TYPE_GRAY && job.bitDepth < 8) png_set_expand_gray_1_2_4_to_8(png);
            if (job.bitDepth == 16) png_set_strip_16(png);
            png_set_strip_alpha(png);
            if (job.colorType == PNG_COLOR_TYPE_GRAY || job.colorType == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
        }
        if (ok) {
            png_set_interlace_handling(png);
            png_read_update_info(png, info);
            const std::size_t stride = static_cast<std::size_t>(job.width) * channels;
            if (png_get_rowbytes(png, info) != stride) {
                std::snprintf(job.error, sizeof job.error, "unexpected row layout");
                ok = false;
            } else if (!allocate(*job.pixels, stride * job.height)) {
                std::snprintf(job.error, sizeof job.error, "out of memory");
                ok = false;
            } else {
                rows = static_cast<png_bytepp>(png_malloc(png, sizeof(png_bytep) * job.height));
                for (png_uint_32 y = 0; y < job.height; ++y) rows[y] = job.pixels->data() + stride * y;
                png_read_image(png, rows);
                png_read_end(png, nullptr);
            }
        }
    }
    if (rows) png_free(png, rows);
    png_destroy_read_struct(&png, &info, nullptr);
    return ok;
}

std::string pngKind(int colorType, int bitDepth) {
    const char* type = colorType == PNG_COLOR_TYPE_PALETTE ? "palette"
                       : colorType == PNG_COLOR_TYPE_GRAY  ? "grey"
                       : colorType == PNG_COLOR_TYPE_GRAY_ALPHA ? "grey+alpha"
                       : colorType == PNG_COLOR_TYPE_RGB  ? "RGB"
                                                           : "RGBA";
    return std::to_string(bitDepth) + "-bit " + type + " PNG";
}

/// A decoder job (PngJob, JpegJob) over the file's bytes, writing into `pixels`.
template <class Job>
Job jobOver(std::string_view bytes, std::vector<std::uint8_t>* pixels) {
    Job job;
    job.data = reinterpret_cast<const unsigned char*>(bytes.data());
    job.size = bytes.size();
    job.pixels = pixels;
    return job;
}

PngJob decodePng(const std::string& path, std::string_view bytes, PngWant want, std::vector<std::uint8_t>* pixels) {
    PngJob job = jobOver<PngJob>(bytes, pixels);
    job.want = want;
    if (!runPng(job) && !job.refused) throw ParseError(path, "", std::string("PNG does not decode: ") + job.error);
    if (!job.refused) checkSize(path, job.width, job.height);
    return job;
}

struct PngSink {
    std::string bytes;
    char error[256] = {};
};

void pngWriteError(png_structp png, png_const_charp message) {
    auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
    std::snprintf(sink->error, sizeof sink->error, "%s", message);
    png_longjmp(png, 1);
}

void pngWrite(png_structp png, png_bytep data, png_size_t n) {
    auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
    try {
        sink->bytes.append(reinterpret_cast<const char*>(data), n);
    } catch (...) {
        png_error(png, "out of memory");
    }
}

void pngFlush(png_structp) {}

bool encodePng(PngSink& sink, const std::uint8_t* pixels, int width, int height, int channels, const ImageWriteOptions& o) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, pngWriteError, pngWarning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return false;
    }
    png_set_write_fn(png, &sink, pngWrite, pngFlush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, std::clamp(o.pngCompression, 0, 9));
    if (o.pngFiltered) png_set_compression_strategy(png, 1 /* Z_FILTERED */);
    png_write_info(png, info);
    const std::size_t stride = static_cast<std::size_t>(width) * channels;
    for (int y = 0; y < height; ++y) png_write_row(png, const_cast<png_bytep>(pixels + stride * y));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

// ---- JPEG --------------------------------------------------------------------------------------

struct JpegError {
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX] = {};
    bool truncated = false;
};

void jpegErrorExit(j_common_ptr cinfo) {
    auto* err = reinterpret_cast<JpegError*>(cinfo->err);
    err->mgr.format_message(cinfo, err->message);
    std::longjmp(err->jump, 1);
}

void jpegMessage(j_common_ptr cinfo, int level) {
    auto* err = reinterpret_cast<JpegError*>(cinfo->err);
    // A premature end is only a warning to libjpeg (it pads the image with grey); for us it is a
    // damaged file.
    if (level < 0 && err->mgr.msg_code == JWRN_JPEG_EOF) err->truncated = true;
}

struct JpegJob {
    const unsigned char* data = nullptr;
    std::size_t size = 0;
    bool headerOnly = false;
    unsigned width = 0, height = 0;
    std::vector<std::uint8_t>* pixels = nullptr;
    char error[JMSG_LENGTH_MAX] = {};
};

bool runJpeg(JpegJob& job) {
    jpeg_decompress_struct cinfo;
    JpegError err;
    cinfo.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = jpegErrorExit;
    err.mgr.emit_message = jpegMessage;
    std::uint8_t* volatile cmyk = nullptr;
    if (setjmp(err.jump)) {
        std::snprintf(job.error, sizeof job.error, "%s", err.message);
        jpeg_destroy_decompress(&cinfo);
        std::free(cmyk);
        return false;
    }
    jpeg_create_decompress(&cinfo);
    jpeg_mem_src(&cinfo, job.data, static_cast<unsigned long>(job.size));
    jpeg_read_header(&cinfo, TRUE);
    job.width = cinfo.image_width;
    job.height = cinfo.image_height;
    bool ok = true;
    if (!job.headerOnly) {
        const bool isCmyk = cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK;
        cinfo.out_color_space = isCmyk ? JCS_CMYK : JCS_RGB;
        // Same decoder settings as OpenCV's (libjpeg defaults: islow DCT, fancy upsampling), so
        // pixels, and the auto-split results measured on them, are unchanged.
        if (static_cast<std::uint64_t>(job.width) * job.height > kMaxPixels) {
            std::snprintf(job.error, sizeof job.error, "image too large");
            ok = false;
        } else if (!allocate(*job.pixels, static_cast<std::size_t>(job.width) * job.height * 3)) {
            std::snprintf(job.error, sizeof job.error, "out of memory");
            ok = false;
        } else {
            jpeg_start_decompress(&cinfo);
            const std::size_t stride = static_cast<std::size_t>(job.width) * 3;
            if (isCmyk) cmyk = static_cast<std::uint8_t*>(std::malloc(static_cast<std::size_t>(job.width) * 4));
            while (cinfo.output_scanline < cinfo.output_height) {
                std::uint8_t* row = job.pixels->data() + stride * cinfo.output_scanline;
                JSAMPROW target = isCmyk ? cmyk : row;
                if (!target) break;
                jpeg_read_scanlines(&cinfo, &target, 1);
                if (isCmyk) {
                    // Adobe writes inverted CMYK; others plain. RGB = (1 - C)(1 - K) in either reading.
                    const bool inverted = cinfo.saw_Adobe_marker;
                    for (unsigned x = 0; x < job.width; ++x) {
                        const std::uint8_t* p = cmyk + 4 * x;
                        const int k = inverted ? p[3] : 255 - p[3];
                        for (int c = 0; c < 3; ++c) {
                            const int v = inverted ? p[c] : 255 - p[c];
                            row[3 * x + c] = static_cast<std::uint8_t>((v * k + 127) / 255);
                        }
                    }
                }
            }
            if (!err.truncated) jpeg_finish_decompress(&cinfo);  // reads up to EOI: may warn too
            if (err.truncated) {
                std::snprintf(job.error, sizeof job.error, "file ends early (truncated)");
                ok = false;
            }
        }
    }
    jpeg_destroy_decompress(&cinfo);
    std::free(cmyk);
    return ok;
}

JpegJob decodeJpeg(const std::string& path, std::string_view bytes, bool headerOnly, std::vector<std::uint8_t>* pixels) {
    JpegJob job = jobOver<JpegJob>(bytes, pixels);
    job.headerOnly = headerOnly;
    if (!runJpeg(job)) throw ParseError(path, "", std::string("JPEG does not decode: ") + job.error);
    checkSize(path, job.width, job.height);
    return job;
}

bool encodeJpeg(std::string& out, const ImageRgb8& image, int quality, char* error, std::size_t errorSize) {
    jpeg_compress_struct cinfo;
    JpegError err;
    cinfo.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = jpegErrorExit;
    // jpeg_mem_dest grows `buffer` with malloc and never frees it; its address escapes, so it
    // is in memory (not a register) when an error jumps back here.
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    if (setjmp(err.jump)) {
        std::snprintf(error, errorSize, "%s", err.message);
        jpeg_destroy_compress(&cinfo);
        std::free(buffer);
        return false;
    }
    jpeg_create_compress(&cinfo);
    jpeg_mem_dest(&cinfo, &buffer, &size);
    cinfo.image_width = static_cast<JDIMENSION>(image.width);
    cinfo.image_height = static_cast<JDIMENSION>(image.height);
    cinfo.input_components = 3;
    cinfo.in_color_space = JCS_RGB;
    jpeg_set_defaults(&cinfo);
    jpeg_set_quality(&cinfo, std::clamp(quality, 1, 100), TRUE);
    jpeg_start_compress(&cinfo, TRUE);
    const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
    while (cinfo.next_scanline < cinfo.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(image.data.data() + stride * cinfo.next_scanline);
        jpeg_write_scanlines(&cinfo, &row, 1);
    }
    jpeg_finish_compress(&cinfo);
    bool ok = true;
    try {
        out.assign(reinterpret_cast<const char*>(buffer), size);
    } catch (...) {
        std::snprintf(error, errorSize, "out of memory");
        ok = false;
    }
    jpeg_destroy_compress(&cinfo);
    std::free(buffer);
    return ok;
}

// ---- the rest: stb_image ----------------------------------------------------------------------

ImageRgb8 decodeOther(const std::string& path, std::string_view bytes) {
    int w = 0, h = 0, n = 0;
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int size = static_cast<int>(std::min<std::size_t>(bytes.size(), std::numeric_limits<int>::max()));
    if (!stbi_info_from_memory(data, size, &w, &h, &n))
        throw ParseError(path, "", "not an image this build can decode (PNG, JPEG, BMP, TGA, GIF, PNM, PSD, HDR)");
    checkSize(path, static_cast<std::uint64_t>(w), static_cast<std::uint64_t>(h));
    stbi_uc* pixels = stbi_load_from_memory(data, size, &w, &h, &n, 3);
    if (!pixels) throw ParseError(path, "", std::string("image does not decode: ") + stbi_failure_reason());
    ImageRgb8 out(w, h);
    std::memcpy(out.data.data(), pixels, out.data.size());
    stbi_image_free(pixels);
    return out;
}

std::string lowerExt(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

void checkImage(const std::string& path, int width, int height, std::size_t bytes, int channels) {
    if (width <= 0 || height <= 0) throw InvalidArgumentError(path + ": cannot write an empty image");
    if (bytes != static_cast<std::size_t>(width) * height * channels)
        throw InvalidArgumentError(path + ": image data does not match its size " + std::to_string(width) + "x" + std::to_string(height));
}

void writeEncoded(const std::string& path, const std::uint8_t* pixels, int width, int height, int channels,
                  const ImageWriteOptions& o, const ImageRgb8* rgb) {
    const std::string ext = lowerExt(path);
    std::string bytes;
    if (ext == ".png") {
        PngSink sink;
        if (!encodePng(sink, pixels, width, height, channels, o)) throw IoError(path, std::string("cannot encode PNG: ") + sink.error);
        bytes = std::move(sink.bytes);
    } else if (ext == ".jpg" || ext == ".jpeg") {
        ImageRgb8 expanded;
        if (!rgb) {  // grey → RGB; JPEG label maps are lossy anyway, this is for viewing
            expanded = ImageRgb8(width, height);
            for (std::size_t i = 0; i < static_cast<std::size_t>(width) * height; ++i)
                expanded.data[3 * i] = expanded.data[3 * i + 1] = expanded.data[3 * i + 2] = pixels[i];
            rgb = &expanded;
        }
        char error[JMSG_LENGTH_MAX] = {};
        if (!encodeJpeg(bytes, *rgb, o.jpegQuality, error, sizeof error)) throw IoError(path, std::string("cannot encode JPEG: ") + error);
    } else {
        throw UnsupportedError(path, "cannot write images as '" + ext + "' (writable: .png .jpg .jpeg)");
    }
    writeFileAtomically(path, bytes);
}

}  // namespace

ImageRgb8 loadImage(const std::string& path) {
    const io_detail::MappedFile file = openImage(path);
    const std::string_view bytes = file.view();
    ImageRgb8 out;
    switch (sniff(bytes)) {
        case Codec::Png: {
            const PngJob job = decodePng(path, bytes, PngWant::Rgb, &out.data);
            out.width = static_cast<int>(job.width);
            out.height = static_cast<int>(job.height);
            return out;
        }
        case Codec::Jpeg: {
            const JpegJob job = decodeJpeg(path, bytes, false, &out.data);
            out.width = static_cast<int>(job.width);
            out.height = static_cast<int>(job.height);
            return out;
        }
        case Codec::Other: break;
    }
    if (bytes.empty()) throw ParseError(path, "", "empty file, not an image");
    return decodeOther(path, bytes);
}

ImageGray8 loadLabelMap(const std::string& path) {
    const io_detail::MappedFile file = openImage(path);
    const std::string_view bytes = file.view();
    const Codec codec = sniff(bytes);
    if (codec == Codec::Jpeg) throw ParseError(path, "", "not a label map: a JPEG (lossy) cannot hold class ids; expected a palette or 8-bit grey PNG");
    if (codec != Codec::Png) throw ParseError(path, "", "not a label map: not a PNG; expected a palette or 8-bit grey PNG");
    ImageGray8 out;
    const PngJob job = decodePng(path, bytes, PngWant::Indices, &out.data);
    if (job.refused)
        throw ParseError(path, "", "not a label map: a " + pngKind(job.colorType, job.bitDepth) +
                                       " holds colours, not class ids; expected a palette or 8-bit grey PNG");
    out.width = static_cast<int>(job.width);
    out.height = static_cast<int>(job.height);
    return out;
}

PixelRect imageBounds(const std::string& path) {
    const io_detail::MappedFile file = openImage(path);
    const std::string_view bytes = file.view();
    switch (sniff(bytes)) {
        case Codec::Png: {
            const PngJob job = decodePng(path, bytes, PngWant::Header, nullptr);
            return {0, 0, static_cast<int>(job.width), static_cast<int>(job.height)};
        }
        case Codec::Jpeg: {
            const JpegJob job = decodeJpeg(path, bytes, true, nullptr);
            return {0, 0, static_cast<int>(job.width), static_cast<int>(job.height)};
        }
        case Codec::Other: break;
    }
    const ImageRgb8 image = loadImage(path);
    return {0, 0, image.width, image.height};
}

void saveImage(const std::string& path, const ImageRgb8& image, const ImageWriteOptions& options) {
    checkImage(path, image.width, image.height, image.data.size(), 3);
    writeEncoded(path, image.data.data(), image.width, image.height, 3, options, &image);
}

void saveImage(const std::string& path, const ImageGray8& image, const ImageWriteOptions& options) {
    checkImage(path, image.width, image.height, image.data.size(), 1);
    writeEncoded(path, image.data.data(), image.width, image.height, 1, options, nullptr);
}

std::string encodePngBytes(const ImageRgb8& image, const std::string& what, const ImageWriteOptions& options) {
    checkImage(what, image.width, image.height, image.data.size(), 3);
    PngSink sink;
    if (!encodePng(sink, image.data.data(), image.width, image.height, 3, options)) throw IoError(what, std::string("cannot encode PNG: ") + sink.error);
    return std::move(sink.bytes);
}

}  // namespace fenestra
