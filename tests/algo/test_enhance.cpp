// The end-to-end enhancement (issue 6): rectification of the coarse model onto the walls, the
// enhance pipeline on a synthetic scan with known windows (right template, closed sculpted mesh with
// less volume than the coarse one), and the document actions template-load / template-assign /
// fit-templates / sculpt / enhance as single undo steps with clear errors.

#include "algo/algo_actions.h"
#include "algo/lidar/enhance_pipeline.h"
#include "algo/synth/building_spec.h"
#include "algo/synth/ground_truth.h"
#include "algo/template_actions.h"
#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "io/scan_layer_io.h"
#include "model/actions/action_progress.h"
#include "model/actions/action_registry.h"
#include "model/error.h"
#include "model/project_file.h"

#include "common/temp_dir.h"
#include "scenes/lidar_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace fenestra;
using namespace fenestra::lidar;
using fenestra::test::TempDir;

namespace {

using scenes::gridBuilding;

const synth::SynthOutput& scan() {
    static const synth::SynthOutput out = [] {
        synth::SynthSettings s;
        s.scan.targetPoints = 100000;
        s.scan.sigma = 0.01;
        s.scan.seed = 3;
        s.occluders = synth::OccluderPreset::None;
        return synth::synthesize(gridBuilding(), s);
    }();
    return out;
}

const FaceCode kRecess{SculptOp::Difference, 0.25, 0.0, SculptDirection::Into};

std::vector<CodedPlanarMesh> templates() {
    return {rectangleTemplate("small", 0.9, 1.1, {kRecess}), rectangleTemplate("window", 1.4, 1.8, {kRecess}),
            rectangleTemplate("wide", 2.4, 1.8, {kRecess})};
}

void installIo() { installTemplateFileIo({[](const std::string& p) { return readCodedMesh(p); }, writeDetailedModel}); }

// A session holding the synthetic scan and its coarse model as layers. With `dir`, the layers are
// also written there and name their files, as layers the studio opened do (a project can only
// refer to a layer by its file: saveProject refuses layers that have none).
Session scanSession(const std::string& dir = "") {
    Session s;
    ScanLayer cloud;
    cloud.id = s.document().scans().allocateId();
    cloud.name = "grid_scan.ply";
    cloud.cloud = std::make_shared<const PointCloud>(scan().scan.cloud);
    ScanLayer mesh;
    mesh.id = s.document().scans().allocateId();
    mesh.name = "grid_coarse.obj";
    mesh.mesh = std::make_shared<const Mesh>(scan().coarse);
    if (!dir.empty()) {
        cloud.sourcePath = dir + "/" + cloud.name;
        mesh.sourcePath = dir + "/" + mesh.name;
        writePointCloud(cloud.sourcePath, *cloud.cloud);
        writeMesh(mesh.sourcePath, *mesh.mesh);
    }
    s.document().scans().add(std::move(cloud));
    s.document().scans().add(std::move(mesh));
    return s;
}

ActionArgs args(const std::string& baseDir, std::vector<std::string> positional, std::map<std::string, std::string> named) {
    ActionArgs a;
    a.positional = std::move(positional);
    a.named = std::move(named);
    a.baseDir = baseDir;
    return a;
}

}  // namespace

TEST(EnhanceRectify, MovesTheMatchingFaceOntoTheWallPlane) {
    Mesh box = scan().coarse;  // front face at y = 0 (building frame), normal −y
    WallFrame2D fr;
    fr.origin = {0.0, -0.3, 0.0};  // the wall 0.3 m in front of the model's face
    fr.u = {1, 0, 0};
    fr.v = {0, 0, 1};
    fr.normal = {0, -1, 0};
    fr.width = 24.0;
    fr.height = 16.0;
    std::vector<int> faces;
    const Mesh r = rectifyToWalls(box, {fr}, &faces);
    ASSERT_EQ(faces.size(), 1u);
    for (std::uint32_t v : r.faces[static_cast<std::size_t>(faces[0])]) EXPECT_NEAR(r.vertices[v].y, -0.3, 1e-12);
    const double before = sculpt::meshVolume(box), after = sculpt::meshVolume(r);
    EXPECT_NEAR(after - before, 0.3 * 24.0 * 16.0, 1e-6) << "the face was pushed out by 0.3 m";
    WallFrame2D nowhere = fr;
    nowhere.normal = {0, 0, 1};  // horizontal: no vertical face along it
    nowhere.u = {1, 0, 0};
    nowhere.v = {0, -1, 0};
    EXPECT_THROW(rectifyToWalls(box, {nowhere}), InvalidArgumentError);
}

TEST(EnhancePipeline, SyntheticWallGetsTheTrueTemplateAndAClosedMesh) {
    const auto& sc = scan();
    EnhanceParams p;
    std::vector<std::string> stages;
    const auto ts = templates();
    const EnhanceResult r = runEnhance(sc.scan.cloud, sc.coarse, ts, p, [&](const std::string& s) { stages.push_back(s); });
    EXPECT_EQ(stages, (std::vector<std::string>{"map", "split", "fit", "sculpt", "check", "done"}));
    ASSERT_EQ(r.placements.size(), 1u);
    int right = 0;
    for (const WallPlacement& w : r.placements[0]) right += w.templateName == "window";
    const int n = static_cast<int>(r.placements[0].size());
    std::printf("[ enhance  ] %d of %d placements chose the true template; %zu boxes, %s; map %.2f s split %.2f s fit %.2f s sculpt %.2f s\n",
                right, n, r.sculpted.stats.boxCount, r.check.summary().c_str(), r.seconds.at("map"), r.seconds.at("split"), r.seconds.at("fit"),
                r.seconds.at("sculpt"));
    EXPECT_GE(n, 28) << "30 windows on the front wall";
    // The fitting's own accuracy (>= 98 % against scaled variants) is tested in test_template_fitting;
    // here a decoy 1 m wider than the truth must not win more than one window in ten.
    EXPECT_GE(right, static_cast<int>(0.9 * n));
    EXPECT_TRUE(r.check.ok()) << r.check.summary();
    // Every recess removes 1.4 × 1.8 × 0.25 m³ (the boxes do not overlap and lie inside the wall).
    const double coarse = sculpt::meshVolume(r.split.mapping.rectified);
    double removed = 0;
    for (const WallPlacement& w : r.placements[0]) {
        const auto& t = ts[static_cast<std::size_t>(w.placement.templateIndex)];
        removed += t.bounds().width() * t.bounds().height() * 0.25;
    }
    EXPECT_NEAR(coarse - r.check.volume, removed, 1e-6 * coarse);
    const nlohmann::json j = enhanceToJson(r, sc.scan.cloud, ts);
    for (const char* k : {"map", "split", "fit", "sculpt", "total"}) EXPECT_TRUE(j["stages"].contains(k)) << k;
    EXPECT_EQ(j["walls"][0]["placements"].size(), r.placements[0].size());
    EXPECT_TRUE(j["mesh"]["ok"].get<bool>());
    // Every placement is one Window back of its template's area (the windows start 0.7 m above the
    // floor: none is taken for a door), the coarse box's walls, roof and ground keep their labels.
    EXPECT_EQ(j["semantics"]["windows"].get<int>(), n);
    EXPECT_EQ(j["semantics"]["doors"].get<int>(), 0);
    double windowArea = 0;
    for (const WallPlacement& w : r.placements[0]) {
        const auto& t = ts[static_cast<std::size_t>(w.placement.templateIndex)];
        windowArea += t.bounds().width() * t.bounds().height();
    }
    EXPECT_NEAR(j["semantics"]["area"]["Window"].get<double>(), windowArea, 1e-6);
    EXPECT_NEAR(j["semantics"]["area"]["RoofSurface"].get<double>(), 24.0 * 12.0, 1.0);  // the rectified footprint
    EXPECT_THROW(runEnhance(sc.scan.cloud, sc.coarse, {}, p), InvalidArgumentError);
}

TEST(TemplateActions, FitAssignSculptAreUndoableStepsOnTheDocument) {
    installIo();
    TempDir dir;
    for (const auto& t : templates()) writeCodedMesh(dir.file(t.name + ".offc"), t);
    const ActionRegistry reg = makeStandardActions();
    Session s = scanSession();
    s.setProjectPath(dir.file("p.fenestra"));
    reg.run(s, "facade-split", args(dir.path().string(), {}, {}));
    reg.run(s, "template-load", args(dir.path().string(), {"window.offc"}, {}));
    reg.run(s, "template-load", args(dir.path().string(), {"small.offc"}, {}));
    EXPECT_THROW(reg.run(s, "template-load", args(dir.path().string(), {"window.offc"}, {})), InvalidArgumentError) << "name taken";
    EXPECT_THROW(reg.run(s, "template-load", args(dir.path().string(), {"missing.offc"}, {})), IoError);
    const std::size_t steps = s.undoStack().size();
    const std::string before = canonicalDump(s.document());

    reg.run(s, "fit-templates", args(dir.path().string(), {}, {}));
    EXPECT_EQ(s.undoStack().size(), steps + 1) << "fit-templates is one undo step";
    const auto used = s.document().shapesUsingTemplate("window");
    std::printf("[ enhance  ] fit-templates placed 'window' on %zu tiles, 'small' on %zu\n", used.size(), s.document().shapesUsingTemplate("small").size());
    EXPECT_GE(used.size(), 28u);
    EXPECT_LE(s.document().shapesUsingTemplate("small").size(), 1u);

    reg.run(s, "sculpt", args(dir.path().string(), {}, {{"out", "detailed.obj"}}));
    const Mesh out = readMesh(dir.file("detailed.obj"));
    const sculpt::MeshCheck mc = sculpt::checkMesh(out);
    EXPECT_TRUE(mc.ok()) << mc.summary();
    // Each placement sculpts its template's recess (hole area × 0.25 m, boxes inside the wall and apart):
    // the volume is the rectified model's less exactly that deficit (a mesh without any recess misses
    // it by 100 %; before, the bound allowed 19.2 m³ of slack against an effect of 18.9 m³).
    const std::size_t small = s.document().shapesUsingTemplate("small").size();
    const double deficit = (static_cast<double>(used.size()) * 1.4 * 1.8 + static_cast<double>(small) * 0.9 * 1.1) * 0.25;
    const double rectified = sculpt::meshVolume(sculptInputFromDocument(s.document(), scan().coarse).rectified);
    std::printf("[ enhance  ] sculpt removed %.3f m³, analytic deficit %.3f m³\n", rectified - mc.volume, deficit);
    ASSERT_GT(deficit, 10.0);
    EXPECT_NEAR(rectified - mc.volume, deficit, 0.05 * deficit) << "recesses removed the analytic volume";
    EXPECT_EQ(s.undoStack().size(), steps + 1) << "sculpt does not change the document";

    // A template pushed off the wall is named by its tile.
    const std::string tile = s.document().pathOf(used.front());
    reg.run(s, "template-assign", args(dir.path().string(), {tile}, {{"template", "window"}, {"offset", "-5000,0"}}));
    try {
        reg.run(s, "sculpt", args(dir.path().string(), {}, {{"out", "bad.obj"}}));
        ADD_FAILURE() << "a template outside the wall must be refused";
    } catch (const InvalidArgumentError& e) {
        EXPECT_NE(std::string(e.what()).find("tile " + tile), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.obj")));
    s.undoStack().undo();  // the bad assignment
    s.undoStack().undo();  // the fitting
    EXPECT_EQ(canonicalDump(s.document()), before);
    EXPECT_THROW(reg.run(s, "template-remove", args(dir.path().string(), {"nope"}, {})), InvalidArgumentError);
}

// The studio's sculpt writes what the CLI's enhance writes: by extension, a semantic LoD3 city model.
// On its own the model is one building (its LoD2 the coarse model); when the coarse model is a
// building of a city tile ("TILE#ID", as the City view's Ctrl+L makes it), the whole tile comes back
// with that building's LoD3 added and the other buildings, attributes and CRS as they were.
TEST(TemplateActions, SculptWritesASemanticCityModelAndKeepsTheTileItCameFrom) {
    installIo();
    TempDir dir;
    for (const auto& t : templates()) writeCodedMesh(dir.file(t.name + ".offc"), t);
    const ActionRegistry reg = makeStandardActions();

    CityModel tile;
    tile.crs = "https://www.opengis.net/def/crs/EPSG/0/7415";
    CityObject grid;
    grid.id = "GRID";
    grid.attributes = {{"storeys", 5}};
    CityGeometry lod2;
    lod2.type = "Solid";
    lod2.lod = "2";
    lod2.mesh = scan().coarse;
    grid.geometries.push_back(lod2);
    CityObject other = grid;
    other.id = "OTHER";
    other.attributes = {{"name", "the neighbour"}};
    for (auto& v : other.geometries[0].mesh.vertices) v.x += 60.0;
    tile.objects = {grid, other};
    const std::string tilePath = dir.file("tile.city.json");
    writeCityModel(tile, tilePath);

    for (const bool fromTile : {false, true}) {
        Session s = scanSession(dir.path().string());
        if (fromTile) {  // the mesh layer is building GRID of the tile, read as the studio reads it
            for (const ScanLayer& l : s.document().scans().all())
                if (l.mesh) {
                    ScanLayer& edit = s.document().scans().edit(l.id);
                    edit.sourcePath = cityBuildingSource(tilePath, "GRID");
                    edit.mesh = std::make_shared<const Mesh>(readMeshLayerFile(edit.sourcePath));
                    break;
                }
        }
        reg.run(s, "facade-split", args(dir.path().string(), {}, {}));
        reg.run(s, "template-load", args(dir.path().string(), {"window.offc"}, {}));
        reg.run(s, "fit-templates", args(dir.path().string(), {}, {}));
        const std::size_t placed = s.document().shapesUsingTemplate("window").size();
        ASSERT_GE(placed, 28u);
        const std::string out = fromTile ? "tile_lod3.city.json" : "detailed.city.json";
        reg.run(s, "sculpt", args(dir.path().string(), {}, {{"out", out}}));

        const CityModel m = readCityModel(dir.file(out));
        const std::string id = fromTile ? "GRID" : "detailed";
        ASSERT_NE(m.find(id), nullptr) << out;
        EXPECT_EQ(m.buildingIds().size(), fromTile ? 2u : 1u) << out;
        const CityObject& b = *m.find(id);
        const CityGeometry* lod3 = b.geometryAt(3.0);
        ASSERT_NE(lod3, nullptr) << out;
        EXPECT_NE(b.geometryAt(2.0), nullptr) << out << ": the LoD2 is kept";
        std::size_t windows = 0;
        for (const SemanticSurface& sf : lod3->surfaces) windows += sf.type == "Window";
        EXPECT_EQ(windows, placed) << out << ": one Window surface per placed window template";
        if (fromTile) {
            EXPECT_EQ(b.attributes, grid.attributes);
            ASSERT_NE(m.find("OTHER"), nullptr);
            EXPECT_EQ(m.find("OTHER")->attributes, other.attributes);
            EXPECT_EQ(m.find("OTHER")->geometryAt(3.0), nullptr) << "the neighbour was not sculpted";
            EXPECT_EQ(crsEpsgCode(m.crs), 7415);
        }
    }
}

TEST(TemplateActions, EnhanceIsOneStepAndSavesASelfContainedProject) {
    installIo();
    TempDir dir;
    for (const auto& t : templates()) writeCodedMesh(dir.file(t.name + ".offc"), t);
    const ActionRegistry reg = makeStandardActions();
    Session s = scanSession(dir.path().string());
    s.setProjectPath(dir.file("e.fenestra"));
    const std::string empty = canonicalDump(s.document());
    reg.run(s, "enhance", args(dir.path().string(), {}, {{"out", "e.ply"}, {"templates", "window.offc,wide.offc"}}));
    EXPECT_EQ(s.undoStack().size(), 1u);
    EXPECT_EQ(s.document().templates().size(), 2u);
    EXPECT_GE(s.document().shapesUsingTemplate("window").size() + s.document().shapesUsingTemplate("wide").size(), 28u);
    EXPECT_GE(s.document().shapesUsingTemplate("window").size(), 25u);
    EXPECT_TRUE(sculpt::checkMesh(readMesh(dir.file("e.ply"))).ok());
    saveProject(s.document(), dir.file("e.fenestra"));
    const auto loaded = loadProject(dir.file("e.fenestra"));
    EXPECT_EQ(loaded->templates().size(), 2u);
    EXPECT_EQ(canonicalDump(*loaded), canonicalDump(s.document()));
    s.undoStack().undo();
    EXPECT_EQ(canonicalDump(s.document()), empty);
    // A template file that does not parse: nothing changes, the message names file, line and column.
    std::ofstream(dir.file("broken.offc")) << "OFFC\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 {-(0.5/0)x}\n";
    try {
        reg.run(s, "enhance", args(dir.path().string(), {}, {{"out", "f.obj"}, {"templates", "broken.offc"}}));
        ADD_FAILURE() << "a broken template must be refused";
    } catch (const ParseError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("broken.offc"), std::string::npos) << m;
        EXPECT_NE(m.find("line 7"), std::string::npos) << m;
        EXPECT_NE(m.find("column"), std::string::npos) << m;
    }
    EXPECT_EQ(canonicalDump(s.document()), empty);
}

// The studio's progress bar and Cancel ride on ScopedActionProgress: enhance reports its stages in
// order, and a listener that throws (Cancel) stops it between stages with the document unchanged.
TEST(TemplateActions, EnhanceReportsStagesAndStopsWhenTheListenerThrows) {
    installIo();
    TempDir dir;
    for (const auto& t : templates()) writeCodedMesh(dir.file(t.name + ".offc"), t);
    const ActionRegistry reg = makeStandardActions();
    Session s = scanSession();
    s.setProjectPath(dir.file("p.fenestra"));
    const std::string empty = canonicalDump(s.document());
    std::vector<std::pair<double, std::string>> seen;
    ActionArgs a = args(dir.path().string(), {}, {{"out", "p.obj"}, {"templates", "window.offc"}});
    {
        const ScopedActionProgress listen([&](double f, const std::string& stage) { seen.emplace_back(f, stage); });
        reg.run(s, "enhance", a);
    }
    ASSERT_GE(seen.size(), 4u);
    for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i].first, seen[i - 1].first) << seen[i].second;
    EXPECT_EQ(seen.back().first, 1.0);
    s.undoStack().undo();
    ASSERT_EQ(canonicalDump(s.document()), empty);

    struct Cancelled {};
    a.named["out"] = "q.obj";
    const std::size_t steps = s.undoStack().size();
    {
        const ScopedActionProgress listen([](double f, const std::string&) {
            if (f >= 0.8) throw Cancelled{};  // cancel just before sculpting
        });
        EXPECT_THROW(reg.run(s, "enhance", a), Cancelled);
    }
    reportActionProgress(0.5, "nobody listens");  // the listener is gone: a no-op
    EXPECT_EQ(canonicalDump(s.document()), empty);
    EXPECT_EQ(s.undoStack().size(), steps);
    EXPECT_FALSE(std::filesystem::exists(dir.file("q.obj")));
}
