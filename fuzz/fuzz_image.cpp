// libFuzzer target: image files through loadImage and imageBounds (OpenCV imgcodecs; PNG, JPEG, BMP, TIFF … sniffed by content).
#include "fuzz_input.h"
#include "algo/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".png");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::imageBounds(path); });
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::loadImage(path); });
    return 0;
}
