// Scan viewer rendering: a small coloured cloud and a mesh with a different global shift drawn
// offscreen and compared with tests/baselines/scan_cloud_mesh.png; hidden points disappear;
// geometry is uploaded once, not per frame; the point budget draws a prefix.
#include "render/engine.h"
#include "render/scan_camera.h"
#include "render/scan_renderer.h"
#include "render_test_util.h"

#include <gtest/gtest.h>

#include <memory>

using namespace fenestra;
using namespace fenestra::render;

namespace {

GlContext& scanContext() {
    static GlContext ctx(ContextOptions{64, 64, false, "fenestra scan render tests"});
    ctx.makeCurrent();
    return ctx;
}

constexpr glm::dvec3 kShift{400000.0, 5600000.0, 50.0};

// A 2 m x 2 m "wall" of points in the plane y = 0 (x right, z up), 41 x 41 at 5 cm, coloured by
// position; plus a 1 m cube mesh standing in front of its lower left, stored with another shift.
ScanLayers scene() {
    ScanLayers layers;
    auto c = std::make_shared<PointCloud>();
    c->origin = kShift;
    for (int iz = 0; iz <= 40; ++iz)
        for (int ix = 0; ix <= 40; ++ix) {
            c->positions.emplace_back(ix * 0.05f, 0.0f, iz * 0.05f);
            c->colors.emplace_back(static_cast<std::uint8_t>(ix * 6), static_cast<std::uint8_t>(iz * 6), 200);
        }
    ScanLayer cl;
    cl.id = 1;
    cl.name = "wall";
    cl.cloud = c;
    layers.add(cl);
    auto m = std::make_shared<Mesh>();
    m->origin = kShift + glm::dvec3(1000.0, 0.0, 0.0);  // registered through the shifts
    const glm::dvec3 o(-1000.0 + 0.2, -1.5, 0.0);
    for (int i = 0; i < 8; ++i) m->vertices.push_back(o + glm::dvec3((i & 1) * 0.8, ((i >> 1) & 1) * 0.8, ((i >> 2) & 1) * 0.8));
    m->faces = {{0, 2, 3, 1}, {0, 1, 5, 4}, {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}, {4, 5, 7, 6}};
    ScanLayer ml;
    ml.id = 2;
    ml.name = "cube";
    ml.mesh = m;
    layers.add(ml);
    return layers;
}

ImageRgb8 renderScene(ScanRenderer& r, const ScanLayers& layers, const ScanDrawSettings& s) {
    RenderTarget target(240, 180);
    target.bind();
    r.sync(layers, s);
    ScanCamera cam;
    cam.fovYDegrees = 45.0;
    cam.yaw = 0.35;
    cam.pitch = -0.25;
    cam.fit(kShift + glm::dvec3(0.0, -1.5, 0.0), kShift + glm::dvec3(2.0, 0.0, 2.0));
    beginView(ViewRect{0, 0, 240, 180}, 180, glm::vec4(0.15f, 0.15f, 0.17f, 1.0f));
    r.draw(layers, cam.view(r.origin()), cam.projection(240.0 / 180.0), s);
    endView();
    return target.readPixels();
}

}  // namespace

TEST(ScanRender, CloudAndMeshMatchBaseline) {
    scanContext();
    ScanRenderer r;
    const ScanLayers layers = scene();
    ScanDrawSettings s;
    s.pointSize = 3.0f;
    s.wireframe = true;
    const ImageRgb8 img = renderScene(r, layers, s);
    EXPECT_EQ(r.origin(), kShift);
    EXPECT_EQ(r.lastDrawnPoints(), 41u * 41u);
    fenestra::testing::expectMatchesBaseline(img, "scan_cloud_mesh");

    // A second frame uploads nothing new.
    const std::size_t uploads = r.geometryUploads();
    renderScene(r, layers, s);
    EXPECT_EQ(r.geometryUploads(), uploads);
}

TEST(ScanRender, HiddenPointsAndBudget) {
    scanContext();
    ScanRenderer r;
    ScanLayers layers = scene();
    ScanDrawSettings s;
    s.pointSize = 3.0f;
    s.meshOpacity = 0.0f;  // mesh invisible: only points count
    const ImageRgb8 all = renderScene(r, layers, s);
    const auto lit = [](const ImageRgb8& im) {
        std::size_t n = 0;
        for (std::size_t i = 0; i < im.data.size(); i += 3) n += im.data[i + 2] > 120;  // points are blue-ish
        return n;
    };
    const std::size_t litAll = lit(all);
    ASSERT_GT(litAll, 1000u);

    // Hide everything: nothing drawn.
    ScanLayer& wall = layers.edit(1);
    wall.pointStates.assign(wall.pointCount(), kPointHidden);
    ++wall.stateVersion;
    EXPECT_EQ(lit(renderScene(r, layers, s)), 0u);
    wall.pointStates.assign(wall.pointCount(), 0);
    ++wall.stateVersion;

    // A 10% budget still covers the wall (LOD prefix), with fewer lit pixels.
    s.budget = 168;
    const ImageRgb8 part = renderScene(r, layers, s);
    EXPECT_EQ(r.lastDrawnPoints(), 168u);
    const std::size_t litPart = lit(part);
    EXPECT_LT(litPart, litAll);
    EXPECT_GT(litPart, litAll / 20);
}

TEST(ScanRender, ColourModesFallBack) {
    PointCloud c;
    c.positions = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}};
    c.scalars.push_back({"class", {2.0f, 2.0f, 6.0f}});
    const auto h = pointColors(c, PointColorMode::Rgb, "");  // no colours: height ramp
    EXPECT_NE(h[0], h[2]);
    const auto cls = pointColors(c, PointColorMode::Scalar, "class");
    EXPECT_EQ(cls[0], cls[1]);
    EXPECT_NE(cls[0], cls[2]);
}
