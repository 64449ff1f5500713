// libFuzzer target: XYZ/TXT/PTS/CSV text point clouds (one reader; .csv spelled the same).
#include "fuzz_input.h"
#include "io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".xyz");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readPointCloud(path); });
    return 0;
}
