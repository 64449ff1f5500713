// Ranked auto-split alternatives in the studio (docs/studio.md, "Automatic split"): key A shows the
// best split as a preview without touching the document, N cycles to the next-best (the preview on
// screen changes), Enter applies the alternative shown as exactly one undo step. Driven through
// the studio's real key queue and offscreen frames.
#include "app/studio.h"

#include "algo/photo/facade_generator.h"
#include "common/small_facade.h"
#include "io/image_io.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

using namespace fenestra;
namespace fs = std::filesystem;

namespace {

// GLFW key codes (glfw3.h), which the studio's key queue carries.
constexpr int kKeyA = 65, kKeyN = 78, kKeyEnter = 257, kKeyEscape = 256;

fs::path facadePng() {
    static fs::path path = [] {
        const fs::path dir = fs::temp_directory_path() / ("fenestra_preview_tests_" + std::to_string(::getpid()));
        fs::create_directories(dir);
        FacadeParams p = fenestra::test::smallFacadeParams();
        p.noiseSigma = 3.0;
        saveImage((dir / "facade.png").string(), generateFacade(p).image);
        return dir / "facade.png";
    }();
    return path;
}

void press(Studio& st, int key) {
    studioKeyQueue().push_back({key, 0});
    st.renderOffscreen(1);  // one frame: handleShortcuts dispatches the key
}

// Pixels that differ between two frames.
long differingPixels(const ImageRgb8& a, const ImageRgb8& b) {
    long n = 0;
    for (std::size_t i = 0; i + 2 < a.data.size(); i += 3)
        if (a.data[i] != b.data[i] || a.data[i + 1] != b.data[i + 1] || a.data[i + 2] != b.data[i + 2]) ++n;
    return n;
}

}  // namespace

TEST(AutoSplitPreview, KeysCycleThePreviewAndAcceptIsOneUndoStep) {
    StudioOptions o;
    o.enableAutosave = false;
    o.offerRecovery = false;
    Studio st(o);
    st.initGraphics(800, 600, false);
    ASSERT_TRUE(st.openFile(facadePng().string()));
    ASSERT_TRUE(st.runLine("select 0"));
    ASSERT_TRUE(st.runLine("autosplit-params dir=h mode=grid k=0"));
    const Document& d = st.session().document();
    const NodeId root = d.nodeAtPath("0");
    const std::size_t steps = st.session().undoStack().size();
    const ImageRgb8 before = st.renderOffscreen(2);

    press(st, kKeyA);
    const AutoSplitPreview* p = st.autoSplitPreview();
    ASSERT_TRUE(p);
    ASSERT_GE(p->plan.options.size(), 2u) << "the grid mode ranks several alternatives";
    EXPECT_EQ(p->index, 0);
    EXPECT_TRUE(d.tree().shape(root).isLeaf()) << "a preview does not touch the document";
    EXPECT_EQ(st.session().undoStack().size(), steps);
    const ImageRgb8 first = st.renderOffscreen(2);
    EXPECT_GT(differingPixels(before, first), 500) << "the preview lines are drawn";
    const std::vector<double> best = p->plan.options[0].apps[0].positions;
    // The best alternative of this façade: window tops and bottoms of its 3 floors (truth ±3 px).
    ASSERT_EQ(best.size(), 6u);

    // N: the next-best alternative is shown (alternatives are distinct); the frame changes with it.
    press(st, kKeyN);
    ASSERT_TRUE(st.autoSplitPreview());
    EXPECT_EQ(st.autoSplitPreview()->index, 1);
    EXPECT_NE(st.autoSplitPreview()->plan.options[1].apps[0].positions, best);
    const ImageRgb8 other = st.renderOffscreen(2);
    EXPECT_GT(differingPixels(first, other), 100) << "cycling changes the preview on screen";
    EXPECT_TRUE(d.tree().shape(root).isLeaf());
    EXPECT_EQ(st.session().undoStack().size(), steps);
    // Cycle on to an alternative that adds lines (k = 1, no line, ranks too) or around to the best.
    while (st.autoSplitPreview()->index != 0 && st.autoSplitPreview()->plan.options[static_cast<std::size_t>(st.autoSplitPreview()->index)].lines == 0)
        press(st, kKeyN);
    const std::vector<double> chosen =
        st.autoSplitPreview()->plan.options[static_cast<std::size_t>(st.autoSplitPreview()->index)].apps[0].positions;
    ASSERT_FALSE(chosen.empty());

    // Enter applies what is shown: exactly one undo step, with exactly those lines.
    press(st, kKeyEnter);
    EXPECT_FALSE(st.autoSplitPreview());
    EXPECT_EQ(st.session().undoStack().size(), steps + 1);
    const std::vector<double> lines = d.tree().splitPositions(root);
    ASSERT_EQ(lines.size(), chosen.size());
    for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_NEAR(lines[i], chosen[i], 1e-9);
    ASSERT_TRUE(st.runLine("undo"));
    EXPECT_TRUE(d.tree().shape(root).isLeaf()) << "one undo removes the whole accepted split";

    // Esc drops a preview; an edit meanwhile drops it too.
    press(st, kKeyA);
    ASSERT_TRUE(st.autoSplitPreview());
    press(st, kKeyEscape);
    EXPECT_FALSE(st.autoSplitPreview());
    EXPECT_TRUE(d.tree().shape(root).isLeaf());
    press(st, kKeyA);
    ASSERT_TRUE(st.autoSplitPreview());
    ASSERT_TRUE(st.runLine("split 0 dir=v at=200"));
    st.renderOffscreen(1);
    EXPECT_FALSE(st.autoSplitPreview()) << "a document change drops the stale preview";
}
