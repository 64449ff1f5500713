// libFuzzer target: image files through loadImage and imageBounds (OpenCV imgcodecs; PNG, JPEG, BMP, TIFF … sniffed by content).
#include "fuzz_input.h"
#if __has_include("io/image_io.h")  // image IO moves from algo/ to io/ (issue 10)
#include "io/image_io.h"
#else
#include "algo/image.h"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".png");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::imageBounds(path); });
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::loadImage(path); });
    return 0;
}
