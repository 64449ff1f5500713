// Thin features of the façade view are drawn where they belong (issue 15). The baselines compare
// whole images within a tolerance that a missing 1-pixel line passes (removing the split preview
// from render_facade_view.png still matched), so each feature here is checked on its own: the view
// is rendered with and without it, and the pixels that change must lie on the feature's expected
// screen position (Camera2D::toScreen of its façade coordinates, ±2 px) and cover most of its length.

#include "algo/algo_actions.h"
#include "algo/image_cache.h"
#include "algo/photo/facade_generator.h"
#include "common/feature_coverage.h"
#include "common/small_facade.h"
#include "render/engine.h"
#include "render/facade_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

using namespace fenestra;
using namespace fenestra::render;

namespace {

GlContext& context() {
    static GlContext ctx(ContextOptions{64, 64, false, "fenestra render feature tests"});
    ctx.makeCurrent();
    return ctx;
}

std::string facadeImage() {
    static std::string path;
    if (path.empty()) {
        const GeneratedFacade g = generateFacade(fenestra::test::smallFacadeParams());
        path = (std::filesystem::temp_directory_path() / "fenestra_render_features_facade.png").string();
        saveFacadePng(path, g.image);
    }
    return path;
}

struct Scene {
    std::shared_ptr<ImageCache> images = std::make_shared<ImageCache>();
    ActionRegistry actions = makeStandardActions(images);
    Session session;
    const ViewRect view{0, 0, 520, 400};
    Camera2D cam;

    Scene() {
        actions.run(session, "open-image", {{facadeImage()}, {}, {}}, 0.0);
        cam.fit(480, 360, view);
    }
    void run(const std::string& id, ActionArgs a) { actions.run(session, id, a, 0.0); }
    ImageRgb8 render(const FacadeViewState& st) {
        context();
        FacadeRenderer fr(images);
        RenderTarget t(520, 400);
        t.bind();
        beginView(view, 400, {0.16f, 0.16f, 0.18f, 1});
        fr.draw(session, cam, view, st);
        endView();
        return t.readPixels();
    }
};

/// Where `with` differs from `without`, relative to the screen segments of façade segments `segs`.
test::Coverage compare(const ImageRgb8& with, const ImageRgb8& without, const Scene& s, const std::vector<std::pair<Vec2, Vec2>>& segs) {
    std::vector<std::pair<Vec2, Vec2>> screen;
    for (const auto& [a, b] : segs) screen.emplace_back(s.cam.toScreen(a, s.view), s.cam.toScreen(b, s.view));
    return test::featureCoverage(with, without, screen);
}

}  // namespace

TEST(RenderFeatures, SplitPreviewLineIsDrawnWhereTheCursorSplitWouldGo) {
    Scene s;
    FacadeViewState st;
    const ImageRgb8 without = s.render(st);
    st.previewLine = std::make_pair(Vec2{0, 300}, Vec2{480, 300});
    const test::Coverage c = compare(s.render(st), without, s, {{{0, 300}, {480, 300}}});
    EXPECT_GE(c.covered, 0.95) << "the 1-pixel preview line is missing along part of its length";
    EXPECT_GE(c.onFeature, 300);
    EXPECT_LE(c.offFeature, 10) << "pixels changed away from y = 300";
}

TEST(RenderFeatures, SplitLinesAreDrawnAtTheSplitPositions) {
    Scene s;
    FacadeViewState st;
    const ImageRgb8 without = s.render(st);
    s.run("split", {{"0"}, {{"dir", "h"}, {"at", "108"}}, {}});
    s.run("split", {{"0/1"}, {{"dir", "v"}, {"at", "120"}}, {}});
    // The horizontal line across the façade and the vertical one in the lower part (y 108 … 360).
    const test::Coverage c = compare(s.render(st), without, s, {{{0, 108}, {480, 108}}, {{120, 108}, {120, 360}}});
    EXPECT_GE(c.covered, 0.95);
    EXPECT_LE(c.offFeature, static_cast<int>(0.02 * c.onFeature)) << "changes away from the two split lines";
}

TEST(RenderFeatures, SelectionOutlineSurroundsTheSelectedShape) {
    Scene s;
    s.run("split", {{"0"}, {{"dir", "h"}, {"at", "108"}}, {}});
    s.run("split", {{"0/1"}, {{"dir", "v"}, {"at", "120"}}, {}});
    FacadeViewState st;
    const ImageRgb8 without = s.render(st);
    s.run("select", {{"0/1/1"}, {}, {}});  // x 120 … 480, y 108 … 360
    // The selection also changes the rest of the view (85 000 pixels off the outline here), so the
    // check is that the outline is there: along the two borders of the shape inside the façade
    // (the other two lie on the façade's own border).
    const ImageRgb8 with = s.render(st);
    const test::Coverage top = compare(with, without, s, {{{120, 108}, {480, 108}}});
    const test::Coverage left = compare(with, without, s, {{{120, 108}, {120, 360}}});
    EXPECT_GE(top.covered, 0.95) << "the outline is missing along the top border of the selected shape";
    EXPECT_GE(left.covered, 0.95) << "the outline is missing along the left border of the selected shape";
    // And it is not a shift of the whole view: a line 20 px inside the shape is not outlined.
    const test::Coverage inside = compare(with, without, s, {{{140, 128}, {460, 128}}});
    EXPECT_LT(inside.onFeature, top.onFeature / 4);
}
