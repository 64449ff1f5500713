// Render-layer tests: offscreen images of a façade (the bundled sample if present, else a
// generated one) compared with baselines; the engine's caching and cameras.
#include "render/engine.h"
#include "render/facade_renderer.h"
#include "render/preview_renderer.h"
#include "render_test_util.h"

#include "algo/algo_actions.h"
#include "algo/photo/facade_generator.h"
#include "common/small_facade.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace fenestra;
using namespace fenestra::render;

namespace {

GlContext& context() {
    static GlContext ctx(ContextOptions{64, 64, false, "fenestra render tests"});
    ctx.makeCurrent();
    return ctx;
}

// A fixed façade image: generated (not the bundled asset) so the baselines do not change when
// the asset is regenerated.
std::string facadeImage() {
    static std::string path;
    if (path.empty()) {
        FacadeParams p = fenestra::test::smallFacadeParams();
        const GeneratedFacade g = generateFacade(p);
        path = (std::filesystem::temp_directory_path() / "fenestra_render_test_facade.png").string();
        saveImage(path, g.image);
    }
    return path;
}

void run(const ActionRegistry& r, Session& s, const std::string& id, ActionArgs a) { r.run(s, id, a, 0.0); }

// Façade with a floor split, a column split, a recessed window and classes, through actions.
void buildModel(const ActionRegistry& r, Session& s) {
    run(r, s, "open-image", {{facadeImage()}, {}, {}});
    run(r, s, "split", {{"0"}, {{"dir", "h"}, {"rel", "0.3,0.6"}}, {}});
    run(r, s, "split", {{"0/1"}, {{"dir", "v"}, {"rel", "0.25,0.5,0.75"}}, {}});
    run(r, s, "set", {{"0/1/1"}, {{"depth", "-20"}, {"class", "window"}}, {}});
    run(r, s, "set", {{"0/0"}, {{"depth", "10"}, {"class", "roof"}}, {}});
    run(r, s, "select", {{"0/1/2"}, {}, {}});
}

}  // namespace

TEST(Engine, EmbedsTheShadersOfTheShadersFolder) {
    const auto names = embeddedShaderNames();
    EXPECT_NE(std::find(names.begin(), names.end(), "basic.vert"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "preview.frag"), names.end());
    EXPECT_NE(embeddedShaderSource("basic.frag").find("#version 330 core"), std::string::npos);
    EXPECT_THROW(embeddedShaderSource("nope"), InvalidArgumentError);
}

TEST(Engine, ShaderCompileErrorNamesTheShader) {
    context();
    try {
        ShaderProgram::fromSources("broken", "#version 330 core\nvoid main() { gl_Position = vec4(0); }", "#version 330 core\nvoid main() { oops; }");
        FAIL() << "compiled a broken shader";
    } catch (const InvalidStateError& e) {
        EXPECT_NE(std::string(e.what()).find("broken.frag.glsl"), std::string::npos) << e.what();
    }
}

TEST(Engine, OffscreenTargetReadsBackTopRowFirst) {
    context();
    RenderTarget t(8, 4);
    t.bind();
    beginView({0, 0, 8, 2}, 4, {1, 0, 0, 1});  // top half red (window coordinates, y down)
    endView();
    beginView({0, 2, 8, 2}, 4, {0, 0, 1, 1});  // bottom half blue
    endView();
    const ImageRgb8 img = t.readPixels();
    EXPECT_EQ(img.at(0, 0)[0], 255);
    EXPECT_EQ(img.at(0, 0)[2], 0);
    EXPECT_EQ(img.at(0, 3)[2], 255);
}

TEST(Engine, CacheUploadsOnlyWhenTheVersionChanges) {
    context();
    GpuCache cache;
    int builds = 0;
    auto build = [&builds](std::vector<Vertex>& v) {
        ++builds;
        v.resize(3);
    };
    cache.get(7, 1, Primitive::Triangles, build);
    cache.get(7, 1, Primitive::Triangles, build);
    EXPECT_EQ(builds, 1);
    cache.get(7, 2, Primitive::Triangles, build);
    EXPECT_EQ(builds, 2);
    cache.get(8, 1, Primitive::Triangles, build);
    cache.evictUntouched();  // clears the touched flags
    cache.get(8, 1, Primitive::Triangles, build);
    cache.evictUntouched();  // 7 was not touched since: evicted
    EXPECT_EQ(cache.size(), 1u);
}

TEST(Camera2D, ScreenAndImageRoundTripAndZoomKeepsThePointUnderTheCursor) {
    Camera2D c;
    const ViewRect v{100, 50, 800, 600};
    c.fit(1000, 500, v);
    EXPECT_NEAR(c.zoom, 0.95 * 0.8, 1e-12);
    const Vec2 s = c.toScreen({250, 125}, v);
    const Vec2 back = c.toImage(s, v);
    EXPECT_NEAR(back.x, 250, 1e-9);
    EXPECT_NEAR(back.y, 125, 1e-9);
    c.zoomAt(s, 2.0, v);
    const Vec2 after = c.toImage(s, v);
    EXPECT_NEAR(after.x, 250, 1e-9);
    EXPECT_NEAR(after.y, 125, 1e-9);
}

TEST(FacadeRenderer, LineNearFindsTheSplitLineUnderTheCursor) {
    auto images = std::make_shared<ImageCache>();
    const ActionRegistry r = makeStandardActions(images);
    Session s;
    buildModel(r, s);
    const Document& d = s.document();
    const SplitLineRef l = FacadeRenderer::lineNear(d, {200, 108 + 2}, 5);
    ASSERT_TRUE(l.valid());
    EXPECT_EQ(l.node, d.facades()[0].root);
    EXPECT_EQ(l.index, 0);
    EXPECT_FALSE(FacadeRenderer::lineNear(d, {200, 150}, 5).valid());
    const SplitLineRef v = FacadeRenderer::lineNear(d, {121, 150}, 5);
    ASSERT_TRUE(v.valid());
    EXPECT_EQ(v.direction, SplitDirection::Vertical);
}

TEST(RenderBaseline, FacadeViewWithOutlinesFillsAndSelection) {
    context();
    auto images = std::make_shared<ImageCache>();
    const ActionRegistry r = makeStandardActions(images);
    Session s;
    buildModel(r, s);
    FacadeRenderer fr(images);
    RenderTarget t(520, 400);
    t.bind();
    const ViewRect v{0, 0, 520, 400};
    Camera2D cam;
    cam.fit(480, 360, v);
    FacadeViewState st;
    st.fill = FillMode::Class;
    st.previewLine = std::make_pair(Vec2{0, 300}, Vec2{480, 300});
    beginView(v, 400, {0.16f, 0.16f, 0.18f, 1});
    fr.draw(s, cam, v, st);
    endView();
    EXPECT_TRUE(fr.lastImageError().empty()) << fr.lastImageError();
    fenestra::testing::expectMatchesBaseline(t.readPixels(), "render_facade_view");
    // An idle redraw uploads nothing new.
    const std::size_t uploads = fr.uploads();
    fr.draw(s, cam, v, st);
    EXPECT_EQ(fr.uploads(), uploads);
}

TEST(RenderBaseline, PreviewExtrudesLeavesByDepth) {
    context();
    auto images = std::make_shared<ImageCache>();
    const ActionRegistry r = makeStandardActions(images);
    Session s;
    buildModel(r, s);
    PreviewRenderer pr(images);
    RenderTarget t(520, 400);
    t.bind();
    const ViewRect v{0, 0, 520, 400};
    OrbitCamera cam;
    PreviewRenderer::frame(s.document(), cam);
    beginView(v, 400, {0.2f, 0.22f, 0.26f, 1});
    pr.draw(s.document(), cam, v);
    endView();
    const ImageRgb8 before = t.readPixels();
    fenestra::testing::expectMatchesBaseline(before, "render_preview_3d");
    // A depth change shows in the next frame (the mesh is rebuilt for the new revision).
    run(r, s, "set", {{"0/1/2"}, {{"depth", "-60"}}, {}});
    beginView(v, 400, {0.2f, 0.22f, 0.26f, 1});
    pr.draw(s.document(), cam, v);
    endView();
    EXPECT_GT(fenestra::testing::compareImages(before, t.readPixels()).meanAbs, 0.05);
}
