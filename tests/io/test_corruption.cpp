// Damaged files never crash a reader and never throw anything but fenestra::Error: every format's
// valid file is truncated at many offsets and has random bytes overwritten (fixed seeds).

#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "io_test_util.h"
#include "las_test_writer.h"

#include <random>

using namespace fenestra;
using namespace fenestra::test;

namespace {

enum class Kind { Cloud, Mesh };

/// Reads `bytes` as `name`; returns true when it succeeded, false for a fenestra::Error.
bool tryRead(const TempDir& dir, const std::string& name, const std::string& bytes, Kind kind) {
    const std::string path = dir.file(name);
    writeBytes(path, bytes);
    try {
        if (kind == Kind::Cloud)
            readPointCloud(path);
        else
            readMesh(path);
        return true;
    } catch (const fenestra::Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << "message must start with the path: " << e.what();
        return false;
    }
    // Any other exception escapes and fails the test.
}

void hammer(const std::string& name, const std::string& valid, Kind kind) {
    TempDir dir;
    ASSERT_TRUE(tryRead(dir, name, valid, kind)) << name << " must read when intact";
    std::size_t failures = 0;
    const std::size_t step = std::max<std::size_t>(1, valid.size() / 97);
    for (std::size_t cut = 0; cut < valid.size(); cut += step) failures += !tryRead(dir, name, valid.substr(0, cut), kind);
    EXPECT_GT(failures, 0u) << name << ": truncation was never detected";
    std::mt19937 rng(1234);
    for (int round = 0; round < 150; ++round) {
        std::string s = valid;
        const int flips = 1 + static_cast<int>(rng() % 8);
        for (int k = 0; k < flips; ++k) s[rng() % s.size()] = static_cast<char>(rng() & 0xFF);
        tryRead(dir, name, s, kind);
    }
}

PointCloud smallCloud() {
    PointCloud c;
    for (int i = 0; i < 200; ++i) {
        c.positions.emplace_back(0.1f * i, 2.0f, -1.0f * i);
        c.colors.emplace_back(i, 0, 255);
        c.intensity.push_back(static_cast<float>(i));
    }
    return c;
}

}  // namespace

TEST(Corruption, PointCloudReadersOnlyThrowFenestraErrors) {
    TempDir dir;
    const PointCloud c = smallCloud();
    writePointCloud(dir.file("a.ply"), c);
    hammer("a.ply", readBytes(dir.file("a.ply")), Kind::Cloud);
    writePointCloud(dir.file("a.xyz"), c);
    hammer("a.xyz", readBytes(dir.file("a.xyz")), Kind::Cloud);
    std::string ascii = "ply\nformat ascii 1.0\nelement vertex 50\nproperty float x\nproperty float y\nproperty float z\n"
                        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 50; ++i) ascii += std::to_string(i) + " 1.5 -2\n";
    ascii += "3 0 1 2\n";
    hammer("b.ply", ascii, Kind::Cloud);
    LasSpec spec;
    spec.minor = 4;
    spec.format = 7;
    for (int i = 0; i < 100; ++i) {
        spec.points.emplace_back(1000.0 + i, 2000.0, 3.0);
        spec.rgb.push_back({1000, 2000, 3000});
    }
    spec.extras = {LasExtraDim{"NormalX", 9, 0.0, std::vector<double>(100, 1.0)}};
    hammer("a.las", makeLas(spec), Kind::Cloud);
    std::string pcd = "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 64\nHEIGHT 1\nPOINTS 64\nDATA binary\n";
    for (int i = 0; i < 64; ++i) {
        appendLE<float>(pcd, static_cast<float>(i));
        appendLE<float>(pcd, 0.0f);
        appendLE<float>(pcd, 1.0f);
        appendLE<std::uint32_t>(pcd, 0x00FF8000u);
    }
    hammer("a.pcd", pcd, Kind::Cloud);
}

TEST(Corruption, MeshReadersOnlyThrowFenestraErrors) {
    TempDir dir;
    Mesh m;
    for (int i = 0; i < 30; ++i) m.vertices.emplace_back(i, i % 3, 0.5 * i);
    for (std::uint32_t i = 0; i + 2 < 30; ++i) m.faces.push_back({i, i + 1, i + 2});
    for (const char* name : {"m.ply", "m.off", "m.obj"}) {
        writeMesh(dir.file(name), m);
        hammer(name, readBytes(dir.file(name)), Kind::Mesh);
    }
    const std::string cj = R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.01,0.01,0.01],"translate":[0,0,0]},
"CityObjects":{"a":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2","boundaries":[[[0,1,2,3]],[[0,1,2]]],
"semantics":{"surfaces":[{"type":"WallSurface"}],"values":[0,null]}}]}},"vertices":[[0,0,0],[100,0,0],[100,0,100],[0,0,100]]})";
    hammer("a.city.json", cj, Kind::Mesh);
}
