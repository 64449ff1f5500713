#include "algo/image.h"

#include "model/atomic_file.h"
#include "model/error.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>

namespace fenestra {
namespace {

cv::Mat readMat(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "no such image file");
    cv::Mat bgr;
    try {
        bgr = cv::imread(path, cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
        throw ParseError(path, "", std::string("image does not decode: ") + e.what());
    }
    if (bgr.empty()) throw ParseError(path, "", "not an image this build can decode (corrupt or unknown format)");
    return bgr;
}

void writeMat(const std::string& path, const cv::Mat& mat) {
    const std::string ext = std::filesystem::path(path).extension().string();
    std::vector<unsigned char> bytes;
    try {
        if (!cv::imencode(ext.empty() ? ".png" : ext, mat, bytes)) throw IoError(path, "cannot encode image");
    } catch (const cv::Exception& e) {
        throw IoError(path, std::string("cannot encode image: ") + e.what());
    }
    writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

ImageRgb8 loadImage(const std::string& path) {
    cv::Mat bgr = readMat(path);
    ImageRgb8 out(bgr.cols, bgr.rows);
    cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, out.data.data());
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return out;
}

PixelRect imageBounds(const std::string& path) {
    // imread is the only portable size query OpenCV offers; images here are ~1 MP so this is cheap.
    cv::Mat m = readMat(path);
    return {0, 0, m.cols, m.rows};
}

void saveImage(const std::string& path, const ImageRgb8& image) {
    cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    writeMat(path, bgr);
}

void saveImage(const std::string& path, const ImageGray8& image) {
    cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data.data()));
    writeMat(path, gray);
}

}  // namespace fenestra
