// Registration of a scan onto the model (issue 5) and the "Split functions" panel:
// scan-icp undoes a deliberate misalignment of a synthetic scan and undo restores the transform
// exactly; facade-split uses the registered points; the scan view draws, picks and selects a
// registered layer where it is shown; the panel's pure plot data agrees with the split; a re-split
// through the panel is one undo step.
#include "app/scan_actions.h"
#include "app/scan_view.h"
#include "app/split_plot_panel.h"
#include "app/studio.h"
#include "algo/algo_actions.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/scan_tools.h"
#include "algo/synth/ground_truth.h"
#include "io/point_cloud_io.h"
#include "model/commands/point_commands.h"
#include "model/project_file.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>

using namespace fenestra;
using namespace fenestra::test;

namespace {

const synth::SynthOutput& building() {
    static const synth::SynthOutput out = [] {
        synth::BuildingSpec b;
        b.width = 24.0;
        b.depth = 12.0;
        b.floorHeights = {3.2, 3.2, 3.2, 3.2, 3.2};
        b.walls[0].grid = {6, 1.4, 1.8, 0.7, 0.25, {}, {}};
        synth::SynthSettings s;
        s.scan.targetPoints = 60000;
        s.scan.sigma = 0.02;
        s.occluders = synth::OccluderPreset::None;
        return synth::synthesize(b, s);
    }();
    return out;
}

// The synthetic scan and its coarse model as two layers; returns the cloud's id.
ScanLayerId addLayers(Session& s) {
    ScanLayer c;
    c.name = "scan.ply";
    c.cloud = std::make_shared<PointCloud>(building().scan.cloud);
    auto add = std::make_unique<AddScanLayer>(std::move(c));
    AddScanLayer* raw = add.get();
    s.undoStack().push(std::move(add));
    ScanLayer m;
    m.name = "coarse.obj";
    m.mesh = std::make_shared<Mesh>(building().coarse);
    s.undoStack().push(std::make_unique<AddScanLayer>(std::move(m)));
    return raw->id();
}

ActionRegistry registry() {
    ActionRegistry r = makeStandardActions();
    registerScanActions(r);
    return r;
}

ActionArgs named(std::initializer_list<std::pair<const std::string, std::string>> kv) {
    ActionArgs a;
    a.named = kv;
    return a;
}

double fitOf(const Session& s, ScanLayerId id) {
    const ScanLayer& l = s.document().scans().get(id);
    for (const ScanLayer& m : s.document().scans().all())
        if (m.isMesh()) return scanToMeshFit(transformedPoints(l, true), transformedMesh(m), 1.0).rms;
    return -1;
}

}  // namespace

TEST(ScanRegistration, IcpUndoesAShiftAndUndoRestoresItExactly) {
    Session s;
    const ScanLayerId id = addLayers(s);
    const ActionRegistry reg = registry();
    std::vector<std::string> logged;
    setScanActionLog([&](const std::string& line) { logged.push_back(line); });
    const double aligned = fitOf(s, id);
    // Across the wall, up and a turn: what a street scan's GPS/IMU error looks like. (Along the
    // wall is not observable from one façade and the ground, see test_lidar_mapping.cpp.)
    reg.run(s, "scan-nudge", named({{"dy", "-0.25"}, {"dz", "0.15"}, {"yaw", "1.5"}}), 0.0);
    const glm::dmat4 nudged = s.document().scans().get(id).transform;
    const std::size_t steps = s.undoStack().size();
    const double before = fitOf(s, id);
    const auto t0 = std::chrono::steady_clock::now();
    reg.run(s, "scan-icp", named({{"scan", "scan.ply"}}), 1.0);
    const double icpMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(s.undoStack().size(), steps + 1) << "one undo step";
    const double after = fitOf(s, id);
    std::printf("[ scan-icp ] RMS aligned %.4f m, shifted %.4f m, after ICP %.4f m; %.0f ms (60k points)\n", aligned, before, after, icpMs);
    ASSERT_EQ(logged.size(), 1u);
    std::printf("[ scan-icp ] %s\n", logged[0].c_str());
    EXPECT_NE(logged[0].find("RMS"), std::string::npos);
    EXPECT_GT(before, 3 * after);
    EXPECT_LT(after, aligned + 0.01);
    // The registration is (nearly) the identity again for the wall's points: across and up.
    const ScanLayer& l = s.document().scans().get(id);
    EXPECT_NEAR(std::atan2(l.transform[0][1], l.transform[0][0]), 0.0, 1e-3) << "the turn is undone";
    for (std::size_t i = 0; i < l.pointCount(); i += 997) {
        const glm::dvec3 d = l.transformedWorld(i) - l.cloud->world(i);
        ASSERT_LT(std::abs(d.y), 0.03) << i;
        ASSERT_LT(std::abs(d.z), 0.03) << i;
    }
    s.undoStack().undo();
    EXPECT_EQ(s.document().scans().get(id).transform, nudged) << "undo restores the transform bit for bit";
    s.undoStack().undo();
    EXPECT_FALSE(s.document().scans().get(id).hasTransform());
    s.undoStack().redo();
    s.undoStack().redo();
    EXPECT_NEAR(fitOf(s, id), after, 1e-9);
    reg.run(s, "scan-reset-transform", {}, 2.0);
    EXPECT_FALSE(s.document().scans().get(id).hasTransform());
    EXPECT_THROW(reg.run(s, "scan-reset-transform", {}, 3.0), InvalidStateError);
    EXPECT_THROW(reg.run(s, "scan-nudge", {}, 3.0), InvalidArgumentError);
    EXPECT_THROW(reg.run(s, "scan-icp", named({{"scan", "nope.ply"}}), 3.0), InvalidArgumentError);
    EXPECT_THROW(reg.run(s, "scan-icp", named({{"max-distance", "-1"}}), 3.0), InvalidArgumentError);
    setScanActionLog({});
}

TEST(ScanRegistration, FacadeSplitUsesTheRegisteredPoints) {
    TempDir dir;
    const ActionRegistry reg = registry();
    glm::dvec3 origins[2];
    for (int moved = 0; moved < 2; ++moved) {
        Session s;
        addLayers(s);
        s.setProjectPath(dir.file("p" + std::to_string(moved) + ".fenestra"));
        if (moved) reg.run(s, "scan-nudge", named({{"dy", "1.5"}, {"dz", "0.5"}}), 0.0);
        reg.run(s, "facade-split", named({{"mesh", "none"}}), 1.0);
        ASSERT_EQ(s.document().facades().size(), 1u);
        origins[moved] = s.document().facades()[0].wallFrame->origin;
        EXPECT_EQ(s.document().tree().shape(s.document().facades()[0].root).children.size(), 5u);
        if (moved) {
            // The re-split finds the wall where the registered points are, too.
            ActionArgs a;
            a.positional = {"0"};
            reg.run(s, "facade-resplit", a, 2.0);
            EXPECT_EQ(s.document().tree().shape(s.document().facades()[0].root).children.size(), 5u);
        }
    }
    EXPECT_NEAR(origins[1].y - origins[0].y, 1.5, 0.05);
    EXPECT_NEAR(origins[1].z - origins[0].z, 0.5, 0.05);
}

TEST(SplitPlot, DataAgreesWithTheSplit) {
    const auto& b = building();
    // The front wall's points in its frame (the pipeline does the mapping).
    const lidar::PipelineResult r = lidar::runFacadeSplit(b.scan.cloud, b.coarse, lidar::PipelineParams{});
    ASSERT_EQ(r.walls.size(), 1u);
    const lidar::FacadeGrid& g = r.walls[0].grid;
    const lidar::SplitParams p;
    const SplitPlotData d = splitPlotData(g, p);
    EXPECT_EQ(d.horizontal.size(), g.functions.horizontal.size());
    std::size_t accepted = 0;
    for (const SplitPlotMinimum& m : d.minima) {
        accepted += m.accepted;
        EXPECT_EQ(m.accepted, m.rejected.empty());
        EXPECT_DOUBLE_EQ(m.value, sampleAt(d.horizontal, 0.0, d.step, m.y));
    }
    EXPECT_EQ(accepted, g.floorLines.size()) << "every floor line comes from one accepted minimum";
    EXPECT_EQ(g.floorLines.size(), 4u);
    EXPECT_GT(d.minima.size(), accepted) << "the synthetic wall has minima the 2 m rule rejects";
    for (double y : g.floorLines) {
        double nearest = 1e9;
        for (const SplitPlotMinimum& m : d.minima)
            if (m.accepted) nearest = std::min(nearest, std::abs(m.y - y));
        EXPECT_LE(nearest, p.h / 2 + 1e-9) << "the gap-centre move stays within h/2";
    }
    ASSERT_EQ(d.zeroIntervals.size(), d.columnLines.size());
    for (std::size_t i = 0; i < d.columnLines.size(); ++i) {
        EXPECT_NEAR(d.columnLines[i], 0.5 * (d.zeroIntervals[i].first + d.zeroIntervals[i].second), 1e-9);
        EXPECT_EQ(sampleAt(std::vector<double>(d.vertical.begin(), d.vertical.end()), 0.0, d.step, d.columnLines[i]), 0.0);
    }
    EXPECT_EQ(d.columnLines.size(), 5u);
    EXPECT_GE(d.confidentFloor, 0);
    EXPECT_LT(d.floorBottom, d.floorTop);
    EXPECT_TRUE(std::isnan(sampleAt(d.horizontal, 0.0, d.step, -1.0)));
    EXPECT_TRUE(std::isnan(sampleAt(d.horizontal, 0.0, d.step, d.height + 1.0)));
}

TEST(SplitPlot, PanelComputesCachesAndResplitsAsOneStep) {
    TempDir dir;
    StudioOptions o;
    o.stateDir = dir.file("state");
    o.offerRecovery = false;
    o.enableAutosave = false;
    Studio st(o);
    st.initGraphics(1000, 800, false);
    addLayers(st.session());
    st.session().setProjectPath(dir.file("p.fenestra"));
    ASSERT_TRUE(st.runAction("facade-split"));
    SplitPlotPanel panel(st);
    const auto r = panel.waitForResult();
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->error.empty()) << r->error;
    std::printf("[ split panel ] %zu wall points, functions in %.0f ms\n", r->wallPoints, r->ms);
    EXPECT_EQ(r->plot.floorLines.size(), 4u);
    EXPECT_EQ(r->plot.columnLines.size(), 5u);
    EXPECT_EQ(panel.computations(), 1);
    EXPECT_EQ(panel.waitForResult(), r) << "cached";
    EXPECT_EQ(panel.computations(), 1);
    // Drawing the panel (into a private ImGui context: no GL needed for the draw lists).
    ImGuiContext* previous = ImGui::GetCurrentContext();
    ImGuiContext* ctx = ImGui::CreateContext();
    ImGui::SetCurrentContext(ctx);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(400, 700);
    unsigned char* pixels;
    int w, h;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    for (int frame = 0; frame < 3; ++frame) {
        io.MousePos = ImVec2(200, 200 + 40.0f * frame);  // over the plots: the hover tooltips run
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(400, 700));
        ImGui::Begin("Split functions");
        panel.draw();
        ImGui::End();
        ImGui::Render();
        EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 500) << "the plots were drawn";
    }
    ImGui::DestroyContext(ctx);
    ImGui::SetCurrentContext(previous);
    EXPECT_EQ(st.session().undoStack().size(), 3u) << "drawing changed nothing";

    // Hiding points changes the state version: the plot is recomputed.
    const ScanLayerId cloud = st.session().document().scans().all().front().id;
    st.session().undoStack().push(std::make_unique<SetPointStates>(cloud, std::vector<std::uint32_t>{0, 1, 2}, PointStateChange{kPointHidden, 0}, "Hide"));
    ASSERT_TRUE(panel.waitForResult());
    EXPECT_EQ(panel.computations(), 2);

    // A re-split through the panel: one undo step, the tree the preview showed, undo restores it.
    const std::string before = canonicalDump(st.session().document());
    const std::size_t steps = st.session().undoStack().appliedCount();
    panel.params().w = 3.0;  // closes the gaps between the windows
    const auto wide = panel.waitForResult();
    ASSERT_TRUE(wide && wide->error.empty());
    ASSERT_TRUE(panel.apply());
    EXPECT_EQ(st.session().undoStack().appliedCount(), steps + 1);
    const Document& doc = st.session().document();
    const auto& floors = doc.tree().shape(doc.facades()[0].root).children;
    ASSERT_EQ(floors.size(), wide->plot.floorLines.size() + 1);
    const std::size_t conf = floors.size() - 1 - static_cast<std::size_t>(wide->plot.confidentFloor);  // tree rows run top down
    const std::size_t tiles = doc.tree().shape(floors[conf]).children.size();
    EXPECT_EQ(tiles == 0 ? 1 : tiles, wide->plot.columnLines.size() + 1) << "the applied tree is the previewed one";
    ASSERT_TRUE(st.runAction("undo"));
    EXPECT_EQ(canonicalDump(st.session().document()), before);
    EXPECT_EQ(resplitArgs(0, panel.params()).string("w"), "3");
}

TEST(ScanRegistration, ViewDrawsPicksAndSelectsTheRegisteredCloud) {
    TempDir dir;
    const glm::dvec3 shift(700000.0, 5300000.0, 20.0);
    PointCloud c;
    c.origin = shift;
    for (int iy = 0; iy <= 20; ++iy)
        for (int ix = 0; ix <= 20; ++ix) c.positions.emplace_back(ix * 0.1f, iy * 0.1f, 0.0f);
    c.positions.emplace_back(1.0f, 1.0f, 1.0f);  // a post, index 441
    writePointCloud(dir.file("grid.ply"), c);
    StudioOptions o;
    o.stateDir = dir.file("state");
    o.offerRecovery = false;
    o.enableAutosave = false;
    Studio st(o);
    st.initGraphics(1600, 700, false);  // the scan view gets half of the central area
    ASSERT_TRUE(st.openFile(dir.file("grid.ply")));
    auto* view = dynamic_cast<ScanView*>(st.view("Scan"));
    ASSERT_NE(view, nullptr);
    st.renderOffscreen(2);
    view->camera().presetTop(shift + glm::dvec3(-1.0, -1.0, 0.0), shift + glm::dvec3(8.0, 3.0, 1.0));
    // Nudge 5 m east and 0.5 m up by the gizmo's step: two undo steps.
    view->setNudgeStep(5.0, 0.5);
    ASSERT_TRUE(view->nudge(NudgeAxis::X, +1));
    view->setNudgeStep(0.5, 0.5);
    ASSERT_TRUE(view->nudge(NudgeAxis::Z, +1));
    const ScanLayer& l = st.session().document().scans().all().front();
    EXPECT_NEAR(l.transform[3][0], 5.0, 1e-9);
    EXPECT_NEAR(l.transform[3][2], 0.5, 1e-9);
    st.renderOffscreen(1);
    ASSERT_TRUE(view->waitForPicking());
    const auto pixel = [&](const glm::dvec3& world) {
        const render::ViewRect& r = view->viewRect();
        ScreenProjection p;
        p.origin = shift;
        p.viewProjection = view->camera().projection(double(r.width) / r.height) * view->camera().view(p.origin);
        p.width = r.width;
        p.height = r.height;
        glm::dvec2 px;
        EXPECT_TRUE(p.project(world, px));
        EXPECT_TRUE(px.x >= 0 && px.y >= 0 && px.x < r.width && px.y < r.height) << "inside the view";
        return px + glm::dvec2(r.x, r.y);
    };
    // Drawn where it was moved to (the model matrix), nothing left where it was.
    const ImageRgb8 img = st.renderOffscreen(1);
    const auto rgb = [&](const glm::dvec2& px) {
        const std::size_t k = 3 * (static_cast<std::size_t>(std::lround(px.y)) * img.width + static_cast<std::size_t>(std::lround(px.x)));
        return glm::ivec3(img.data[k], img.data[k + 1], img.data[k + 2]);
    };
    const glm::ivec3 background = rgb(pixel(shift + glm::dvec3(3.55, 1.0, 0.0)));  // same row: the background is a gradient
    EXPECT_EQ(rgb(pixel(shift + glm::dvec3(0.5, 1.0, 0.0))), background) << "the grid's old place is empty";
    EXPECT_NE(rgb(pixel(shift + glm::dvec3(5.5, 1.0, 0.5))), background) << "the grid is drawn at its new place";
    // The post is picked where it is shown (moved), and reported at its moved position.
    const glm::dvec2 post = pixel(shift + glm::dvec3(6.0, 1.0, 1.5));
    auto pick = view->pickAtWindow(post.x, post.y);
    ASSERT_TRUE(pick.has_value());
    EXPECT_EQ(pick->result.element, 441u);
    EXPECT_NEAR(pick->result.position.x, shift.x + 6.0, 1e-4);
    EXPECT_NEAR(pick->result.position.z, shift.z + 1.5, 1e-4);
    // Where the post was before the nudge there is nothing now.
    const glm::dvec2 old = pixel(shift + glm::dvec3(1.0, 1.0, 1.0));
    EXPECT_FALSE(view->pickAtWindow(old.x, old.y).has_value());
    // A rectangle over the moved grid's left half selects it.
    view->selectInWindow({pixel(shift + glm::dvec3(4.95, -0.05, 0.5)), pixel(shift + glm::dvec3(5.95, 2.05, 0.5))}, false, false, false);
    EXPECT_EQ(l.countWith(kPointSelected), 10u * 21u);  // x = 5.0 … 5.9
    // Crop boxes are in document coordinates too.
    ASSERT_TRUE(st.runLine("scan-crop min=700004.9,5299999.9,0 max=700005.05,5300010,100 mode=delete"));
    EXPECT_EQ(l.countWith(kPointDeleted), 21u);
    // Undo of the nudges brings the post back where it was.
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(st.runLine("undo"));  // crop, selection, two nudges
    EXPECT_FALSE(st.session().document().scans().all().front().hasTransform());
    st.renderOffscreen(1);
    pick = view->pickAtWindow(old.x, old.y);
    ASSERT_TRUE(pick.has_value());
    EXPECT_EQ(pick->result.element, 441u);
}
