// Studio tests: scripted GUI flows through `fenestra --script … --screenshot …` (the document is
// saved by the script and loaded here), in-process checks of the studio (shortcuts, recovery),
// and one test that drives the real window with xdotool under Xvfb.
#include "app/studio.h"

#include "algo/photo/facade_generator.h"
#include "common/feature_coverage.h"
#include "common/small_facade.h"
#include "common/studio_window.h"
#include "model/atomic_file.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

#include <set>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <tuple>

using namespace fenestra;
namespace fs = std::filesystem;

namespace {

fs::path workDir() {
    static fs::path dir;
    if (dir.empty()) {
        dir = fs::temp_directory_path() / ("fenestra_app_tests_" + std::to_string(::getpid()));
        fs::create_directories(dir);
    }
    return dir;
}

// A façade with 3 floors × 4 windows at known rows, 480×360.
const GeneratedFacade& facade() {
    static GeneratedFacade g = [] {
        FacadeParams p = fenestra::test::smallFacadeParams();
        p.noiseSigma = 3.0;
        GeneratedFacade f = generateFacade(p);
        saveImage((workDir() / "facade.png").string(), f.image);
        return f;
    }();
    return g;
}

struct StudioRun {
    int exitCode = -1;
    std::string output;
};

StudioRun runStudio(const std::string& args) {
    facade();
    const std::string cmd = "cd '" + workDir().string() + "' && '" FENESTRA_STUDIO "' " + args + " 2>&1";
    StudioRun r;
    FILE* p = popen(cmd.c_str(), "r");
    char buf[512];
    while (p && fgets(buf, sizeof buf, p)) r.output += buf;
    const int st = p ? pclose(p) : -1;
    r.exitCode = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

std::unique_ptr<Document> runScriptAndLoad(const std::string& name, const std::string& script) {
    const fs::path s = workDir() / (name + ".txt");
    const fs::path proj = workDir() / (name + ".fenestra");
    fs::remove(proj);
    writeFileAtomically(s.string(), script + "\nsave " + proj.string() + "\n");
    const StudioRun r = runStudio("facade.png --script " + s.string() + " --screenshot " + (workDir() / (name + ".png")).string() + " --size 900x600");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    if (!fs::exists(proj)) return nullptr;
    return loadProject(proj.string());
}

const Shape& at(const Document& d, const std::string& path) { return d.tree().shape(d.nodeAtPath(path)); }

}  // namespace

TEST(ScriptedFlow, ManualSplitsAndScreenshot) {
    auto d = runScriptAndLoad("split", "split 0 dir=h at=120\nsplit 0/1 dir=v at=200");
    ASSERT_TRUE(d);
    ASSERT_EQ(at(*d, "0").children.size(), 2u);
    EXPECT_EQ(at(*d, "0/0").rect.h, 120);
    EXPECT_EQ(at(*d, "0/1").splitDirection, SplitDirection::Vertical);
    EXPECT_EQ(at(*d, "0/1/0").rect.w, 200);
    // The screenshot shows the two lines where the façade view puts them: against a screenshot of
    // the unsplit façade, the pixels that changed inside the façade view lie on the horizontal line
    // y = 120 and the vertical line x = 200 below it (Camera2D::toScreen of the fitted view).
    ASSERT_TRUE(runScriptAndLoad("nosplit", ""));
    const ImageRgb8 shot = loadImage((workDir() / "split.png").string()), plain = loadImage((workDir() / "nosplit.png").string());
    ASSERT_EQ(shot.width, 900);
    ASSERT_EQ(shot.height, 600);
    const render::ViewRect v = StudioLayout::compute(900, 600, false).primary;
    render::Camera2D cam;
    cam.fit(480, 360, v);
    const std::vector<std::pair<Vec2, Vec2>> lines = {{cam.toScreen({0, 120}, v), cam.toScreen({480, 120}, v)},
                                                      {cam.toScreen({200, 120}, v), cam.toScreen({200, 360}, v)}};
    const test::Coverage c = test::featureCoverage(shot, plain, lines, v.x, v.y, v.x + v.width, v.y + v.height);
    EXPECT_GE(c.covered, 0.95) << "a split line is missing from the screenshot along part of its length";
    EXPECT_LE(c.offFeature, c.onFeature / 50) << "pixels changed away from the split lines (" << c.onFeature << " on them)";
}

TEST(ScriptedFlow, SyncSplitActsOnEveryMember) {
    auto d = runScriptAndLoad("sync", "split 0 dir=v rel=0.25,0.5,0.75\nselect 0/0 0/1 0/2 0/3\nsync-group-create name=cols\nsplit 0/2 dir=h at=90");
    ASSERT_TRUE(d);
    ASSERT_EQ(at(*d, "0").children.size(), 4u);
    for (int i = 0; i < 4; ++i) {
        const Shape& col = at(*d, "0/" + std::to_string(i));
        ASSERT_EQ(col.children.size(), 2u) << "column " << i;
        EXPECT_EQ(d->tree().shape(col.children[0]).rect.h, 90);
    }
    EXPECT_TRUE(d->groupByName("cols").sync);
}

TEST(ScriptedFlow, AutoSplitFindsTheFloors) {
    // mode=improved: the clustering modes split at the outer window edge this test measures (the
    // grid default lands on the frame/glass edge; tests/app/test_autosplit_preview.cpp covers it).
    auto d = runScriptAndLoad("auto", "autosplit-params dir=h k=2\nautosplit 0 dir=h k=2 mode=improved");
    ASSERT_TRUE(d);
    const Shape& root = at(*d, "0");
    // 3 window floors between wall bands: 7 rows; every split line within 3 px of a true edge.
    ASSERT_EQ(root.children.size(), 7u);
    const std::vector<double> lines = d->tree().splitPositions(root.id);
    for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_NEAR(lines[i], facade().rowEdges[i], 3.0);
    EXPECT_NE(d->tree().shape(root.children[1]).clusterId, kNoCluster);
}

TEST(ScriptedFlow, UndoAndRedo) {
    auto d = runScriptAndLoad("undo", "split 0 dir=h at=100\nsplit 0/1 dir=h at=200\nsplit 0/0 dir=v at=50\nundo\nundo\nredo");
    ASSERT_TRUE(d);
    ASSERT_EQ(at(*d, "0").children.size(), 2u);
    EXPECT_EQ(at(*d, "0/1").children.size(), 2u);
    EXPECT_TRUE(at(*d, "0/0").isLeaf());
}

TEST(ScriptedFlow, BadInputGivesAMessageAndExitCode) {
    const StudioRun missing = runStudio("nothere.png --screenshot x.png --size 640x480");
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.output.find("nothere.png"), std::string::npos) << missing.output;
    writeFileAtomically((workDir() / "bad.txt").string(), "split 0 dir=h at=100\nsplit 0 dir=x at=3\n");
    const StudioRun bad = runStudio("facade.png --script bad.txt --screenshot y.png --size 640x480");
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.output.find("line 2"), std::string::npos) << bad.output;
    writeFileAtomically((workDir() / "corrupt.fenestra").string(), "{ not json");
    const StudioRun corrupt = runStudio("corrupt.fenestra --screenshot z.png --size 640x480");
    EXPECT_EQ(corrupt.exitCode, 1);
    EXPECT_NE(corrupt.output.find("corrupt.fenestra"), std::string::npos) << corrupt.output;
}

TEST(StudioInProcess, ShortcutsAutosaveAndRecovery) {
    facade();
    StudioOptions o;
    o.stateDir = (workDir() / "state").string();
    o.offerRecovery = false;
    Studio st(o);
    st.initGraphics(800, 600, false);
    // Every registered shortcut is unique.
    std::set<std::string> seen;
    for (const Action& a : st.actions().all()) {
        if (a.shortcut.empty()) continue;
        EXPECT_TRUE(seen.insert(a.shortcut).second) << "duplicate shortcut " << a.shortcut << " (" << a.id << ")";
    }
    EXPECT_TRUE(st.actions().find("rectify"));
    ASSERT_TRUE(st.openFile((workDir() / "facade.png").string()));
    ASSERT_TRUE(st.runLine("split 0 dir=h at=150"));
    EXPECT_FALSE(st.runLine("split 0 dir=h at=-5"));  // logged, not thrown
    EXPECT_EQ(st.logEntries().back().level, LogEntry::Error);
    st.autosaveNow();
    ASSERT_TRUE(st.recoveryAvailable());
    Studio again(o);
    again.initGraphics(800, 600, false);
    ASSERT_TRUE(again.recoverLastSession());
    EXPECT_EQ(again.session().document().tree().size(), 3u);
    again.discardRecovery();
    EXPECT_FALSE(again.recoveryAvailable());
    // A frame renders offscreen with the preview beside the façade: the right half of the central
    // area (StudioLayout's secondary rectangle) shows the preview's background colour (0.20, 0.22,
    // 0.26) around the drawn model, which it did not before the preview was turned on.
    const ImageRgb8 before = again.renderOffscreen(2);
    ASSERT_TRUE(again.runLine("view-preview on"));
    const ImageRgb8 img = again.renderOffscreen(2);
    ASSERT_EQ(img.width, 800);
    ASSERT_EQ(img.height, 600);
    const render::ViewRect sec = StudioLayout::compute(800, 600, true).secondary;
    auto isPreviewBackground = [](const std::uint8_t* p) { return std::abs(p[0] - 51) <= 4 && std::abs(p[1] - 56) <= 4 && std::abs(p[2] - 66) <= 4; };
    auto shareInSecondary = [&](const ImageRgb8& im, bool background) {
        long n = 0;
        for (int y = sec.y; y < sec.y + sec.height; ++y)
            for (int x = sec.x; x < sec.x + sec.width; ++x) n += isPreviewBackground(im.at(x, y)) == background;
        return static_cast<double>(n) / (static_cast<double>(sec.width) * sec.height);
    };
    EXPECT_TRUE(isPreviewBackground(img.at(sec.x + 3, sec.y + sec.height - 4))) << "the preview's corner is not its background";
    EXPECT_GT(shareInSecondary(img, true), 0.05) << "no preview background beside the façade view";
    // The framed model, textured with the photo, in the middle of it (9 % of the rectangle here).
    EXPECT_FALSE(isPreviewBackground(img.at(sec.x + sec.width / 2, sec.y + sec.height / 2))) << "no model in the middle of the preview";
    EXPECT_GT(shareInSecondary(img, false), 0.05) << "the preview shows no model";
    EXPECT_LT(shareInSecondary(before, true), 0.01) << "the preview's background was there before it was turned on";
}

TEST(StudioInProcess, RectifyMapsAQuadrilateralOntoARectangle) {
    facade();
    StudioOptions o;
    o.enableAutosave = false;
    o.offerRecovery = false;
    Studio st(o);
    ASSERT_TRUE(st.openFile((workDir() / "facade.png").string()));
    ASSERT_TRUE(st.runLine("rectify corners=30,30,450,30,450,320,30,320 out=" + (workDir() / "rect.png").string()));
    ASSERT_EQ(st.session().document().facades().size(), 2u);
    EXPECT_EQ(st.session().document().facades()[1].imageWidth, 420);
    EXPECT_EQ(st.session().document().facades()[1].imageHeight, 290);
    EXPECT_FALSE(st.runLine("rectify corners=0,0,10,10,20,20,30,30 out=bad.png"));  // collinear: a message, no crash
}

// The real window, real X input events: split twice with the H tool, Ctrl+Z, Ctrl+S.
TEST(RealWindow, XdotoolSplitUndoSave) {
    if (std::system("command -v xdotool >/dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
    facade();
    const fs::path proj = workDir() / "xdotool.fenestra";
    fs::remove(proj);
    const int W = 1000, H = 700;
    const std::string pid = fenestra::test::launchStudioWindow(FENESTRA_STUDIO, workDir(),
                                                               "facade.png --size 1000x700 --no-recovery --state-dir '" + (workDir() / "xstate").string() +
                                                                   "' --save-path '" + proj.string() + "' --verbose",
                                                               workDir() / "xdotool.log");
    ASSERT_FALSE(pid.empty()) << "the studio window did not come up";
    auto sh = [](const std::string& c) { return std::system(c.c_str()); };
    // Where the photo is: the façade view fits it into the primary rectangle (Camera2D::fit).
    const StudioLayout l = StudioLayout::compute(W, H, false);
    const double zoom = 0.95 * std::min(l.primary.width / 480.0, l.primary.height / 360.0);
    auto screen = [&](double ix, double iy) {
        return std::to_string(int(l.primary.x + l.primary.width / 2.0 + (ix - 240) * zoom)) + " " +
               std::to_string(int(l.primary.y + l.primary.height / 2.0 + (iy - 180) * zoom));
    };
    const std::string wid = "$(xdotool search --onlyvisible --name Fenestra | head -1)";
    auto step = [&](const std::string& c) {
        EXPECT_EQ(sh("xdotool " + c), 0) << c;
        std::this_thread::sleep_for(std::chrono::milliseconds(400));
    };
    // The studio logs every action it ran (--verbose); wait for it rather than for a fixed time, so
    // a loaded machine (slow llvmpipe frames) cannot reorder the test's expectations.
    const std::string logPath = (workDir() / "xdotool.log").string();
    auto waitForLog = [&](const std::string& needle, int count) {
        for (int i = 0; i < 150; ++i) {
            const std::string text = fs::exists(logPath) ? readFile(logPath) : std::string();
            int n = 0;
            for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
            if (n >= count) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        return false;
    };
    step("mousemove --window " + wid + " " + screen(240, 180));
    step("key h");
    step("click 1");                                            // split the façade at y ≈ 180
    ASSERT_TRUE(waitForLog("ran split", 1)) << readFile(logPath);
    step("mousemove --window " + wid + " " + screen(240, 270));
    step("click 1");                                            // split the lower half at y ≈ 270
    ASSERT_TRUE(waitForLog("ran split", 2)) << readFile(logPath);
    step("key ctrl+z");                                         // undo the second split
    ASSERT_TRUE(waitForLog("ran undo", 1)) << readFile(logPath);
    step("key ctrl+s");
    for (int i = 0; i < 30 && !fs::exists(proj); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    step("key ctrl+q");
    sh(std::string("sleep 1; kill ") + pid + " 2>/dev/null");
    ASSERT_TRUE(fs::exists(proj)) << readFile((workDir() / "xdotool.log").string());
    auto d = loadProject(proj.string());
    const Shape& root = at(*d, "0");
    ASSERT_EQ(root.children.size(), 2u);
    EXPECT_EQ(root.splitDirection, SplitDirection::Horizontal);
    EXPECT_NEAR(d->tree().splitPositions(root.id)[0], 180, 3);
    EXPECT_TRUE(at(*d, "0/0").isLeaf());
    EXPECT_TRUE(at(*d, "0/1").isLeaf());
}

// The façade view's tools fed with synthetic input (the same ViewInput the studio builds from
// ImGui's io): split at the click, drag a split line, Ctrl+Alt cluster select, polygon.
TEST(FacadeViewTools, SplitDragClusterSelectAndPolygon) {
    facade();
    StudioOptions o;
    o.enableAutosave = false;
    o.offerRecovery = false;
    Studio st(o);
    st.initGraphics(640, 480, false);
    ASSERT_TRUE(st.openFile((workDir() / "facade.png").string()));
    View* v = st.view("Façade");
    ASSERT_TRUE(v);
    const render::ViewRect rect{0, 0, 480, 360};
    v->render(rect, 360);  // fits: zoom 0.95 about the image centre
    auto screen = [](double ix, double iy) { return std::pair<double, double>{(ix - 240) * 0.95 + 240, (iy - 180) * 0.95 + 180}; };
    auto click = [&](double ix, double iy, bool ctrl = false, bool alt = false) {
        ViewInput in;
        std::tie(in.mouseX, in.mouseY) = screen(ix, iy);
        in.hovered = true;
        in.ctrl = ctrl;
        in.alt = alt;
        in.pressed[0] = in.down[0] = true;
        v->input(in, rect);
        in.pressed[0] = in.down[0] = false;
        in.released[0] = true;
        v->input(in, rect);
    };
    const Document& d = st.session().document();
    st.setTool(Tool::SplitV);
    click(100, 50);
    ASSERT_EQ(at(d, "0").children.size(), 2u);
    EXPECT_NEAR(d.tree().splitPositions(d.nodeAtPath("0"))[0], 100, 1.5);

    // Drag the line from x=100 to x=150 with the select tool: one move-line step.
    st.setTool(Tool::Select);
    const std::size_t steps = st.session().undoStack().size();
    ViewInput in;
    std::tie(in.mouseX, in.mouseY) = screen(100, 200);
    in.hovered = true;
    in.pressed[0] = in.down[0] = true;
    v->input(in, rect);
    in.pressed[0] = false;
    const auto [mx, my] = screen(150, 200);
    in.dx = mx - in.mouseX;
    in.mouseX = mx;
    in.mouseY = my;
    v->input(in, rect);
    in.down[0] = false;
    in.released[0] = true;
    in.dx = 0;
    v->input(in, rect);
    EXPECT_EQ(st.session().undoStack().size(), steps + 1);
    EXPECT_NEAR(d.tree().splitPositions(d.nodeAtPath("0"))[0], 150, 1.5);

    // Auto-split the right part into columns, then Ctrl+Alt click selects same-cluster siblings.
    ASSERT_TRUE(st.runLine("autosplit 0/1 dir=v k=2"));
    const std::size_t columns = at(d, "0/1").children.size();
    ASSERT_GE(columns, 3u);
    const Rect c0 = at(d, "0/1/0").rect;
    click(c0.x + c0.w / 2, 180, true, true);
    std::size_t sameCluster = 0;
    for (NodeId c : at(d, "0/1").children) sameCluster += d.tree().shape(c).clusterId == at(d, "0/1/0").clusterId;
    EXPECT_EQ(st.session().selection().size(), sameCluster);

    // Polygon tool: three clicks in the left leaf, double-click closes it.
    st.setTool(Tool::Polygon);
    click(20, 20);
    click(120, 20);
    click(70, 120);
    ViewInput dbl;
    std::tie(dbl.mouseX, dbl.mouseY) = screen(70, 120);
    dbl.hovered = true;
    dbl.doubleClicked = true;
    v->input(dbl, rect);
    ASSERT_EQ(at(d, "0/0").polygons.size(), 1u);
    EXPECT_EQ(at(d, "0/0").polygons[0].points.size(), 3u);
    EXPECT_NEAR(at(d, "0/0").polygons[0].points[1].x, 120.0 / 150.0, 0.02);
}
