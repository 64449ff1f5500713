// Studio flows of issue 6 on the bundled sample scan (assets/scans: windows 1.4 × 1.8 m recessed
// 0.25 m, shop windows 2.6 × 2.4 m recessed 0.15 m): .offc templates opened like any file, enhance
// through the background task (the UI keeps rendering frames while it runs; the result is one undo
// step), a template assigned to a sync-group, fit-templates, the sculpt view's live depth preview and
// its exact mesh, the template editor (inline parse errors, arch generator, Apply as one step), a
// scripted run through `fenestra --script`, and a render baseline of the editor's 3-D preview.
#include "app/studio.h"

#include "algo/sculpt/sculpt.h"
#include "app/sculpt_view.h"
#include "common/obj_reader.h"
#include "common/temp_dir.h"
#include "model/atomic_file.h"
#include "model/project_file.h"
#include "render_test_util.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

using namespace fenestra;

namespace {

const std::string kSource = FENESTRA_SOURCE_DIR;
const std::string kScan = kSource + "/assets/scans/scan.ply";
const std::string kMesh = kSource + "/assets/scans/coarse.obj";

void writeRect(const std::string& path, double w, double h, const std::string& code) {
    std::ofstream(path) << "OFFC\n4 1 4\n0 0 0\n" << w << " 0 0\n" << w << " " << h << " 0\n0 " << h << " 0\n4 0 1 2 3 \"" << code << "\"\n";
}

StudioOptions quietOptions() {
    StudioOptions o;
    o.enableAutosave = false;
    o.offerRecovery = false;
    return o;
}

std::size_t placedCount(const Document& d) {
    std::size_t n = 0;
    d.tree().forEach([&](const Shape& s) { n += s.attributes.templateAssignment.has_value(); });
    return n;
}

// What enhance promises of its OBJ: a closed mesh (every edge, by vertex position, shared by
// exactly two faces), with the windows carved in (more faces than the coarse model's).
struct ObjMesh {
    int faces = 0;
    int openEdges = 0;  // edges used by other than two faces
};
ObjMesh readObjClosure(const std::string& path) {
    const auto obj = test::readObj<std::array<double, 3>>(path);
    auto key = [&](std::uint32_t i) {
        const auto& p = obj.vertices.at(i);
        return std::array<long long, 3>{std::llround(p[0] * 1e5), std::llround(p[1] * 1e5), std::llround(p[2] * 1e5)};
    };
    std::map<std::pair<std::array<long long, 3>, std::array<long long, 3>>, int> edges;
    for (const auto& f : obj.faces)
        for (std::size_t k = 0; k < f.size(); ++k) {
            auto a = key(f[k]), b = key(f[(k + 1) % f.size()]);
            if (b < a) std::swap(a, b);
            ++edges[{a, b}];
        }
    ObjMesh m;
    m.faces = static_cast<int>(obj.faces.size());
    for (const auto& [e, n] : edges) m.openEdges += n != 2;
    return m;
}

int coarseFaces() { return static_cast<int>(test::readObj<std::array<double, 3>>(kMesh).faces.size()); }

// Renders frames until the background job has ended (and was applied by the studio's frame), at
// most `seconds`. Returns how many frames were drawn while it was still running.
int framesUntilIdle(Studio& st, double seconds) {
    int whileRunning = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (st.templateStudio().tasks().busy()) {
        st.renderOffscreen(1);
        if (st.templateStudio().tasks().busy()) ++whileRunning;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    st.renderOffscreen(1);  // the frame that collects and applies the result
    return whileRunning;
}

}  // namespace

TEST(TemplateStudio, EnhanceInTheBackgroundAssignFitAndLiveDepth) {
    test::TempDir dir;
    writeRect(dir.file("window.offc"), 1.4, 1.8, "{-(0.25/0)$}");
    writeRect(dir.file("shop.offc"), 2.6, 2.4, "{-(0.15/0)$}");
    Studio st(quietOptions());
    st.initGraphics(1100, 720, false);
    ASSERT_TRUE(st.openFile(kScan));
    ASSERT_TRUE(st.openFile(kMesh));
    // .offc files open through the studio's file opener (also drag and drop, `fenestra FILE.offc`).
    ASSERT_TRUE(st.openFile(dir.file("window.offc")));
    ASSERT_TRUE(st.openFile(dir.file("shop.offc")));
    const Document& d = st.session().document();
    ASSERT_EQ(d.templates().size(), 2u);
    EXPECT_TRUE(st.templateStudio().libraryOpen());
    EXPECT_FALSE(st.openFile(dir.file("missing.offc")));  // a message, no crash
    const std::size_t stepsBefore = st.session().undoStack().size();

    // Enhance off the UI thread: frames keep coming while it runs, the result is ONE undo step.
    ASSERT_TRUE(st.runLine("enhance-background out=" + dir.file("detailed.obj")));
    EXPECT_TRUE(st.templateStudio().tasks().busy());
    EXPECT_FALSE(st.runLine("enhance-background out=" + dir.file("again.obj")));  // one job at a time
    const int frames = framesUntilIdle(st, 180.0);
    EXPECT_GT(frames, 0) << "the UI did not draw a single frame while enhance ran";
    ASSERT_FALSE(st.templateStudio().tasks().busy());
    ASSERT_EQ(st.session().undoStack().size(), stepsBefore + 1) << st.logEntries().back().text;
    ASSERT_GE(d.facades().size(), 1u);
    const std::size_t placed = placedCount(d);
    EXPECT_GT(placed, 10u);
    const ObjMesh detailed = readObjClosure(dir.file("detailed.obj"));
    EXPECT_EQ(detailed.openEdges, 0) << "the enhanced OBJ is not closed";
    EXPECT_GT(detailed.faces, coarseFaces() + 4 * static_cast<int>(placed)) << "the windows are not carved into the OBJ";
    ASSERT_TRUE(st.runLine("undo"));
    EXPECT_EQ(d.facades().size(), 0u);
    EXPECT_EQ(placedCount(d), 0u);
    ASSERT_TRUE(st.runLine("redo"));
    EXPECT_EQ(placedCount(d), placed);

    // A sync-group of two tiles with templates: assigning to one member assigns to the other.
    std::vector<NodeId> tiles;
    d.tree().forEach([&](const Shape& s) {
        if (s.attributes.templateAssignment && s.attributes.templateAssignment->name == "window" && tiles.size() < 2) tiles.push_back(s.id);
    });
    ASSERT_EQ(tiles.size(), 2u);
    ASSERT_TRUE(st.runLine("select " + d.pathOf(tiles[0]) + " " + d.pathOf(tiles[1])));
    ASSERT_TRUE(st.runLine("sync-group-create name=pair"));
    ASSERT_TRUE(st.runLine("sync-activate pair"));
    const std::size_t s0 = st.session().undoStack().size();
    ASSERT_TRUE(st.runLine("template-assign " + d.pathOf(tiles[0]) + " template=shop"));
    EXPECT_EQ(st.session().undoStack().size(), s0 + 1);
    for (NodeId t : tiles) EXPECT_EQ(d.tree().shape(t).attributes.templateAssignment->name, "shop");
    ASSERT_TRUE(st.runLine("undo"));
    for (NodeId t : tiles) EXPECT_EQ(d.tree().shape(t).attributes.templateAssignment->name, "window");
    ASSERT_TRUE(st.runLine("sync-activate none"));

    // Reassign one tile by hand, then fit templates again: one step that puts the fitted one back.
    ASSERT_TRUE(st.runLine("template-assign " + d.pathOf(tiles[0]) + " template=shop"));
    EXPECT_EQ(d.tree().shape(tiles[0]).attributes.templateAssignment->name, "shop");
    const std::size_t s1 = st.session().undoStack().size();
    ASSERT_TRUE(st.runLine("fit-templates"));
    EXPECT_EQ(st.session().undoStack().size(), s1 + 1);
    EXPECT_EQ(placedCount(d), placed);
    ASSERT_TRUE(d.tree().shape(tiles[0]).attributes.templateAssignment);
    EXPECT_EQ(d.tree().shape(tiles[0]).attributes.templateAssignment->name, "window");

    // The sculpt view: a preview of every placement at once, then the exact mesh.
    ASSERT_TRUE(st.runLine("sculpt-view on"));
    auto* sv = dynamic_cast<SculptView*>(st.view(SculptView::kName));
    ASSERT_TRUE(sv);
    st.renderOffscreen(2);
    ASSERT_TRUE(sv->problem().empty()) << sv->problem();
    ASSERT_EQ(sv->elementCount(), placedCount(d));
    ASSERT_TRUE(sv->waitForExact()) << sv->problem();
    EXPECT_TRUE(sv->showingExact());
    const sculpt::MeshCheck exact = sculpt::checkMesh(sv->shownMesh());
    EXPECT_TRUE(exact.ok()) << exact.summary();

    // Dragging the depth slider updates the preview in place; nothing changes in the document.
    const Mesh before = sv->shownMesh();
    const std::size_t builds = sv->previewBuilds(), updates = sv->previewUpdates(), steps = st.session().undoStack().size();
    ASSERT_TRUE(st.runLine("select"));  // nothing selected: the slider acts on every placement
    for (double v : {1.5, 2.0, 2.5}) {
        st.templateStudio().setDepthDrag({true, true, {}, v});
        st.renderOffscreen(1);
    }
    EXPECT_EQ(sv->previewUpdates(), updates + 3);
    EXPECT_EQ(sv->previewBuilds(), builds);
    EXPECT_FALSE(sv->showingExact());
    EXPECT_EQ(st.session().undoStack().size(), steps);
    EXPECT_NE(sv->shownMesh().vertices.size(), 0u);
    // Release: ONE undo step for the whole drag; every placement now has weight 2.5.
    st.templateStudio().commitDrag();
    EXPECT_EQ(st.session().undoStack().size(), steps + 1);
    d.tree().forEach([&](const Shape& s) {
        if (s.attributes.templateAssignment) {
            EXPECT_DOUBLE_EQ(s.attributes.templateAssignment->weight, 2.5);
        }
    });
    st.renderOffscreen(1);
    EXPECT_EQ(sv->previewBuilds(), builds + 1);  // rebuilt for the committed revision
    ASSERT_TRUE(sv->waitForExact()) << sv->problem();
    EXPECT_TRUE(sculpt::checkMesh(sv->shownMesh()).ok());
    EXPECT_LT(sculpt::meshVolume(sv->shownMesh()), sculpt::meshVolume(before)) << "deeper recesses remove more volume";
    ASSERT_TRUE(st.runLine("undo"));
    d.tree().forEach([&](const Shape& s) {
        if (s.attributes.templateAssignment) {
            EXPECT_DOUBLE_EQ(s.attributes.templateAssignment->weight, 1.0);
        }
    });
    std::printf("[ sculpt   ] %zu elements: preview update %.2f ms, upload %.2f ms, exact %.0f ms\n", sv->elementCount(), sv->lastPreviewMs(),
                sv->lastUploadMs(), sv->lastExactMs());
}

TEST(TemplateStudio, CancelledJobChangesNothing) {
    Studio st(quietOptions());
    st.initGraphics(800, 600, false);
    ASSERT_TRUE(st.openFile(kScan));
    const std::size_t steps = st.session().undoStack().size();
    ASSERT_TRUE(st.runLine("facade-split-background"));
    ASSERT_TRUE(st.runLine("task-cancel"));
    framesUntilIdle(st, 120.0);
    EXPECT_EQ(st.session().undoStack().size(), steps);
    EXPECT_EQ(st.session().document().facades().size(), 0u);
    // And run to the end, it is one step.
    ASSERT_TRUE(st.runLine("facade-split-background"));
    ASSERT_TRUE(st.runLine("task-wait"));
    EXPECT_EQ(st.session().undoStack().size(), steps + 1);
    EXPECT_GE(st.session().document().facades().size(), 1u);
    // A result whose document changed meanwhile is refused with a message, not applied.
    ASSERT_TRUE(st.runLine("facade-split-background"));
    ASSERT_TRUE(st.runLine("undo"));
    EXPECT_FALSE(st.runLine("task-wait"));
    EXPECT_EQ(st.session().document().facades().size(), 0u);
}

TEST(TemplateStudio, EditorParsesInlineBuildsArchesAndAppliesAsOneStep) {
    test::TempDir dir;
    writeRect(dir.file("window.offc"), 1.2, 1.6, "{-(0.3/0)$}");
    Studio st(quietOptions());
    st.initGraphics(1000, 700, false);
    ASSERT_TRUE(st.runLine("template-load " + dir.file("window.offc")));
    ASSERT_TRUE(st.runLine("template-edit window"));
    TemplateDraft& draft = st.templateStudio().draft();
    // A typo: the error names its column, the face keeps its last good codes, Apply is refused.
    const FaceCodeStatus bad = draft.setCodeText(0, "{-(0.3/0)x}");
    EXPECT_FALSE(bad.ok);
    EXPECT_EQ(bad.column, 10) << bad.message;
    EXPECT_TRUE(draft.problem().has_value());
    EXPECT_FALSE(st.runLine("template-apply"));
    EXPECT_TRUE(draft.setCodeText(0, "{-(0.3/0.05)$}{-(0.1/0)$}").ok);
    // An arch door beside the window: a rectangle topped by a half circle of 8 segments, one face.
    draft.addArch(1.5, 0.0, 1.0, 1.2, 8, "{-(0.4/0)$}");
    ASSERT_EQ(draft.mesh().faces.size(), 2u);
    EXPECT_EQ(draft.mesh().faces[1].vertices.size(), 4u + 7u);
    EXPECT_NEAR(draft.mesh().bounds().height(), 1.7, 1e-12);
    EXPECT_FALSE(draft.problem().has_value()) << *draft.problem();
    const std::size_t steps = st.session().undoStack().size();
    ASSERT_TRUE(st.runLine("template-apply"));
    EXPECT_EQ(st.session().undoStack().size(), steps + 1);
    const TemplateEntry& e = st.session().document().templates().get("window");
    EXPECT_EQ(e.mesh.faces.size(), 2u);
    EXPECT_EQ(formatFaceCodes(e.mesh.faces[0].codes), "{-(0.3/0.05)$}{-(0.1/0)$}");
    // The preview: the template sculpted into a wall block, closed and with the recesses' volume gone.
    st.renderOffscreen(2);
    const Mesh block = templateBlockMesh(e.mesh);
    const sculpt::MeshCheck c = sculpt::checkMesh(block);
    EXPECT_TRUE(c.ok()) << c.summary();
    EXPECT_LT(c.volume, (2.5 + 0.6) * (1.7 + 0.6) * 1.3);  // block 1.3 m thick: 0.8 m of codes + 0.5
    ASSERT_TRUE(st.runLine("undo"));
    EXPECT_EQ(st.session().document().templates().get("window").mesh.faces.size(), 1u);
    // Duplicate and save as .offc; the saved file loads back equal.
    ASSERT_TRUE(st.runLine("template-duplicate window as=window2"));
    ASSERT_TRUE(st.runLine("template-save window2 " + dir.file("w2.offc")));
    ASSERT_TRUE(st.runLine("template-load " + dir.file("w2.offc") + " name=w2"));
    EXPECT_EQ(st.session().document().templates().get("w2").mesh.vertices, st.session().document().templates().get("window").mesh.vertices);
    // Scaling a draft to a new size.
    draft.scaleTo(2.0, 3.0);
    EXPECT_NEAR(draft.mesh().bounds().width(), 2.0, 1e-12);
    EXPECT_NEAR(draft.mesh().bounds().height(), 3.0, 1e-12);
}

TEST(TemplateStudio, EditorPreviewBaseline) {
    Studio st(quietOptions());
    st.initGraphics(800, 600, false);
    const std::string arch = kSource + "/assets/templates/arch_door.offc";
    ASSERT_TRUE(st.runLine("template-load " + arch + " name=arch"));
    ASSERT_TRUE(st.runLine("template-edit arch"));
    st.templateStudio().renderEditorPreview(240, 240);
    const ImageRgb8 img = st.templateStudio().editorPreviewImage();
    ASSERT_EQ(img.width, 240);
    fenestra::testing::expectMatchesBaseline(img, "template_editor_preview_arch");
}

// The same flow as a script through the real binary: templates, enhance in the background,
// task-wait, save; the saved project has the walls and the placements.
TEST(TemplateStudio, ScriptedEnhanceThroughTheBinary) {
    test::TempDir dir;
    writeRect(dir.file("window.offc"), 1.4, 1.8, "{-(0.25/0)$}");
    writeRect(dir.file("shop.offc"), 2.6, 2.4, "{-(0.15/0)$}");
    const std::string proj = dir.file("enhanced.fenestra");
    writeFileAtomically(dir.file("s.txt"), "template-load window.offc\ntemplate-load shop.offc\nenhance-background out=detailed.obj\ntask-wait\n"
                                           "template-library on\nsculpt-view on\nsave " + proj + "\n");
    const std::string cmd = "cd '" + dir.path().string() + "' && '" FENESTRA_STUDIO "' '" + kScan + "' '" + kMesh +
                            "' --script s.txt --screenshot shot.png --size 1100x720 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[512];
    while (p && fgets(buf, sizeof buf, p)) out += buf;
    const int status = p ? pclose(p) : -1;
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
    auto doc = loadProject(proj);
    EXPECT_GE(doc->facades().size(), 1u);
    EXPECT_EQ(doc->templates().size(), 2u);
    EXPECT_GT(placedCount(*doc), 10u);
    const ObjMesh detailed = readObjClosure(dir.file("detailed.obj"));
    EXPECT_EQ(detailed.openEdges, 0) << "the enhanced OBJ is not closed";
    EXPECT_GT(detailed.faces, coarseFaces() + 4 * static_cast<int>(placedCount(*doc))) << "the windows are not carved into the OBJ";
}

// The facility on its own: a finished job hands over its apply exactly once, a cancelled one
// (checkCancelled) and a failed one (its message) hand over nothing, one job at a time.
TEST(BackgroundTasks, FinishCancelFailAndOneAtATime) {
    BackgroundTasks t;
    int applied = 0;
    t.start("sum", [&](TaskProgress& p) -> TaskApply {
        p.report(0.5, "half");
        return [&applied](Session&) { ++applied; };
    });
    EXPECT_THROW(t.start("second", [](TaskProgress&) -> TaskApply { return {}; }), InvalidStateError);
    t.wait();
    auto out = t.poll();
    ASSERT_TRUE(out);
    EXPECT_EQ(out->status, TaskOutcome::Status::Finished);
    Session s;
    out->apply(s);
    EXPECT_EQ(applied, 1);
    EXPECT_FALSE(t.poll());
    EXPECT_FALSE(t.busy());

    std::atomic<bool> looping{false};
    t.start("loop", [&](TaskProgress& p) -> TaskApply {
        for (;;) {
            looping = true;
            p.checkCancelled();
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    });
    while (!looping) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_TRUE(t.running());
    t.cancel();
    t.wait();
    out = t.poll();
    ASSERT_TRUE(out);
    EXPECT_EQ(out->status, TaskOutcome::Status::Cancelled);
    EXPECT_FALSE(out->apply);

    t.start("broken", [](TaskProgress&) -> TaskApply { throw InvalidArgumentError("scan.ply: no wall"); });
    t.wait();
    out = t.poll();
    ASSERT_TRUE(out);
    EXPECT_EQ(out->status, TaskOutcome::Status::Failed);
    EXPECT_EQ(out->error, "scan.ply: no wall");
    EXPECT_EQ(t.started(), 3);
}
