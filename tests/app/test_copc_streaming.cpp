// COPC streaming in the studio (hidden window under Xvfb): opening a COPC file shows the root node,
// then deeper levels frame by frame within the scan view's budget; a camera on one corner refines
// there; picking works on the streamed points; scan-load-full brings every point for the LiDAR
// pipeline and ends the stream; a selection freezes the layer.
#include "app/copc_streaming.h"
#include "app/scan_view.h"
#include "app/studio.h"
#include "io/laz/copc_streamer.h"

#include "common/copc_block.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

using namespace fenestra;
using test::CopcBlock;

namespace {

/// Renders frames until the layer's stream has everything it wants (or `maxFrames`); the first
/// frame attaches the stream (or retargets it for a moved camera).
void renderUntilComplete(Studio& st, ScanView& view, ScanLayerId id, int maxFrames = 400) {
    st.renderOffscreen(1);
    for (int f = 0; f < maxFrames; ++f) {
        const laz::CopcStreamer* s = view.copcStreaming().stream(id);
        if (!s || (s->complete() && s->progress().residentPoints == s->progress().targetPoints)) break;
        s->waitForReady(0.5);
        st.renderOffscreen(1);
    }
}

/// A studio without autosave or recovery, its state in `dir`.
StudioOptions quietOptions(const test::TempDir& dir) {
    StudioOptions o;
    o.stateDir = dir.file("state");
    o.offerRecovery = false;
    o.enableAutosave = false;
    return o;
}

}  // namespace

TEST(CopcStreamingStudio, OpensCoarseFirstAndStaysWithinTheBudget) {
    test::TempDir dir;
    const std::string path = dir.file("block.copc.laz");
    const CopcBlock block = test::writeCopcBlock(path, 200000);
    ASSERT_GE(block.written.depth, 3);

    Studio st(quietOptions(dir));
    st.initGraphics(800, 600, false);
    auto* view = dynamic_cast<ScanView*>(st.view("Scan"));
    ASSERT_NE(view, nullptr);
    const std::size_t budget = 50000;
    view->streamBudget = budget;

    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(st.openFile(path));
    const ScanLayers& scans = st.session().document().scans();
    ASSERT_EQ(scans.size(), 1u);
    const ScanLayerId id = scans.all()[0].id;
    // Opening reads the root node only.
    laz::CopcReader reader(path);
    const std::vector<laz::StreamNode> nodes = laz::streamNodes(reader);
    const std::size_t rootPoints = nodes[0].node.pointCount;
    EXPECT_EQ(scans.get(id).pointCount(), rootPoints);
    ASSERT_EQ(st.session().undoStack().size(), 1u);  // one undo step: the opening

    st.renderOffscreen(1);
    const double firstFrame = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const laz::CopcStreamer* stream = view->copcStreaming().stream(id);
    ASSERT_NE(stream, nullptr);
    EXPECT_EQ(scans.get(id).pointCount(), rootPoints) << "the first frame shows the root only";
    EXPECT_EQ(view->drawnPoints(), rootPoints);

    // Frame by frame the levels arrive, coarse first; never more than the budget.
    std::vector<std::size_t> perFrame;
    int deepest = 0;
    for (int f = 0; f < 400 && !(stream->complete() && stream->progress().residentPoints == stream->progress().targetPoints); ++f) {
        stream->waitForReady(0.5);
        st.renderOffscreen(1);
        const std::size_t n = scans.get(id).pointCount();
        EXPECT_LE(n, budget);
        EXPECT_LE(view->drawnPoints(), budget);
        const int d = stream->progress().residentDepth;
        EXPECT_GE(d, deepest) << "levels arrive coarse first";
        deepest = d;
        if (perFrame.empty() || perFrame.back() != n) perFrame.push_back(n);
    }
    st.renderOffscreen(1);
    const std::size_t shown = scans.get(id).pointCount();
    std::printf("[copc] first frame %.3f s, root %zu points; points per level step:", firstFrame, rootPoints);
    for (std::size_t n : perFrame) std::printf(" %zu", n);
    std::printf(" (budget %zu, file %zu)\n", budget, block.points.size());
    EXPECT_GT(shown, rootPoints);
    EXPECT_LE(shown, budget);
    EXPECT_GT(shown, budget / 2);
    EXPECT_GE(perFrame.size(), 3u) << "root, then at least two deeper steps";
    EXPECT_EQ(view->drawnPoints(), shown);  // at rest the software rasteriser's budget (2 M) covers it
    EXPECT_GE(deepest, 2);
    EXPECT_EQ(st.session().undoStack().size(), 1u) << "streaming is not an edit";

    // Look closely at the block's (x0, y0) corner: the nodes there get deeper, the budget holds.
    const glm::dvec3 corner(CopcBlock::kX0, CopcBlock::kY0, CopcBlock::kZ0 + 10);
    view->camera().presetFront(corner, glm::normalize(glm::dvec3(-1, -1, 0)), 8.0);
    renderUntilComplete(st, *view, id);
    ASSERT_NE(view->copcStreaming().stream(id), nullptr);
    int deepestAtCorner = 0;
    for (std::size_t i : stream->resident())
        if (nodes[i].cube.contains(corner)) deepestAtCorner = std::max(deepestAtCorner, nodes[i].node.key.d);
    int leafAtCorner = 0;
    for (const laz::StreamNode& n : nodes)
        if (n.cube.contains(corner)) leafAtCorner = std::max(leafAtCorner, n.node.key.d);
    EXPECT_EQ(deepestAtCorner, leafAtCorner);
    EXPECT_GT(deepestAtCorner, stream->overviewDepth());
    EXPECT_LE(scans.get(id).pointCount(), budget);
    std::size_t nearCorner = 0;
    const PointCloud& c = *scans.get(id).cloud;
    for (std::size_t i = 0; i < c.size(); ++i) nearCorner += glm::length(c.world(i) - corner) < 8.0;
    std::printf("[copc] corner view: %zu points, %zu within 8 m of the corner, deepest level there %d\n", c.size(), nearCorner, deepestAtCorner);

    // Picking sees the streamed points: the projected position of a shown point picks a point.
    ASSERT_TRUE(view->waitForPicking());
    st.renderOffscreen(1);
    ASSERT_TRUE(view->waitForPicking());
    const render::ViewRect& r = view->viewRect();
    const glm::dmat4 vp = view->camera().projection(double(r.width) / r.height) * view->camera().view(glm::dvec3(0.0));
    std::size_t target = c.size();
    for (std::size_t i = 0; i < c.size() && target == c.size(); ++i)
        if (glm::length(c.world(i) - corner) < 2.0) target = i;
    ASSERT_LT(target, c.size());
    const glm::dvec4 clip = vp * glm::dvec4(c.world(target), 1.0);
    const double px = r.x + (clip.x / clip.w * 0.5 + 0.5) * r.width, py = r.y + (0.5 - clip.y / clip.w * 0.5) * r.height;
    const auto pick = view->pickAtWindow(px, py);
    ASSERT_TRUE(pick.has_value());
    EXPECT_EQ(pick->layer, id);
    EXPECT_LT(glm::length(pick->result.position - c.world(target)), 1.0);

    // The LiDAR workflow gets every point: scan-load-full, and the stream ends.
    ASSERT_TRUE(st.runLine("scan-load-full"));
    EXPECT_EQ(scans.get(id).pointCount(), block.points.size());
    st.renderOffscreen(1);
    EXPECT_EQ(view->copcStreaming().stream(id), nullptr);
    EXPECT_EQ(scans.get(id).pointCount(), block.points.size());
    EXPECT_FALSE(st.runLine("scan-load-full")) << "already whole";
}

TEST(CopcStreamingStudio, ASelectionFreezesTheLayer) {
    test::TempDir dir;
    const std::string path = dir.file("small.copc.laz");
    (void)test::writeCopcBlock(path, 60000);
    Studio st(quietOptions(dir));
    st.initGraphics(640, 480, false);
    auto* view = dynamic_cast<ScanView*>(st.view("Scan"));
    ASSERT_NE(view, nullptr);
    view->streamBudget = 20000;
    ASSERT_TRUE(st.runLine("open-scan " + path));  // the script action opens the root only, too
    const ScanLayers& scans = st.session().document().scans();
    const ScanLayerId id = scans.all()[0].id;
    const std::size_t rootPoints = scans.get(id).pointCount();
    st.renderOffscreen(2);
    EXPECT_EQ(scans.get(id).pointCount(), rootPoints) << "streaming is the Scan view's, which open-scan does not show";
    for (std::size_t i = 0; i < st.views().size(); ++i)
        if (st.views()[i].get() == view) st.setSecondaryView(static_cast<int>(i));
    renderUntilComplete(st, *view, id);
    const std::size_t n = scans.get(id).pointCount();
    EXPECT_GT(n, 10000u);
    EXPECT_LE(n, 20000u);
    ASSERT_TRUE(st.runLine("scan-select-all"));
    st.renderOffscreen(1);
    EXPECT_EQ(view->copcStreaming().stream(id), nullptr);
    // Moving the camera no longer changes the points (the selection's indices stay valid).
    view->camera().presetFront(glm::dvec3(CopcBlock::kX0, CopcBlock::kY0, CopcBlock::kZ0), glm::dvec3(-1, -1, 0), 5.0);
    st.renderOffscreen(3);
    EXPECT_EQ(scans.get(id).pointCount(), n);
    EXPECT_EQ(scans.get(id).countWith(kPointSelected), n);
    EXPECT_FALSE(st.runLine("scan-load-full")) << "refused: the selection indexes the streamed points";
    ASSERT_TRUE(st.runLine("undo"));
    EXPECT_EQ(scans.get(id).countWith(kPointSelected), 0u);
}

// Not a timing test: with FENESTRA_COPC_STREAM_FILE set (a large COPC file) it prints when each
// level arrives in the studio at the view's default budget, for docs/scan_viewer.md; it asserts
// only the budget and the coarse-first order.
TEST(CopcStreamingStudio, ReportsLevelArrivalOnALargeFile) {
    const char* file = std::getenv("FENESTRA_COPC_STREAM_FILE");
    if (!file) GTEST_SKIP() << "set FENESTRA_COPC_STREAM_FILE to a COPC file";
    test::TempDir dir;
    Studio st(quietOptions(dir));
    st.initGraphics(1280, 800, false);
    auto* view = dynamic_cast<ScanView*>(st.view("Scan"));
    ASSERT_NE(view, nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    ASSERT_TRUE(st.openFile(file));
    const double opened = since();
    const ScanLayerId id = st.session().document().scans().all()[0].id;
    st.renderOffscreen(1);
    const double first = since();
    const laz::CopcStreamer* s = view->copcStreaming().stream(id);
    ASSERT_NE(s, nullptr);
    std::printf("[copc] %s: %llu points, budget %llu; open (root) %.3f s, first frame %.3f s (%zu points)\n", file,
                static_cast<unsigned long long>(s->filePoints()), static_cast<unsigned long long>(s->budget()), opened, first,
                st.session().document().scans().get(id).pointCount());
    int depth = 0;
    double slowest = 0;
    std::size_t shown = 0;
    for (int f = 0; f < 2000 && !(s->complete() && s->progress().residentPoints == s->progress().targetPoints); ++f) {
        const double a = since();
        st.renderOffscreen(1);
        slowest = std::max(slowest, since() - a);
        const laz::StreamProgress p = s->progress();
        EXPECT_LE(p.residentPoints, s->budget());
        EXPECT_GE(p.residentDepth, depth);
        const std::size_t n = st.session().document().scans().get(id).pointCount();
        if (n != shown) {
            shown = n;
            depth = p.residentDepth;
            std::printf("[copc] %.3f s: depth %d, %zu points shown\n", since(), depth, n);
        }
    }
    st.renderOffscreen(1);
    std::printf("[copc] complete at %.3f s: %zu points, depth %d; slowest frame %.3f s\n", since(),
                st.session().document().scans().get(id).pointCount(), depth, slowest);
}
