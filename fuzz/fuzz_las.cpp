// libFuzzer target: LAS 1.0-1.4 point clouds (all point formats, extra-bytes VLRs).
#include "fuzz_input.h"
#include "io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".las");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readPointCloud(path); });
    return 0;
}
