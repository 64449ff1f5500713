// libFuzzer target: PLY point clouds and meshes (ASCII and binary), read as both.
#include "fuzz_input.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".ply");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readPointCloud(path); });
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readMesh(path); });
    return 0;
}
