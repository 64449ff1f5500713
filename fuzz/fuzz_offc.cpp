// libFuzzer target: coded planar mesh templates (.offc), through the file reader.
#include "fuzz_input.h"
#include "io/offc_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".offc");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readCodedMesh(path); });
    return 0;
}
