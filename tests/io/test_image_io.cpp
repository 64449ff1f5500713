// io/image_io.h: PNG (libpng) and JPEG (libjpeg-turbo) decoding/encoding without OpenCV. Palette
// PNGs are built here by a minimal independent encoder (stored zlib blocks, our own CRC), so the
// index reading of label maps is checked against bytes libpng never wrote.

#include "io/image_io.h"

#include "io_test_util.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

using namespace fenestra;
using fenestra::test::appendBE;
using fenestra::test::readBytes;
using fenestra::test::TempDir;
using fenestra::test::writeBytes;

namespace {

std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

void chunk(std::string& png, const std::string& type, const std::string& data) {
    appendBE<std::uint32_t>(png, static_cast<std::uint32_t>(data.size()));
    const std::string body = type + data;
    png += body;
    appendBE<std::uint32_t>(png, crc32(body));
}

/// A PNG of `bitDepth`-bit samples of colour type `colorType` (0 grey, 2 RGB, 3 palette) with one
/// sample per pixel given in `samples` (row-major; for RGB three per pixel), zlib stored blocks.
std::string makePng(int w, int h, int bitDepth, int colorType, const std::vector<int>& samples,
                    const std::vector<std::array<std::uint8_t, 3>>& palette = {}) {
    std::string png("\x89PNG\r\n\x1a\n", 8);
    std::string ihdr;
    appendBE<std::uint32_t>(ihdr, static_cast<std::uint32_t>(w));
    appendBE<std::uint32_t>(ihdr, static_cast<std::uint32_t>(h));
    ihdr += static_cast<char>(bitDepth);
    ihdr += static_cast<char>(colorType);
    ihdr += std::string(3, '\0');
    chunk(png, "IHDR", ihdr);
    if (colorType == 3) {
        std::string plte;
        for (const auto& c : palette) plte += std::string(reinterpret_cast<const char*>(c.data()), 3);
        chunk(png, "PLTE", plte);
    }
    const int perPixel = colorType == 2 ? 3 : 1;
    std::string raw;
    for (int y = 0; y < h; ++y) {
        raw += '\0';  // filter: none
        int acc = 0, bits = 0;
        for (int x = 0; x < w * perPixel; ++x) {
            acc = (acc << bitDepth) | samples[static_cast<std::size_t>(y * w * perPixel + x)];
            bits += bitDepth;
            if (bits == 8) {
                raw += static_cast<char>(acc);
                acc = bits = 0;
            }
        }
        if (bits) raw += static_cast<char>(acc << (8 - bits));
    }
    std::string z("\x78\x01", 2);
    z += '\x01';  // one final stored block
    z += static_cast<char>(raw.size() & 0xff);
    z += static_cast<char>(raw.size() >> 8);
    z += static_cast<char>(~raw.size() & 0xff);
    z += static_cast<char>((~raw.size() >> 8) & 0xff);
    z += raw;
    std::uint32_t a = 1, b = 0;
    for (unsigned char c : raw) {
        a = (a + c) % 65521;
        b = (b + a) % 65521;
    }
    appendBE<std::uint32_t>(z, (b << 16) | a);
    chunk(png, "IDAT", z);
    chunk(png, "IEND", "");
    return png;
}

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(ImageIo, PaletteLabelMapGivesIndicesAndLoadImageGivesPaletteColours) {
    TempDir dir;
    const int w = 7, h = 3;
    std::vector<int> idx;
    for (int i = 0; i < w * h; ++i) idx.push_back((i * 5) % 13);
    std::vector<std::array<std::uint8_t, 3>> pal;
    for (int i = 0; i < 13; ++i) pal.push_back({static_cast<std::uint8_t>(20 * i), static_cast<std::uint8_t>(255 - 7 * i), 42});
    writeBytes(dir.file("p8.png"), makePng(w, h, 8, 3, idx, pal));
    const ImageGray8 labels = loadLabelMap(dir.file("p8.png"));
    ASSERT_EQ(labels.width, w);
    ASSERT_EQ(labels.height, h);
    for (int i = 0; i < w * h; ++i) EXPECT_EQ(labels.data[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(i)]) << i;
    const ImageRgb8 rgb = loadImage(dir.file("p8.png"));
    for (int i = 0; i < w * h; ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(rgb.data[static_cast<std::size_t>(3 * i + c)], pal[static_cast<std::size_t>(idx[static_cast<std::size_t>(i)])][static_cast<std::size_t>(c)]);
    // 4-bit palette: indices unpacked one a byte, values unchanged (odd width: a padded last nibble).
    writeBytes(dir.file("p4.png"), makePng(w, h, 4, 3, idx, pal));
    const ImageGray8 l4 = loadLabelMap(dir.file("p4.png"));
    EXPECT_EQ(l4.data, labels.data);
    EXPECT_EQ(imageBounds(dir.file("p4.png")), (PixelRect{0, 0, w, h}));
}

TEST(ImageIo, GreyAndRgbRoundTripsArePixelExact) {
    TempDir dir;
    ImageRgb8 rgb(37, 23);
    for (std::size_t i = 0; i < rgb.data.size(); ++i) rgb.data[i] = static_cast<std::uint8_t>((i * 7919) % 251);
    saveImage(dir.file("rgb.png"), rgb);
    EXPECT_EQ(loadImage(dir.file("rgb.png")).data, rgb.data);
    ImageWriteOptions max;
    max.pngCompression = 9;
    max.pngFiltered = true;
    saveImage(dir.file("rgb9.png"), rgb, max);
    EXPECT_EQ(loadImage(dir.file("rgb9.png")).data, rgb.data);

    ImageGray8 grey(19, 11);
    for (std::size_t i = 0; i < grey.data.size(); ++i) grey.data[i] = static_cast<std::uint8_t>(i % 13);
    saveImage(dir.file("labels.png"), grey);
    EXPECT_EQ(loadLabelMap(dir.file("labels.png")).data, grey.data);  // export-labels → effort --truth
    const ImageRgb8 asRgb = loadImage(dir.file("labels.png"));
    ASSERT_EQ(asRgb.data.size(), grey.data.size() * 3);
    for (std::size_t i = 0; i < grey.data.size(); ++i) EXPECT_EQ(asRgb.data[3 * i + 2], grey.data[i]);
}

TEST(ImageIo, JpegRoundTripIsCloseAndHeaderGivesTheSize) {
    TempDir dir;
    ImageRgb8 img(64, 48);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            std::uint8_t* p = img.at(x, y);
            p[0] = static_cast<std::uint8_t>(4 * x);
            p[1] = static_cast<std::uint8_t>(5 * y);
            p[2] = static_cast<std::uint8_t>(128 + 60 * std::sin(x * 0.2));
        }
    saveImage(dir.file("a.jpg"), img);
    EXPECT_EQ(readBytes(dir.file("a.jpg")).substr(0, 3), std::string("\xff\xd8\xff", 3));
    const ImageRgb8 back = loadImage(dir.file("a.jpg"));
    ASSERT_EQ(back.width, 64);
    ASSERT_EQ(back.height, 48);
    double err = 0;
    for (std::size_t i = 0; i < img.data.size(); ++i) err += std::abs(int(img.data[i]) - int(back.data[i]));
    EXPECT_LT(err / static_cast<double>(img.data.size()), 2.0);  // quality 95 on a smooth image
    EXPECT_EQ(imageBounds(dir.file("a.jpg")), (PixelRect{0, 0, 64, 48}));
}

TEST(ImageIo, BadFilesGiveErrorsNamingTheFile) {
    TempDir dir;
    const std::string missing = dir.file("missing.png");
    EXPECT_THROW(loadImage(missing), IoError);
    EXPECT_NE(errorOf([&] { loadImage(missing); }).find(missing), std::string::npos);

    ImageRgb8 rgb(40, 30);
    for (std::size_t i = 0; i < rgb.data.size(); ++i) rgb.data[i] = static_cast<std::uint8_t>((i * 7919) % 251);  // entropy data dominates the JPEG
    saveImage(dir.file("ok.png"), rgb);
    saveImage(dir.file("ok.jpg"), rgb);
    const std::string png = readBytes(dir.file("ok.png"));
    writeBytes(dir.file("cut.png"), png.substr(0, png.size() / 2));
    EXPECT_THROW(loadImage(dir.file("cut.png")), ParseError);
    EXPECT_NE(errorOf([&] { loadImage(dir.file("cut.png")); }).find("cut.png"), std::string::npos);
    // The header survives the cut: the size is still known without decoding.
    EXPECT_EQ(imageBounds(dir.file("cut.png")), (PixelRect{0, 0, 40, 30}));
    const std::string jpg = readBytes(dir.file("ok.jpg"));
    writeBytes(dir.file("cut.jpg"), jpg.substr(0, jpg.size() / 2));
    EXPECT_NE(errorOf([&] { loadImage(dir.file("cut.jpg")); }).find("truncated"), std::string::npos) << errorOf([&] { loadImage(dir.file("cut.jpg")); });

    writeBytes(dir.file("text.png"), "hello, not an image\n");
    EXPECT_THROW(loadImage(dir.file("text.png")), ParseError);
    writeBytes(dir.file("empty.png"), "");
    EXPECT_THROW(loadImage(dir.file("empty.png")), ParseError);

    // Label maps must hold ids: RGB PNGs and JPEGs are refused with what they are.
    EXPECT_NE(errorOf([&] { loadLabelMap(dir.file("ok.png")); }).find("8-bit RGB PNG"), std::string::npos);
    EXPECT_NE(errorOf([&] { loadLabelMap(dir.file("ok.jpg")); }).find("JPEG"), std::string::npos);

    EXPECT_THROW(saveImage(dir.file("x.bmp"), rgb), UnsupportedError);
    EXPECT_THROW(saveImage(dir.file("x.png"), ImageRgb8()), InvalidArgumentError);
    EXPECT_THROW(saveImage((dir.path() / "no_dir" / "x.png").string(), rgb), IoError);
}

TEST(ImageIo, CmpLabelMapIndicesMatchTheXmlAnnotation) {
    const std::string stem = std::string(FENESTRA_SHARED_DATA) + "/cmp/cmp_b0001";
    if (!std::filesystem::exists(stem + ".png")) GTEST_SKIP() << "CMP data not present";
    const ImageGray8 labels = loadLabelMap(stem + ".png");
    const ImageRgb8 photo = loadImage(stem + ".jpg");
    EXPECT_EQ(labels.width, photo.width);
    EXPECT_EQ(labels.height, photo.height);
    // The xml lists the annotated rectangles (relative coordinates) the label map was painted from;
    // at the centre of a window rectangle the label map says 3 unless something drawn later covers it.
    std::ifstream in(stem + ".xml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string xml = ss.str();  // CMP's xml separates every token by a bare CR
    xml.erase(std::remove_if(xml.begin(), xml.end(), [](char c) { return c == '\r' || c == '\n' || c == ' '; }), xml.end());
    const std::regex object(R"(<x>([0-9.e-]+)</x><x>([0-9.e-]+)</x><y>([0-9.e-]+)</y><y>([0-9.e-]+)</y></points><label>3</label>)");
    int windows = 0, hits = 0;
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), object); it != std::sregex_iterator(); ++it) {
        // CMP's <x> is the row (a fraction of the height), <y> the column.
        const double cy = (std::stod((*it)[1]) + std::stod((*it)[2])) * 0.5 * labels.height;
        const double cx = (std::stod((*it)[3]) + std::stod((*it)[4])) * 0.5 * labels.width;
        ++windows;
        hits += labels.at(static_cast<int>(cx), static_cast<int>(cy)) == 3;
    }
    // Measured: 62 of 74 (the others lie under balconies or blinds drawn later); an expanded
    // palette or RGB values would give almost none.
    EXPECT_EQ(windows, 74);
    EXPECT_GE(hits, 62);
    for (std::uint8_t v : labels.data) ASSERT_LE(v, 12);
}
