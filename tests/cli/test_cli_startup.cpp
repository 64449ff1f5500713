// What fenestra-cli maps at start-up (issue 10): no OpenCV (nor GDAL, lapack, gfortran that it
// brought) ever, libcitygml only
// when a CityGML file is read (through the dlopen'ed module, io/citygml_io.h), and a clear error
// when that module is missing. Uses the dynamic loader's own trace (LD_DEBUG=files).

#include "cli_runner.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>

using fenestra::test::runCli;
using fenestra::test::TempDir;

namespace {

void writeSmallPly(const std::string& path) {
    std::ofstream f(path, std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0.5f};
    f.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
}

std::string quad(double x0, double y0, double x1, double y1, double z0, double z1) {
    char s[512];
    std::snprintf(s, sizeof s,
                  "<bldg:boundedBy><bldg:WallSurface><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember><gml:Polygon><gml:exterior>"
                  "<gml:LinearRing><gml:posList>%g %g %g %g %g %g %g %g %g %g %g %g %g %g %g</gml:posList></gml:LinearRing>"
                  "</gml:exterior></gml:Polygon></gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:WallSurface></bldg:boundedBy>",
                  x0, y0, z0, x1, y1, z0, x1, y1, z1, x0, y0, z1, x0, y0, z0);
    return s;
}

void writeWallGml(const std::string& path) {
    std::ofstream f(path);
    f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" "
         "xmlns:bldg=\"http://www.opengis.net/citygml/building/2.0\" xmlns:gml=\"http://www.opengis.net/gml\">"
         "<core:cityObjectMember><bldg:Building gml:id=\"B1\">"
      << quad(0, 0, 10, 0, 0, 8) << quad(10, 0, 10, 6, 0, 8) << "</bldg:Building></core:cityObjectMember></core:CityModel>\n";
}

}  // namespace

TEST(CliStartup, InfoOnAPlyMapsNeitherLibcitygmlNorOpenCv) {
    TempDir dir;
    writeSmallPly(dir.file("p.ply"));
    const auto r = runCli("info " + dir.file("p.ply") + " --json", "LD_DEBUG=files");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("\"points\":3"), std::string::npos) << r.lastLine();
    EXPECT_NE(r.output.find("file=libc.so.6"), std::string::npos) << "LD_DEBUG trace missing: " << r.output.substr(0, 400);
    EXPECT_EQ(r.output.find("libcitygml"), std::string::npos);
    EXPECT_EQ(r.output.find("libfenestra_citygml"), std::string::npos);
    EXPECT_EQ(r.output.find("libopencv"), std::string::npos);
    EXPECT_EQ(r.output.find("libgdal"), std::string::npos);
    EXPECT_EQ(r.output.find("liblapack"), std::string::npos);
    EXPECT_EQ(r.output.find("libgfortran"), std::string::npos);
    EXPECT_EQ(r.output.find("libxerces"), std::string::npos);
}

TEST(CliStartup, CityGmlIsReadThroughTheModuleLoadedOnDemand) {
    TempDir dir;
    writeWallGml(dir.file("wall.gml"));
    const auto r = runCli("info " + dir.file("wall.gml") + " --json", "LD_DEBUG=files");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("\"faces\":2"), std::string::npos) << r.output.substr(0, 300);  // the loader trace follows the JSON
    EXPECT_NE(r.output.find("libfenestra_citygml.so"), std::string::npos);
    EXPECT_NE(r.output.find("libcitygml"), std::string::npos);
}

TEST(CliStartup, MissingModuleIsAClearUnsupportedError) {
    TempDir dir;
    writeWallGml(dir.file("wall.gml"));
    const auto r = runCli("info " + dir.file("wall.gml"), "FENESTRA_CITYGML_MODULE=" + dir.file("nowhere.so"));
    EXPECT_EQ(r.exitCode, 5) << r.output;
    EXPECT_NE(r.output.find("wall.gml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("CityGML support is not available"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nowhere.so: no such file"), std::string::npos) << r.output;
    // A file that is not a shared object: dlopen's own reason is passed on.
    std::ofstream(dir.file("bad.so")) << "not an ELF file\n";
    const auto bad = runCli("info " + dir.file("wall.gml"), "FENESTRA_CITYGML_MODULE=" + dir.file("bad.so"));
    EXPECT_EQ(bad.exitCode, 5) << bad.output;
    EXPECT_NE(bad.output.find("bad.so:"), std::string::npos) << bad.output;
}
