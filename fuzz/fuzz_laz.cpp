// libFuzzer target: LAZ (LASzip-compressed LAS, point-wise and layered chunks) through
// readPointCloud, and COPC through CopcReader: the hierarchy, a query of the whole root cube to
// depth 3, and the records' conversion to a cloud.
#include "fuzz_input.h"
#include "io/laz/copc.h"
#include "io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".laz");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::readPointCloud(path); });
    fenestra::fuzz::expectOnlyFenestraErrors([&] {
        if (!fenestra::laz::CopcReader::isCopc(path)) return;
        fenestra::laz::CopcReader r(path);
        (void)r.allNodes();
        (void)r.toCloud(r.query(r.rootCube(), 3));
    });
    return 0;
}
