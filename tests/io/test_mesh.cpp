// Meshes: OBJ/OFF/PLY round trips with a georeferenced origin, labels through OBJ groups, corrupt
// files, and mergeCoplanarFaces on cases with a known answer.

#include "io/mesh_io.h"
#include "io_test_util.h"

#include <map>

using namespace fenestra;
using namespace fenestra::test;

namespace {

/// A unit-ish box (8 vertices, 12 triangles) far from the origin, labelled like a building.
Mesh triangulatedBox(glm::dvec3 origin) {
    Mesh m;
    m.origin = origin;
    const double w = 10, d = 6, h = 8;
    m.vertices = {{0, 0, 0}, {w, 0, 0}, {w, d, 0}, {0, d, 0}, {0, 0, h}, {w, 0, h}, {w, d, h}, {0, d, h}};
    const std::vector<std::vector<std::uint32_t>> quads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    const char* labels[6] = {"GroundSurface", "RoofSurface", "WallSurface", "WallSurface", "WallSurface", "WallSurface"};
    for (int q = 0; q < 6; ++q) {
        const auto& f = quads[q];
        m.faces.push_back({f[0], f[1], f[2]});
        m.faces.push_back({f[0], f[2], f[3]});
        m.faceLabels.push_back(labels[q]);
        m.faceLabels.push_back(labels[q]);
    }
    return m;
}

void expectSameMesh(const Mesh& a, const Mesh& b, double tol) {
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    ASSERT_EQ(a.faces, b.faces);
    for (std::uint32_t v = 0; v < a.vertices.size(); ++v) ASSERT_LT(glm::length(a.world(v) - b.world(v)), tol) << v;
}

}  // namespace

TEST(MeshIo, RoundTripsThroughObjOffAndPlyKeepWorldCoordinates) {
    TempDir dir;
    const Mesh m = triangulatedBox(glm::dvec3(691234.0, 5334567.0, 520.0));
    for (const char* name : {"box.obj", "box.off", "box.ply"}) {
        writeMesh(dir.file(name), m);
        MeshFileInfo info;
        const Mesh r = readMesh(dir.file(name), &info);
        expectSameMesh(m, r, 1e-9);
        EXPECT_NE(r.origin, glm::dvec3(0.0)) << name;  // the reader picks a shift again
        EXPECT_FALSE(info.format.empty());
    }
    const Mesh obj = readMesh(dir.file("box.obj"));
    EXPECT_EQ(obj.faceLabels, m.faceLabels);  // labels travel as OBJ groups
    const Mesh ply = readMesh(dir.file("box.ply"));
    EXPECT_EQ(ply.faceLabels, m.faceLabels);  // and as a PLY face property named by comments
    EXPECT_TRUE(readMesh(dir.file("box.off")).faceLabels.empty());  // OFF has no place for them
}

TEST(MeshIo, ObjPolygonsAndAsciiPly) {
    TempDir dir;
    writeBytes(dir.file("q.obj"), "# quad and pentagon\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 4\nf 4/1 3/1 5/1\n");
    const Mesh q = readMesh(dir.file("q.obj"));
    ASSERT_EQ(q.faces.size(), 2u);
    EXPECT_EQ(q.faces[0].size(), 4u);  // not triangulated
    EXPECT_EQ(q.faces[1], (std::vector<std::uint32_t>{3, 2, 4}));
    writeBytes(dir.file("a.ply"), "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                                  "element face 1\nproperty list uchar uint vertex_index\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    const Mesh p = readMesh(dir.file("a.ply"));
    ASSERT_EQ(p.faces.size(), 1u);
    EXPECT_EQ(p.faces[0], (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

TEST(MeshIo, CorruptFilesNameTheProblem) {
    TempDir dir;
    writeBytes(dir.file("a.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    std::string msg = messageOf<ParseError>([&] { readMesh(dir.file("a.off")); });
    EXPECT_NE(msg.find("a.off: line 6: face 0 of 1 refers to vertex 7, but there are only 3 vertices"), std::string::npos) << msg;
    writeBytes(dir.file("b.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n");
    msg = messageOf<ParseError>([&] { readMesh(dir.file("b.off")); });
    EXPECT_NE(msg.find("b.off: line 4: file ends inside vertex 2 of 3"), std::string::npos) << msg;
    writeBytes(dir.file("c.off"), "PLY\n");
    EXPECT_NE(messageOf<ParseError>([&] { readMesh(dir.file("c.off")); }).find("not an OFF file"), std::string::npos);
    writeBytes(dir.file("d.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    msg = messageOf<ParseError>([&] { readMesh(dir.file("d.obj")); });
    EXPECT_NE(msg.find("d.obj: line 4: face refers to vertex 9, but only 3 vertices are defined before it"), std::string::npos) << msg;
    writeBytes(dir.file("e.obj"), "v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n");
    msg = messageOf<ParseError>([&] { readMesh(dir.file("e.obj")); });
    EXPECT_NE(msg.find("e.obj: line 3: 'one' is not a number (in a vertex)"), std::string::npos) << msg;
    // A truncated binary PLY mesh.
    writeMesh(dir.file("full.ply"), triangulatedBox(glm::dvec3(0.0)));
    const std::string full = readBytes(dir.file("full.ply"));
    writeBytes(dir.file("cut.ply"), full.substr(0, full.size() - 7));
    msg = messageOf<ParseError>([&] { readMesh(dir.file("cut.ply")); });
    EXPECT_NE(msg.find("cut.ply: byte " + std::to_string(full.size() - 7) + ": file ends inside face 11 of 12"), std::string::npos) << msg;
    EXPECT_NE(messageOf<IoError>([&] { readMesh(dir.file("missing.obj")); }).find("missing.obj: cannot open"), std::string::npos);
    EXPECT_THROW(writeMesh(dir.file("x.gml"), Mesh{}), UnsupportedError);
}

TEST(MergeCoplanar, TriangulatedBoxBecomesSixQuads) {
    const Mesh m = triangulatedBox(glm::dvec3(0.0));
    const Mesh r = mergeCoplanarFaces(m);
    ASSERT_EQ(r.faces.size(), 6u);
    std::map<std::string, int> labels;
    for (std::size_t f = 0; f < r.faces.size(); ++f) {
        EXPECT_EQ(r.faces[f].size(), 4u);
        ++labels[r.faceLabels[f]];
    }
    EXPECT_EQ(labels["WallSurface"], 4);
    EXPECT_EQ(labels["RoofSurface"], 1);
    EXPECT_EQ(r.vertices.size(), 8u);
}

TEST(MergeCoplanar, WeldsDuplicatedVerticesAndRemovesPrivateCollinearOnes) {
    // A wall split into two quads per storey, each with its own vertices (as CityGML files do).
    Mesh m;
    m.vertices = {{0, 0, 0}, {4, 0, 0}, {4, 0, 3}, {0, 0, 3}, {0, 0, 3.0000001}, {4, 0, 3.0000001}, {4, 0, 6}, {0, 0, 6}};
    m.faces = {{0, 1, 2, 3}, {4, 5, 6, 7}};
    const Mesh r = mergeCoplanarFaces(m, 1.0, 1e-3);
    ASSERT_EQ(r.faces.size(), 1u);
    EXPECT_EQ(r.faces[0].size(), 4u);  // the storey line's vertices were only used by this wall
    EXPECT_TRUE(r.faceLabels.empty());
}

TEST(MergeCoplanar, KeepsCornersAndNonCoplanarFacesAndHoles) {
    // An L-shaped roof of two squares at a 10 degree angle: not merged with 1 degree tolerance.
    Mesh bent;
    const double s = std::sin(10.0 * M_PI / 180.0), c = std::cos(10.0 * M_PI / 180.0);
    bent.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1 + c, 0, s}, {1 + c, 1, s}};
    bent.faces = {{0, 1, 2, 3}, {1, 4, 5, 2}};
    EXPECT_EQ(mergeCoplanarFaces(bent, 1.0).faces.size(), 2u);
    EXPECT_EQ(mergeCoplanarFaces(bent, 15.0, 1e-3).faces.size(), 2u);  // off the seed plane
    EXPECT_EQ(mergeCoplanarFaces(bent, 15.0, 0.5).faces.size(), 1u);
    // A square ring of 8 quads around a hole: the merged outline would have a hole, so kept.
    Mesh ring;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) ring.vertices.emplace_back(x, y, 0);
    auto id = [](int x, int y) { return static_cast<std::uint32_t>(y * 4 + x); };
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x)
            if (!(x == 1 && y == 1)) ring.faces.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)});
    EXPECT_EQ(mergeCoplanarFaces(ring).faces.size(), 8u);
    // A slowly curving surface: tolerance is checked against the seed, so it does not all merge.
    Mesh curve;
    for (int i = 0; i <= 40; ++i) {
        const double a = i * 0.3 * M_PI / 180.0;
        curve.vertices.emplace_back(std::sin(a) * 200, 0, std::cos(a) * 200 - 200);
        curve.vertices.emplace_back(std::sin(a) * 200, 1, std::cos(a) * 200 - 200);
    }
    for (std::uint32_t i = 0; i < 40; ++i) curve.faces.push_back({2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1});
    const Mesh rc = mergeCoplanarFaces(curve, 1.0, 0.5);  // 0.3 degrees per face: about 4 faces per region
    EXPECT_GT(rc.faces.size(), 4u);
    EXPECT_LT(rc.faces.size(), 40u);
}
