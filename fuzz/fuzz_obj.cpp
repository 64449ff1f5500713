// libFuzzer target: OBJ meshes (tinyobjloader + our face/group handling).
#include "fuzz_input.h"
#include "io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".obj");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readMesh(path); });
    return 0;
}
