// Sculpting (Peethambaran & Wang 2017, Section 4.4): boxes from face codes checked against boxes
// computed by hand, sculpted walls against analytic volumes and face structure, both boolean paths,
// the fallback, the mesh checks on every output, and bad input.
#include "algo/sculpt/polygon_triangulation.h"
#include "algo/sculpt/sculpt.h"
#include "algo/sculpt/sculpt_boxes.h"
#include "algo/sculpt/sculpt_preview.h"
#include "common/temp_dir.h"
#include "io/mesh_io.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace fenestra;
using namespace fenestra::sculpt;

namespace {

// Closed axis-aligned box, quads counter-clockwise from outside.
Mesh boxModel(glm::dvec3 lo, glm::dvec3 hi, glm::dvec3 origin = glm::dvec3(0.0)) {
    Mesh m;
    m.origin = origin;
    for (int i = 0; i < 8; ++i) m.vertices.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    return m;
}

Mesh merged(const Mesh& a, const Mesh& b) {
    Mesh m = a;
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (auto f : b.faces) {
        for (auto& v : f) v += base;
        m.faces.push_back(f);
    }
    return m;
}

// The wall of the tests: box 20 × 3 × 15 m (x, y, z); the façade is the face y = 0, normal −Y.
const Mesh kWall = boxModel({0, 0, 0}, {20, 3, 15});
constexpr double kWallVolume = 20.0 * 3.0 * 15.0;

lidar::WallFrame2D wallFrame() {
    lidar::WallFrame2D f;
    f.origin = {0, 0, 0};
    f.u = {1, 0, 0};
    f.v = {0, 0, 1};
    f.normal = {0, -1, 0};
    f.width = 20;
    f.height = 15;
    return f;
}

CodedPlanarMesh rect(double w, double h, std::vector<FaceCode> codes) {
    CodedPlanarMesh t;
    t.name = "R";
    t.vertices = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    t.faces.push_back({{0, 1, 2, 3}, std::move(codes)});
    return t;
}

FaceCode code(SculptOp op, double depth, double offset, SculptDirection d) { return {op, depth, offset, d}; }

const FaceCode kRecess = code(SculptOp::Difference, 0.5, 0.0, SculptDirection::Into);

std::vector<FaceCode> balconyCodes() {
    return {code(SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf), code(SculptOp::Difference, 0.5, 0.05, SculptDirection::Down),
            code(SculptOp::Difference, 0.1, 0.0, SculptDirection::Into)};
}

// n windows w × h in a grid of columns 2 m apart and rows 3 m apart, starting at (1, 1).
std::vector<PlacedElement> windows(int n, double w, double h, const FaceCode& c = kRecess) {
    std::vector<PlacedElement> out;
    for (int i = 0; i < n; ++i) {
        PlacedElement e;
        e.cpm = rect(w, h, {c});
        e.frame = wallFrame();
        e.position = {1.0 + 2.0 * (i % 9), 1.0 + 3.0 * (i / 9)};
        out.push_back(e);
    }
    return out;
}

// Three of the paper's balcony f2 on 2 × 1.2 m faces, 3 m apart at wall height 6 m.
std::vector<PlacedElement> threeBalconies() {
    std::vector<PlacedElement> els;
    for (int i = 0; i < 3; ++i) {
        PlacedElement e;
        e.cpm = rect(2.0, 1.2, balconyCodes());
        e.frame = wallFrame();
        e.position = {1.0 + 3.0 * i, 6.0};
        els.push_back(e);
    }
    return els;
}

glm::dvec3 boxLo(const SculptBox& b) {
    glm::dvec3 lo(1e300);
    for (const auto& p : b.base) lo = glm::min(lo, glm::min(p, p + b.extrusion));
    return lo;
}
glm::dvec3 boxHi(const SculptBox& b) {
    glm::dvec3 hi(-1e300);
    for (const auto& p : b.base) hi = glm::max(hi, glm::max(p, p + b.extrusion));
    return hi;
}

void expectNear3(const glm::dvec3& a, const glm::dvec3& b, const char* what) {
    EXPECT_NEAR(a.x, b.x, 1e-12) << what;
    EXPECT_NEAR(a.y, b.y, 1e-12) << what;
    EXPECT_NEAR(a.z, b.z, 1e-12) << what;
}

void expectOk(const Mesh& m, const std::string& what) {
    const MeshCheck c = checkMesh(m);
    EXPECT_TRUE(c.ok()) << what << ": " << c.summary();
}

}  // namespace

TEST(SculptBoxes, RecessIsTheFaceExtrudedIntoTheWall) {
    PlacedElement e;
    e.cpm = rect(1.2, 1.5, {kRecess});
    e.frame = wallFrame();
    e.position = {2.0, 3.0};
    const auto boxes = buildSculptBoxes(e, 7);
    ASSERT_EQ(boxes.size(), 1u);
    const SculptBox& b = boxes[0];
    EXPECT_EQ(b.op, SculptOp::Difference);
    EXPECT_EQ(b.element, 7);
    EXPECT_EQ(b.face, 0);
    EXPECT_EQ(b.code, 0);
    expectNear3(b.extrusion, {0, 0.5, 0}, "into the building is +Y here");
    expectNear3(boxLo(b), {2.0, 0.0, 3.0}, "lo");
    expectNear3(boxHi(b), {3.2, 0.5, 4.5}, "hi");
    EXPECT_NEAR(b.volume(), 1.2 * 1.5 * 0.5, 1e-12);
    // The base is counter-clockwise about the extrusion.
    const auto faces = prismFaces(b);
    ASSERT_EQ(faces.size(), 6u);
    expectNear3(faces[0].normal, {0, -1, 0}, "base cap faces out of the box, against the extrusion");
    expectNear3(faces[1].normal, {0, 1, 0}, "far cap");
}

TEST(SculptBoxes, OffsetShrinksEverySideAndDepthScaleScalesDepth) {
    PlacedElement e;
    e.cpm = rect(1.0, 2.0, {code(SculptOp::Difference, 0.2, 0.1, SculptDirection::Into)});
    e.frame = wallFrame();
    e.position = {4.0, 5.0};
    e.depthScale = 2.5;
    const auto b = buildSculptBoxes(e).at(0);
    expectNear3(boxLo(b), {4.1, 0.0, 5.1}, "lo");
    expectNear3(boxHi(b), {4.9, 0.5, 6.9}, "hi");
}

TEST(SculptBoxes, PaperBalconyF2) {
    // f2 = {+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)$} on a 2 × 1.2 m face at (5, 6) (sculpt_boxes.h).
    PlacedElement e;
    e.cpm = rect(2.0, 1.2, balconyCodes());
    e.frame = wallFrame();
    e.position = {5.0, 6.0};
    const auto boxes = buildSculptBoxes(e);
    ASSERT_EQ(boxes.size(), 3u);
    // B1: the slab, 0.5 m out of the wall (−Y).
    EXPECT_EQ(boxes[0].op, SculptOp::Union);
    expectNear3(boxLo(boxes[0]), {5.0, -0.5, 6.0}, "B1 lo");
    expectNear3(boxHi(boxes[0]), {7.0, 0.0, 7.2}, "B1 hi");
    // B2: difference after union → the entering face along 'd' = the slab's TOP, shrunk 0.05.
    EXPECT_EQ(boxes[1].op, SculptOp::Difference);
    expectNear3(boxLo(boxes[1]), {5.05, -0.45, 6.7}, "B2 lo");
    expectNear3(boxHi(boxes[1]), {6.95, -0.05, 7.2}, "B2 hi");
    expectNear3(boxes[1].extrusion, {0, 0, -0.5}, "B2 goes down from the top");
    // B3: difference after difference → the far face along '$' = B2's back (depth 0.05), 0.1 deep.
    EXPECT_EQ(boxes[2].op, SculptOp::Difference);
    expectNear3(boxLo(boxes[2]), {5.05, -0.05, 6.7}, "B3 lo");
    expectNear3(boxHi(boxes[2]), {6.95, 0.05, 7.2}, "B3 hi");
    expectNear3(boxes[2].extrusion, {0, 0.1, 0}, "B3 goes into the building");
}

TEST(SculptBoxes, SameOpContinuesFromTheFarFace) {
    PlacedElement e;
    e.cpm = rect(1.0, 1.0, {kRecess, code(SculptOp::Difference, 0.2, 0.1, SculptDirection::Into),
                            code(SculptOp::Union, 0.05, 0.0, SculptDirection::OutOf)});
    e.frame = wallFrame();
    e.position = {1.0, 1.0};
    const auto b = buildSculptBoxes(e);
    ASSERT_EQ(b.size(), 3u);
    // Deeper recess behind the back of the first one.
    expectNear3(boxLo(b[1]), {1.1, 0.5, 1.1}, "B2 lo");
    expectNear3(boxHi(b[1]), {1.9, 0.7, 1.9}, "B2 hi");
    // Union after difference along '#': the entering face is B2's back (y = 0.7), the pane grows out of it.
    expectNear3(boxLo(b[2]), {1.1, 0.65, 1.1}, "B3 lo");
    expectNear3(boxHi(b[2]), {1.9, 0.7, 1.9}, "B3 hi");
}

TEST(SculptBoxes, BadInputIsRejected) {
    PlacedElement e;
    e.cpm = rect(1.0, 1.0, {code(SculptOp::Difference, 0.0, 0.0, SculptDirection::Into)});
    e.frame = wallFrame();
    e.position = {1, 1};
    EXPECT_THROW(buildSculptBoxes(e), InvalidArgumentError);  // zero depth
    e.cpm = rect(1.0, 1.0, {kRecess});
    e.position = {19.5, 1};
    EXPECT_THROW(buildSculptBoxes(e), InvalidArgumentError);  // off the wall
    e.position = {1, 1};
    e.depthScale = 0.0;
    EXPECT_THROW(buildSculptBoxes(e), InvalidArgumentError);
    e.depthScale = 1.0;
    e.cpm = rect(1.0, 1.0, {code(SculptOp::Difference, 0.5, 0.0, SculptDirection::Up)});
    EXPECT_THROW(buildSculptBoxes(e), InvalidArgumentError);  // first code not along the normal
    e.cpm = rect(1.0, 1.0, {code(SculptOp::Difference, 0.5, 0.6, SculptDirection::Into)});
    EXPECT_THROW(buildSculptBoxes(e), InvalidArgumentError);  // offset collapses the face
    e.cpm = rect(1.0, 1.0, {kRecess});
    e.frame.u = {2, 0, 0};
    EXPECT_THROW(buildSculptBoxes(e), InvalidArgumentError);  // frame not orthonormal
    try {
        e.frame = wallFrame();
        e.cpm = rect(1.0, 1.0, {kRecess, code(SculptOp::Difference, 0.0, 0.0, SculptDirection::Up)});
        buildSculptBoxes(e, 3);
        FAIL();
    } catch (const InvalidArgumentError& err) {
        EXPECT_NE(std::string(err.what()).find("element 3, face 0, code 1"), std::string::npos) << err.what();
    }
}

TEST(SculptTriangulation, PolygonWithHoles) {
    std::vector<std::vector<glm::dvec2>> rings = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
    double holes = 0.0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const double x = 1 + 2.3 * i, y = 1 + 2.3 * j;
            rings.push_back({{x, y}, {x + 1, y}, {x + 1, y + 1.5}, {x, y + 1.5}});
            holes += 1.5;
        }
    std::vector<std::array<std::uint32_t, 3>> tris;
    ASSERT_TRUE(triangulatePolygon(rings, tris));
    std::vector<glm::dvec2> all;
    for (const auto& r : rings) all.insert(all.end(), r.begin(), r.end());
    double area = 0.0;
    for (const auto& t : tris) {
        const auto &a = all[t[0]], &b = all[t[1]], &c = all[t[2]];
        const double ar = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
        EXPECT_GT(ar, 0.0);
        area += ar;
    }
    EXPECT_NEAR(area, 100.0 - holes, 1e-9);
    EXPECT_EQ(tris.size(), all.size() + 2 * 16 - 2);
}

TEST(Sculpt, WindowRecessesHaveTheAnalyticVolumeAndStructure) {
    const int n = 12;
    const double w = 1.2, h = 1.5, d = 0.5;
    const auto r = sculpt::sculpt(kWall, windows(n, w, h));
    EXPECT_EQ(r.stats.path, "corefinement (staged)");
    EXPECT_TRUE(r.stats.fallbackReason.empty()) << r.stats.fallbackReason;
    EXPECT_EQ(r.stats.boxCount, static_cast<std::size_t>(n));
    EXPECT_EQ(r.stats.operandCount, 1u);  // all cutters of the one stage in one operand
    const MeshCheck c = checkMesh(r.mesh);
    EXPECT_TRUE(c.ok()) << c.summary();
    EXPECT_NEAR(c.volume, kWallVolume - n * w * h * d, 1e-9 * kWallVolume);
    // Face structure after the coplanar merge: 8 box corners + 8 per recess, no Steiner vertices;
    // 5 untouched box faces, 5 faces per recess (4 sides + back), the façade with n holes as
    // (4 + 4n) + 2n − 2 triangles.
    EXPECT_EQ(r.mesh.vertices.size(), static_cast<std::size_t>(8 + 8 * n));
    EXPECT_EQ(r.mesh.faces.size(), static_cast<std::size_t>(5 + 5 * n + (4 + 4 * n) + 2 * n - 2));
    std::size_t quads = 0;
    for (const auto& f : r.mesh.faces) quads += f.size() == 4;
    EXPECT_EQ(quads, static_cast<std::size_t>(5 + 5 * n));
}

TEST(Sculpt, ProtrusionsAddVolume) {
    const int n = 6;
    const auto r = sculpt::sculpt(kWall, windows(n, 1.0, 0.3, code(SculptOp::Union, 0.25, 0.0, SculptDirection::OutOf)));
    expectOk(r.mesh, "sills");
    EXPECT_NEAR(meshVolume(r.mesh), kWallVolume + n * 1.0 * 0.3 * 0.25, 1e-9 * kWallVolume);
}

TEST(Sculpt, BalconyVolumeByHand) {
    const std::vector<PlacedElement> els = threeBalconies();
    // Per balcony: slab 2 × 1.2 × 0.5 = 1.2, hollow 1.9 × 0.4 × 0.5 = 0.38, B3 1.9 × 0.5 × 0.1 = 0.095
    // (half in the slab's back wall, half in the building): +0.725 m³.
    const auto fast = sculpt::sculpt(kWall, els);
    EXPECT_EQ(fast.stats.path, "corefinement (staged)");
    EXPECT_EQ(fast.stats.stageCount, 3u);
    expectOk(fast.mesh, "balconies (fast)");
    EXPECT_NEAR(meshVolume(fast.mesh), kWallVolume + 3 * 0.725, 1e-9 * kWallVolume);
    SculptOptions exact;
    exact.path = SculptOptions::Path::Nef;
    const auto nef = sculpt::sculpt(kWall, els, exact);
    EXPECT_EQ(nef.stats.path, "nef (staged)");
    expectOk(nef.mesh, "balconies (exact)");
    EXPECT_NEAR(meshVolume(nef.mesh), meshVolume(fast.mesh), 1e-9 * kWallVolume);
    // Staging equals Algorithm 1's one-box-at-a-time order.
    SculptOptions seq;
    seq.staged = false;
    const auto one = sculpt::sculpt(kWall, els, seq);
    EXPECT_NE(one.stats.path.find("sequential"), std::string::npos);
    EXPECT_EQ(one.stats.operandCount, 9u);
    expectOk(one.mesh, "balconies (sequential)");
    EXPECT_NEAR(meshVolume(one.mesh), meshVolume(fast.mesh), 1e-9 * kWallVolume);
}

TEST(Sculpt, FastAndExactPathsAgree) {
    auto els = windows(9, 1.2, 1.5);
    auto sills = windows(9, 1.2, 0.2, code(SculptOp::Union, 0.2, 0.0, SculptDirection::OutOf));
    for (auto& s : sills) s.position.y -= 0.4;  // under each window, not touching it
    els.insert(els.end(), sills.begin(), sills.end());
    const auto fast = sculpt::sculpt(kWall, els);
    SculptOptions exact;
    exact.path = SculptOptions::Path::Nef;
    const auto nef = sculpt::sculpt(kWall, els, exact);
    expectOk(fast.mesh, "fast");
    expectOk(nef.mesh, "exact");
    const double expected = kWallVolume - 9 * 1.2 * 1.5 * 0.5 + 9 * 1.2 * 0.2 * 0.2;
    EXPECT_NEAR(meshVolume(fast.mesh), expected, 1e-9 * kWallVolume);
    EXPECT_NEAR(meshVolume(nef.mesh), meshVolume(fast.mesh), 1e-9 * meshVolume(fast.mesh));
}

TEST(Sculpt, RotatedWallAndGlobalOrigin) {
    // The wall of kWall turned 30° about Z, with a big origin as for geo-referenced models.
    const double a = 30.0 * 3.14159265358979323846 / 180.0;
    const glm::dvec3 u(std::cos(a), std::sin(a), 0), nrm(std::sin(a), -std::cos(a), 0);
    Mesh m = kWall;
    m.origin = {500000.0, 5400000.0, 100.0};
    for (auto& p : m.vertices) p = p.x * u + p.y * (-nrm) + glm::dvec3(0, 0, p.z);
    auto els = windows(6, 1.2, 1.5);
    for (auto& e : els) {
        e.frame.u = u;
        e.frame.normal = nrm;
    }
    const auto r = sculpt::sculpt(m, els);
    expectOk(r.mesh, "rotated");
    EXPECT_EQ(r.mesh.origin, m.origin);
    EXPECT_NEAR(meshVolume(r.mesh), kWallVolume - 6 * 1.2 * 1.5 * 0.5, 1e-9 * kWallVolume);
}

TEST(Sculpt, DifferentOpsThatOverlapAreNotStaged) {
    // Element 0: a slab protruding 0.5 m with a later code; element 1: a recess whose box reaches into
    // the slab's region from the side — swapping their order would change the result.
    PlacedElement slab;
    slab.cpm = rect(2.0, 1.0, {code(SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf), code(SculptOp::Union, 1.0, 0.0, SculptDirection::Right)});
    slab.frame = wallFrame();
    slab.position = {2.0, 2.0};
    PlacedElement recess;
    recess.cpm = rect(1.0, 1.0, {code(SculptOp::Difference, 0.5, 0.0, SculptDirection::OutOf)});  // cuts in front of the wall
    recess.frame = wallFrame();
    recess.position = {4.2, 2.0};
    const auto r = sculpt::sculpt(kWall, std::vector<PlacedElement>{slab, recess});
    EXPECT_NE(r.stats.path.find("sequential"), std::string::npos) << r.stats.path;
    expectOk(r.mesh, "sequential");
    // Sequentially: slab 2 × 1 × 0.5, extended 1 m to the right (1 × 1 × 0.5), then the recess
    // removes its overlap with that extension: x ∈ [4.2, 5], 0.8 × 1 × 0.5.
    EXPECT_NEAR(meshVolume(r.mesh), kWallVolume + 1.0 + 0.5 - 0.4, 1e-9 * kWallVolume);
}

TEST(Sculpt, FallsBackToTheExactPathForOverlappingBlocks) {
    // Two overlapping blocks in one mesh (common in downloaded models): corefinement refuses a
    // self-intersecting input, the Nef path unites the blocks first.
    const Mesh blocks = merged(kWall, boxModel({15, 1, 0}, {25, 10, 10}));
    const auto r = sculpt::sculpt(blocks, windows(5, 1.2, 1.5));
    EXPECT_EQ(r.stats.path, "nef (staged)");
    EXPECT_NE(r.stats.fallbackReason.find("intersects itself"), std::string::npos) << r.stats.fallbackReason;
    expectOk(r.mesh, "fallback");
    const double unionVolume = kWallVolume + 10.0 * 9.0 * 10.0 - 5.0 * 2.0 * 10.0;
    EXPECT_NEAR(meshVolume(r.mesh), unionVolume - 5 * 1.2 * 1.5 * 0.5, 1e-9 * unionVolume);
    SculptOptions fastOnly;
    fastOnly.path = SculptOptions::Path::Corefinement;
    EXPECT_THROW(sculpt::sculpt(blocks, windows(5, 1.2, 1.5), fastOnly), InvalidArgumentError);
}

TEST(Sculpt, BadInputGivesInvalidArgument) {
    SculptBox flat;
    flat.base = {{1, 0, 1}, {2, 0, 1}, {2, 0, 2}, {1, 0, 2}};
    flat.extrusion = {0, 0, 0};
    EXPECT_THROW(sculpt::sculpt(kWall, std::vector<SculptBox>{flat}), InvalidArgumentError);
    EXPECT_THROW(sculpt::sculpt(Mesh{}, windows(1, 1, 1)), InvalidArgumentError);
    Mesh open = kWall;
    open.faces.pop_back();
    EXPECT_THROW(sculpt::sculpt(open, windows(1, 1, 1)), InvalidArgumentError);  // both paths refuse an open mesh
    auto off = windows(1, 1, 1);
    off[0].position = {25, 1};
    EXPECT_THROW(sculpt::sculpt(kWall, off), InvalidArgumentError);
}

TEST(Sculpt, NoBoxesGivesTheCoarseModel) {
    const auto r = sculpt::sculpt(kWall, std::vector<SculptBox>{});
    expectOk(r.mesh, "no boxes");
    EXPECT_EQ(r.mesh.faces.size(), 6u);
    EXPECT_NEAR(meshVolume(r.mesh), kWallVolume, 1e-9);
}

TEST(Sculpt, CheckMeshFindsDefects) {
    MeshCheck c = checkMesh(kWall);
    EXPECT_TRUE(c.ok()) << c.summary();
    Mesh open = kWall;
    open.faces.pop_back();
    c = checkMesh(open);
    EXPECT_FALSE(c.closed());
    EXPECT_FALSE(c.ok());
    Mesh flipped = kWall;
    std::reverse(flipped.faces[0].begin(), flipped.faces[0].end());
    c = checkMesh(flipped);
    EXPECT_FALSE(c.oriented());
    const Mesh two = merged(kWall, boxModel({15, 1, 0}, {25, 10, 10}));
    c = checkMesh(two);
    EXPECT_GT(c.selfIntersections, 0u);
    EXPECT_FALSE(c.ok());
    // Two cubes sharing an edge: closed, but a non-manifold edge.
    const Mesh edge = merged(boxModel({0, 0, 0}, {1, 1, 1}), boxModel({1, 1, 0}, {2, 2, 1}));
    Mesh welded = edge;  // weld the shared edge's vertices
    for (auto& f : welded.faces)
        for (auto& v : f) {
            if (v >= 8) {
                const glm::dvec3 p = welded.vertices[v];
                for (std::uint32_t k = 0; k < 8; ++k)
                    if (welded.vertices[k] == p) v = k;
            }
        }
    c = checkMesh(welded);
    EXPECT_FALSE(c.manifold()) << c.summary();
}

TEST(Sculpt, ExportRoundTrip) {
    const auto r = sculpt::sculpt(kWall, windows(4, 1.2, 1.5));
    const double v = meshVolume(r.mesh);
    test::TempDir dir;
    for (const char* ext : {"obj", "ply", "off"}) {
        const std::string path = dir.file(std::string("sculpted.") + ext);
        writeMesh(path, r.mesh);
        const Mesh back = readMesh(path);
        expectOk(back, path);
        EXPECT_NEAR(meshVolume(back), v, 1e-6 * v) << path;
    }
}

TEST(SculptPreview, HolesInTheWallAndBoxesThatFollowTheSlider) {
    const int n = 5;
    SculptPreview p(kWall, windows(n, 1.2, 1.5));
    // 5 untouched faces, the façade as (4 + 4n) + 2n − 2 triangles, per recess its back and 4 walls.
    EXPECT_EQ(p.mesh().faces.size(), static_cast<std::size_t>(5 + (4 + 4 * n) + 2 * n - 2 + 5 * n));
    const auto maxY = [&]() {
        double y = -1e300;
        for (const auto& v : p.mesh().vertices) y = std::max(y, v.y <= 2.9 ? v.y : -1e300);
        return y;
    };
    EXPECT_NEAR(maxY(), 0.5, 1e-12);  // recess backs at 0.5 m into the wall
    p.setDepthScale(1.5);
    EXPECT_NEAR(maxY(), 0.75, 1e-12);
    p.setDepthScale(2, 3.0);
    EXPECT_NEAR(maxY(), 1.5, 1e-12);
    EXPECT_DOUBLE_EQ(p.elements()[2].depthScale, 3.0);
    EXPECT_THROW(p.setDepthScale(99, 1.0), InvalidArgumentError);
    EXPECT_THROW(p.setDepthScale(1, -1.0), InvalidArgumentError);
    EXPECT_NEAR(maxY(), 1.5, 1e-12);  // unchanged by the failed edits
    // Wall triangles cover the façade minus the windows.
    double area = 0.0;
    for (const auto& f : p.mesh().faces) {
        if (f.size() != 3) continue;
        const auto &a = p.mesh().vertices[f[0]], &b = p.mesh().vertices[f[1]], &c = p.mesh().vertices[f[2]];
        if (std::abs(a.y) > 1e-12 || std::abs(b.y) > 1e-12 || std::abs(c.y) > 1e-12) continue;
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    EXPECT_NEAR(area, 20.0 * 15.0 - n * 1.2 * 1.5, 1e-9);
}

TEST(SculptBoxes, TheStartCapIsNotSculptable) {
    // '-#' after '+#': the entering face along '#' would be the slab's back, which lies on the wall
    // (not a face of the model); the only sculptable face along '#' is the slab's front.
    PlacedElement e;
    e.cpm = rect(1.0, 1.0, {code(SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf), code(SculptOp::Difference, 0.1, 0.1, SculptDirection::OutOf)});
    e.frame = wallFrame();
    e.position = {1.0, 1.0};
    const auto b = buildSculptBoxes(e);
    ASSERT_EQ(b.size(), 2u);
    expectNear3(boxLo(b[1]), {1.1, -0.6, 1.1}, "B2 lo");
    expectNear3(boxHi(b[1]), {1.9, -0.5, 1.9}, "B2 hi");
}

TEST(Sculpt, RotatedWallWithBalconies) {
    // Offsets on a rotated frame give shrunk polygons that are only nearly in their planes: the
    // margin and the exact constructions must still give the analytic volume and a clean mesh.
    const double a = 17.0 * 3.14159265358979323846 / 180.0;
    const glm::dvec3 u(std::cos(a), std::sin(a), 0), nrm(std::sin(a), -std::cos(a), 0);
    Mesh m = kWall;
    for (auto& p : m.vertices) p = p.x * u + p.y * (-nrm) + glm::dvec3(0, 0, p.z);
    std::vector<PlacedElement> els = windows(2, 1.2, 1.5);
    for (int i = 0; i < 2; ++i) {
        PlacedElement e;
        e.cpm = rect(2.0, 1.2, balconyCodes());
        e.frame = wallFrame();
        e.position = {6.0 + 3.0 * i, 6.0};
        els.push_back(e);
    }
    for (auto& e : els) {
        e.frame.u = u;
        e.frame.normal = nrm;
    }
    const auto r = sculpt::sculpt(m, els);
    EXPECT_EQ(r.stats.path, "corefinement (staged)") << r.stats.fallbackReason;
    expectOk(r.mesh, "rotated balconies");
    EXPECT_NEAR(meshVolume(r.mesh), kWallVolume - 2 * 1.2 * 1.5 * 0.5 + 2 * 0.725, 1e-9 * kWallVolume) << r.stats.path;
}

// ---- face semantics through sculpting (issue 13) and val3dity-style validity ----------------------

namespace {

glm::dvec3 areaVector(const Mesh& m, const std::vector<std::uint32_t>& f) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < f.size(); ++i) n += glm::cross(m.vertices[f[i]], m.vertices[f[(i + 1) % f.size()]]);
    return 0.5 * n;
}

std::map<std::string, double> labelAreas(const Mesh& m) {
    std::map<std::string, double> a;
    for (std::size_t f = 0; f < m.faces.size(); ++f) a[m.faceLabels[f]] += glm::length(areaVector(m, m.faces[f]));
    return a;
}

struct Opening {
    double area = 0.0;
    glm::dvec3 centroid{0.0};  // area-weighted
    glm::dvec3 normal{0.0};    // area vector / area
    std::string label;
};

// The opening backs of a result per element.
std::map<int, Opening> openingBacks(const SculptResult& r) {
    std::map<int, Opening> out;
    for (std::size_t f = 0; f < r.mesh.faces.size(); ++f) {
        if (r.origins[f].kind != FaceOrigin::Kind::OpeningBack) continue;
        const auto& fv = r.mesh.faces[f];
        const glm::dvec3 av = areaVector(r.mesh, fv);
        glm::dvec3 c(0.0);
        for (auto v : fv) c += r.mesh.vertices[v];
        c /= static_cast<double>(fv.size());  // faces here are convex quads or triangles of one plane
        Opening& o = out[r.origins[f].element];
        const double a = glm::length(av);
        o.centroid = (o.centroid * o.area + c * a) / (o.area + a);
        o.area += a;
        o.normal += av;
        o.label = r.mesh.faceLabels[f];
    }
    for (auto& [e, o] : out) o.normal /= o.area;
    return out;
}

}  // namespace

// Three windows 1.2 × 1.5 m recessed 0.5 m and a door 1.0 × 2.2 m at the wall's foot recessed 0.4 m
// on the 20 × 3 × 15 m wall: per element exactly one opening back of the template's area at the
// template's position (Window / Door), the reveals WallSurface, the ground notched by the door, in
// both boolean paths; the mesh passes every val3dity-style check.
TEST(SculptSemantics, WindowsDoorsAndRevealsInBothPaths) {
    auto els = windows(3, 1.2, 1.5);
    PlacedElement door;
    door.cpm = rect(1.0, 2.2, {code(SculptOp::Difference, 0.4, 0.0, SculptDirection::Into)});
    door.frame = wallFrame();
    door.position = {15.0, 0.0};
    els.push_back(door);
    ASSERT_EQ(openingKind(els[0]), OpeningKind::Window);
    ASSERT_EQ(openingKind(door), OpeningKind::Door);
    for (auto path : {SculptOptions::Path::Corefinement, SculptOptions::Path::Nef}) {
        SculptOptions opts;
        opts.path = path;
        const auto r = sculpt::sculpt(kWall, els, opts);
        const std::string what = r.stats.path;
        SCOPED_TRACE(what);
        ASSERT_EQ(r.mesh.faceLabels.size(), r.mesh.faces.size());
        ASSERT_EQ(r.origins.size(), r.mesh.faces.size());
        EXPECT_EQ(r.stats.facesWithoutSource, 0u);
        if (path == SculptOptions::Path::Corefinement) {
            EXPECT_EQ(r.stats.facesAttributedGeometrically, 0u);  // all through the visitor
        } else {
            EXPECT_GT(r.stats.facesAttributedGeometrically, 0u);
        }
        const MeshCheck c = checkMesh(r.mesh);
        EXPECT_TRUE(c.ok()) << c.summary();
        EXPECT_EQ(c.duplicateVertices, 0u);
        EXPECT_LT(c.maxPlaneDistance, 1e-9);

        const auto backs = openingBacks(r);
        ASSERT_EQ(backs.size(), 4u);
        for (int e = 0; e < 3; ++e) {
            const Opening& o = backs.at(e);
            EXPECT_EQ(o.label, "Window");
            EXPECT_NEAR(o.area, 1.2 * 1.5, 1e-9);
            const glm::dvec2 p = els[static_cast<std::size_t>(e)].position;
            EXPECT_NEAR(o.centroid.x, p.x + 0.6, 1e-9);
            EXPECT_NEAR(o.centroid.y, 0.5, 1e-9);  // the recess back, 0.5 m behind the wall plane y = 0
            EXPECT_NEAR(o.centroid.z, p.y + 0.75, 1e-9);
            EXPECT_NEAR(o.normal.y, -1.0, 1e-12);  // facing the street
        }
        const Opening& d = backs.at(3);
        EXPECT_EQ(d.label, "Door");
        EXPECT_NEAR(d.area, 1.0 * 2.2, 1e-9);
        EXPECT_NEAR(d.centroid.x, 15.5, 1e-9);
        EXPECT_NEAR(d.centroid.y, 0.4, 1e-9);
        EXPECT_NEAR(d.centroid.z, 1.1, 1e-9);

        double reveal = 0.0;
        for (std::size_t f = 0; f < r.mesh.faces.size(); ++f)
            if (r.origins[f].kind == FaceOrigin::Kind::Reveal) {
                EXPECT_EQ(r.mesh.faceLabels[f], "WallSurface");
                reveal += glm::length(areaVector(r.mesh, r.mesh.faces[f]));
            }
        // Windows: perimeter 5.4 m × 0.5 m each; the door: jambs and head (2.2 + 2.2 + 1.0) × 0.4 m,
        // its sill lies in the ground plane and is no face.
        EXPECT_NEAR(reveal, 3 * 5.4 * 0.5 + 5.4 * 0.4, 1e-9);
        auto areas = labelAreas(r.mesh);
        EXPECT_EQ(areas.size(), 5u);  // WallSurface, RoofSurface, GroundSurface, Window, Door
        EXPECT_NEAR(areas["Window"], 3 * 1.8, 1e-9);
        EXPECT_NEAR(areas["Door"], 2.2, 1e-9);
        EXPECT_NEAR(areas["RoofSurface"], 60.0, 1e-9);
        EXPECT_NEAR(areas["GroundSurface"], 60.0 - 1.0 * 0.4, 1e-9);
        EXPECT_NEAR(areas["WallSurface"], 690.0 - 3 * 1.8 - 2.2 + 3 * 2.7 + 2.16, 1e-9);
    }
}

// The coarse mesh's own labels win over the normal rule, and travel into the result.
TEST(SculptSemantics, CoarseLabelsAreKept) {
    Mesh m = kWall;
    m.faceLabels = {"GroundSurface", "RoofSurface", "WallSurface", "ClosureSurface", "WallSurface", "WallSurface"};
    const auto r = sculpt::sculpt(m, windows(2, 1.2, 1.5));
    auto areas = labelAreas(r.mesh);
    EXPECT_NEAR(areas["ClosureSurface"], 20.0 * 15.0, 1e-9);  // the back face y = 3
    EXPECT_NEAR(areas["Window"], 2 * 1.8, 1e-9);
    expectOk(r.mesh, "labelled coarse");
}

// Balconies (the paper's f2): the slab's walkable top and the hollow's floor are OuterFloorSurface,
// the slab's underside and B3's head in the wall OuterCeilingSurface, the same in both paths and in
// Algorithm 1's one-box-at-a-time order.
TEST(SculptSemantics, BalconySurfaces) {
    const std::vector<PlacedElement> els = threeBalconies();
    SculptOptions nef, seq;
    nef.path = SculptOptions::Path::Nef;
    seq.staged = false;
    seq.path = SculptOptions::Path::Nef;
    for (const auto& o : {SculptOptions{}, nef, seq}) {
        const auto r = sculpt::sculpt(kWall, els, o);
        SCOPED_TRACE(r.stats.path);
        expectOk(r.mesh, r.stats.path);
        EXPECT_EQ(r.stats.facesWithoutSource, 0u);
        auto areas = labelAreas(r.mesh);
        // Floor: hollow 1.9 × 0.5 (B2's floor 0.4 deep + B3's 0.1) + rim 2 × 0.5 − 1.9 × 0.45 = 1.095.
        EXPECT_NEAR(areas["OuterFloorSurface"], 3 * 1.095, 1e-9);
        // Ceiling: slab underside 2 × 0.5 + B3's head inside the wall 1.9 × 0.05 = 1.095.
        EXPECT_NEAR(areas["OuterCeilingSurface"], 3 * 1.095, 1e-9);
        EXPECT_EQ(areas.count("Window"), 0u);
        for (std::size_t f = 0; f < r.mesh.faces.size(); ++f)
            if (r.mesh.faceLabels[f].rfind("Outer", 0) == 0) {
                EXPECT_EQ(r.origins[f].kind, FaceOrigin::Kind::Installation);
            }
    }
}

// checkMesh as val3dity: non-planar faces and duplicate vertices within the snap tolerance fail.
TEST(Sculpt, CheckMeshPlanarityAndDuplicates) {
    Mesh bent = kWall;
    // The corner (20, 3, 15) raised 6 cm: the roof quad's vertices lie ±1.5 cm off its plane (a quarter
    // of the lift each); the two walls at the corner only stretch in their planes.
    bent.vertices[7].z += 0.06;
    MeshCheck c = checkMesh(bent);
    EXPECT_TRUE(c.solid()) << c.summary();
    EXPECT_EQ(c.nonPlanarFaces, 1u) << c.summary();
    EXPECT_NEAR(c.maxPlaneDistance, 0.015, 1e-3);
    EXPECT_FALSE(c.ok());
    Mesh slight = kWall;
    slight.vertices[7].z += 0.02;  // ±5 mm: within val3dity's 1 cm
    EXPECT_TRUE(checkMesh(slight).ok()) << checkMesh(slight).summary();
    Mesh dup = kWall;
    dup.vertices.push_back(dup.vertices[0] + glm::dvec3(0.0005, 0, 0));  // 0.5 mm from vertex 0, unused
    c = checkMesh(dup);
    EXPECT_EQ(c.duplicateVertices, 1u);
    EXPECT_FALSE(c.ok());
    dup.vertices.back() = dup.vertices[0] + glm::dvec3(0.002, 0, 0);  // 2 mm: distinct
    EXPECT_EQ(checkMesh(dup).duplicateVertices, 0u);
}

namespace {

// kWall with a vertex M on the façade's top edge, bent 0.5 mm out of the façade (−y) and 0.5 mm up
// out of the roof: a nearly planar polygon mesh as a coplanar merge of 3D BAG's LoD2.2 leaves it
// (found on Delft buildings). M is a convex corner of both the façade and the roof polygon, and both
// list it first, so an ear clipper starting there cuts the same sliver ear (0,0,15)–M–(20,0,15) out of
// both faces.
Mesh wallWithBentTopEdge() {
    Mesh m = kWall;
    const auto mid = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back({10.0, -0.0005, 15.0005});
    m.faces[2] = {mid, 4, 0, 1, 5};  // the façade y = 0 (was 0, 1, 5, 4)
    m.faces[1] = {mid, 5, 7, 6, 4};  // the roof z = 15 (was 4, 5, 7, 6)
    return m;
}

}  // namespace

// Regression (Delft jobs that died with SIGSEGV or never ended): triangulating each polygon on its
// own put the sliver into both faces, so the triangles were no 2-manifold (an edge with four
// triangles); corefinement refused them and the Nef fallback crashed or looped inside CGAL. The
// faces are now triangulated without reusing an edge: the mesh checks as a solid and both paths sculpt it.
TEST(Sculpt, NearlyPlanarFacesSharingABentEdgeTriangulateAsOneSolid) {
    const Mesh bent = wallWithBentTopEdge();
    const MeshCheck c = checkMesh(bent);
    EXPECT_TRUE(c.ok()) << c.summary();
    EXPECT_EQ(c.selfIntersections, 0u) << c.summary();
    EXPECT_NEAR(c.volume, kWallVolume, 0.1);  // the bend adds ≈ 0.06 m³ (cones over both faces)
    const auto els = windows(3, 1.2, 1.5);
    const auto r = sculpt::sculpt(bent, els);
    EXPECT_EQ(r.stats.path, "corefinement (staged)") << r.stats.fallbackReason;
    expectOk(r.mesh, "fast path");
    EXPECT_EQ(summarizeSemantics(r).windows, 3u);
    // The three recesses, up to the bend's volume, which depends on how its faces are triangulated.
    EXPECT_NEAR(meshVolume(r.mesh), meshVolume(bent) - 3 * 1.2 * 1.5 * 0.5, 0.02);
    SculptOptions exact;
    exact.path = SculptOptions::Path::Nef;
    const auto e = sculpt::sculpt(bent, els, exact);
    EXPECT_EQ(e.stats.path, "nef (staged)");
    expectOk(e.mesh, "exact path");
    EXPECT_NEAR(meshVolume(e.mesh), meshVolume(r.mesh), 1e-6);
}

// A coarse mesh that intersects itself is refused by the exact path with a message, before CGAL's
// Nef polyhedron (which assumes a solid's boundary and crashes or loops otherwise) sees it.
TEST(Sculpt, TheExactPathRefusesASelfIntersectingComponent) {
    Mesh folded = kWall;
    folded.vertices[7] = {10.0, -2.0, 7.5};  // the corner (20, 3, 15) pulled through the façade
    ASSERT_GT(checkMesh(folded).selfIntersections, 0u);
    for (const auto path : {SculptOptions::Path::Nef, SculptOptions::Path::Auto}) {
        SculptOptions o;
        o.path = path;
        try {
            (void)sculpt::sculpt(folded, windows(1, 1.2, 1.5), o);
            ADD_FAILURE() << "a self-intersecting coarse mesh was sculpted";
        } catch (const InvalidArgumentError& err) {
            EXPECT_NE(std::string(err.what()).find("component 0 of the coarse mesh intersects itself"), std::string::npos) << err.what();
        }
    }
}
