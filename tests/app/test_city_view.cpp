// The studio shows a city model tile (issue 13): a synthetic CityJSON tile of two buildings (one
// with a BuildingPart) opened like File › Open / drop / `fenestra FILE`; clicks in the City view
// pick through Embree and name the right object; the panel's lines carry its id, type, attributes
// and surface counts; Ctrl+L makes the picked building the coarse model of the LiDAR workflow (the
// only mesh layer), one undo step, and a saved project reopens it. One test drives the real window
// with xdotool.
#include "app/city_view.h"
#include "app/studio.h"
#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io/scan_layer_io.h"
#include "model/atomic_file.h"
#include "model/project_file.h"

#include "common/city_test_model.h"
#include "common/studio_window.h"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

using namespace fenestra;
namespace fs = std::filesystem;

namespace {

fs::path cityDir() {
    const auto d = fs::temp_directory_path() / "fenestra_city_view_test";
    fs::create_directories(d);
    return d;
}

constexpr glm::dvec3 kO{690000.0, 5336000.0, 100.0};

// WEST: 10 x 8 x 6 m at x 0..10. EAST: 10 x 8 x 9 m at x 20..30, its part EAST_annex 4 x 4 x 3 m at
// x 30..34 (touching it). Nothing between x 10 and 20.
std::string writeTile() {
    using fenestra::test::lod2Box;
    using fenestra::test::solidOf;
    CityModel m;
    m.crs = "EPSG:25832";
    CityObject w;
    w.id = "WEST";
    w.type = "Building";
    w.attributes = {{"measuredHeight", 6.0}, {"function", "residential"}};
    w.geometries.push_back(solidOf(lod2Box(kO, 10, 8, 6), "2"));
    CityObject e;
    e.id = "EAST";
    e.type = "Building";
    e.attributes = {{"measuredHeight", 9.0}, {"storeysAboveGround", 3}, {"name", "Eckhaus"}};
    e.children = {"EAST_annex"};
    e.geometries.push_back(solidOf(lod2Box(kO + glm::dvec3(20, 0, 0), 10, 8, 9), "2"));
    CityObject a;
    a.id = "EAST_annex";
    a.type = "BuildingPart";
    a.parents = {"EAST"};
    a.attributes = {{"function", "garage"}};
    a.geometries.push_back(solidOf(lod2Box(kO + glm::dvec3(30, 0, 0), 4, 4, 3), "2"));
    m.objects = {w, e, a};
    const std::string path = (cityDir() / "tile.city.json").string();
    writeCityModel(m, path);
    return path;
}

StudioOptions quietOptions() {
    StudioOptions o;
    o.stateDir = (cityDir() / "state").string();
    o.offerRecovery = false;
    o.enableAutosave = false;
    return o;
}

glm::dvec2 windowPixel(const CityView& v, const glm::dvec3& world) {
    const auto px = v.windowPixel(world);
    EXPECT_TRUE(px.has_value());
    return px.value_or(glm::dvec2(-1.0));
}

// A click (press, then release at the same place) fed to the view as the studio feeds it.
void click(CityView& v, const glm::dvec2& at) {
    ViewInput in;
    in.mouseX = at.x, in.mouseY = at.y, in.hovered = true;
    in.pressed[0] = in.down[0] = true;
    v.input(in, v.viewRect());
    ViewInput up = in;
    up.pressed[0] = up.down[0] = false;
    up.released[0] = true;
    v.input(up, v.viewRect());
}

bool hasLine(const std::vector<std::string>& lines, const std::string& want) {
    return std::find(lines.begin(), lines.end(), want) != lines.end();
}

std::string joined(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
}

// Sorted world vertices (cm) of a mesh: two meshes of the same building compare equal.
std::vector<std::array<long long, 3>> vertexSet(const Mesh& m) {
    std::vector<std::array<long long, 3>> v;
    for (std::uint32_t i = 0; i < m.vertices.size(); ++i) {
        const glm::dvec3 w = m.world(i);
        v.push_back({std::llround(w.x * 100), std::llround(w.y * 100), std::llround(w.z * 100)});
    }
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
}

}  // namespace

TEST(CityView, PickShowsAttributesAndCtrlLStartsTheLidarWorkflowOnThatBuilding) {
    const std::string tilePath = writeTile();
    // A mesh the user had open before: the workflow's coarse model until a building replaces it.
    Mesh plate;
    plate.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    plate.faces = {{0, 1, 2, 3}};
    writeMesh((cityDir() / "plate.obj").string(), plate);

    Studio st(quietOptions());
    st.initGraphics(1000, 700, false);
    ASSERT_TRUE(st.runLine("open-mesh " + (cityDir() / "plate.obj").string()));
    ASSERT_TRUE(st.openFile(tilePath));  // File › Open, drop and `fenestra FILE` go through here
    const CityTile& tile = st.cityTile();
    ASSERT_EQ(tile.objects().size(), 3u);
    EXPECT_EQ(st.session().document().scans().size(), 1u);  // opening a tile edits no document

    auto* view = dynamic_cast<CityView*>(st.view("City"));
    ASSERT_NE(view, nullptr);
    EXPECT_EQ(st.views()[static_cast<std::size_t>(st.secondaryView())].get(), view);  // shown on opening
    st.renderOffscreen(2);
    ASSERT_GT(view->viewRect().width, 0);
    view->frame(true);  // the Top button: straight down, the whole tile inside the view
    ImageRgb8 img = st.renderOffscreen(1);

    // EAST's roof centre (25, 4, 9): picked, highlighted, described.
    const glm::dvec2 east = windowPixel(*view, kO + glm::dvec3(25, 4, 9));
    const glm::dvec2 west = windowPixel(*view, kO + glm::dvec3(5, 4, 6));
    const render::ViewRect& r = view->viewRect();
    for (const glm::dvec2& p : {east, west}) {
        EXPECT_GE(p.x, r.x);
        EXPECT_LT(p.x, r.x + r.width);
        EXPECT_GE(p.y, r.y);
        EXPECT_LT(p.y, r.y + r.height);
    }
    EXPECT_EQ(view->pickAtWindow(east.x, east.y).value_or("-"), "EAST");
    click(*view, east);
    ASSERT_NE(tile.selected(), nullptr);
    EXPECT_EQ(tile.selected()->id, "EAST");
    const std::vector<std::string> lines = tile.describe(*tile.selected());
    EXPECT_TRUE(hasLine(lines, "id EAST")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "type Building, LoD 2")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "parts EAST_annex")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "measuredHeight = 9.0")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "storeysAboveGround = 3")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "name = Eckhaus")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "WallSurface: 4")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "RoofSurface: 1")) << joined(lines);
    EXPECT_TRUE(hasLine(lines, "GroundSurface: 1")) << joined(lines);
    // The picked building is drawn in the highlight colour (orange), the other one in grey.
    img = st.renderOffscreen(1);
    const std::uint8_t* pe = img.at(int(east.x), int(east.y));
    const std::uint8_t* pw = img.at(int(west.x), int(west.y));
    EXPECT_GT(pe[0], pe[2] + 60) << int(pe[0]) << "," << int(pe[1]) << "," << int(pe[2]);
    EXPECT_LT(std::abs(int(pw[0]) - int(pw[2])), 50) << int(pw[0]) << "," << int(pw[1]) << "," << int(pw[2]);

    // The annex is an object of its own: a BuildingPart of EAST.
    click(*view, windowPixel(*view, kO + glm::dvec3(32, 2, 3)));
    ASSERT_NE(tile.selected(), nullptr);
    EXPECT_EQ(tile.selected()->id, "EAST_annex");
    const auto annex = tile.describe(*tile.selected());
    EXPECT_TRUE(hasLine(annex, "type BuildingPart, LoD 2")) << joined(annex);
    EXPECT_TRUE(hasLine(annex, "part of EAST")) << joined(annex);
    EXPECT_TRUE(hasLine(annex, "function = garage")) << joined(annex);
    // Between the buildings there is nothing: the click clears the pick.
    click(*view, windowPixel(*view, kO + glm::dvec3(15, 4, 0)));
    EXPECT_EQ(tile.selected(), nullptr);
    click(*view, west);
    ASSERT_NE(tile.selected(), nullptr);
    EXPECT_EQ(tile.selected()->id, "WEST");
    EXPECT_TRUE(hasLine(tile.describe(*tile.selected()), "function = residential"));

    // Pick the annex and press Ctrl+L (the key goes through the studio's shortcut dispatch): the
    // coarse model becomes EAST, annex included, exactly what `enhance --mesh tile --building EAST` reads.
    click(*view, windowPixel(*view, kO + glm::dvec3(32, 2, 3)));
    const std::size_t stepsBefore = st.session().undoStack().appliedCount();
    studioKeyQueue().push_back({GLFW_KEY_L, GLFW_MOD_CONTROL});
    st.renderOffscreen(1);
    const ScanLayers& scans = st.session().document().scans();
    ASSERT_EQ(scans.size(), 1u);
    const ScanLayer& coarse = scans.all().front();
    ASSERT_TRUE(coarse.isMesh());
    EXPECT_EQ(coarse.name, "EAST");
    EXPECT_EQ(coarse.sourcePath, tilePath + "#EAST");
    EXPECT_EQ(st.session().undoStack().appliedCount(), stepsBefore + 1);
    const Mesh expected = cityBuildingMesh(readCityModel(tilePath), "EAST");
    EXPECT_EQ(vertexSet(*coarse.mesh), vertexSet(expected));
    EXPECT_EQ(coarse.mesh->faces.size(), expected.faces.size());
    glm::dvec3 lo(1e300), hi(-1e300);
    for (std::uint32_t v = 0; v < coarse.mesh->vertices.size(); ++v) lo = glm::min(lo, coarse.mesh->world(v)), hi = glm::max(hi, coarse.mesh->world(v));
    EXPECT_NEAR(lo.x - kO.x, 20.0, 1e-6);
    EXPECT_NEAR(hi.x - kO.x, 34.0, 1e-6);  // the annex is part of the building's coarse model
    EXPECT_NEAR(hi.z - kO.z, 9.0, 1e-6);
    EXPECT_EQ(std::count(coarse.mesh->faceLabels.begin(), coarse.mesh->faceLabels.end(), "RoofSurface"), 2);

    // One undo step: the plate comes back; redo makes EAST the coarse model again.
    ASSERT_TRUE(st.runLine("undo"));
    ASSERT_EQ(scans.size(), 1u);
    EXPECT_EQ(scans.all().front().name, "plate.obj");
    ASSERT_TRUE(st.runLine("redo"));
    EXPECT_EQ(scans.all().front().name, "EAST");

    // A saved project names the building by TILE#ID and reopens it as the same mesh.
    const std::string proj = (cityDir() / "city.fenestra").string();
    ASSERT_TRUE(st.runLine("save " + proj));
    auto doc = loadProject(proj);
    EXPECT_TRUE(resolveScanLayers(*doc).empty());
    ASSERT_EQ(doc->scans().size(), 1u);
    EXPECT_EQ(vertexSet(*doc->scans().all().front().mesh), vertexSet(expected));

    // Bad input: an unknown id, and a file that is not a city model, are refused with a message.
    EXPECT_FALSE(st.runLine("city-select NOPE"));
    EXPECT_NE(st.logEntries().back().text.find("NOPE"), std::string::npos) << st.logEntries().back().text;
    writeFileAtomically((cityDir() / "not_city.json").string(), "{\"hello\": 1}\n");
    EXPECT_FALSE(st.openFile((cityDir() / "not_city.json").string()));
    EXPECT_EQ(st.cityTile().objects().size(), 3u);  // the open tile stays
}

// The real window and real X events: `fenestra tile.city.json`, a click on EAST in the City view,
// Ctrl+L, Ctrl+S; the saved project's coarse model is EAST.
TEST(CityView, RealWindowXdotoolPickAndCtrlL) {
    if (std::system("command -v xdotool >/dev/null 2>&1") != 0) GTEST_SKIP() << "xdotool not installed";
    const std::string tilePath = writeTile();
    const int W = 1000, H = 700;
    // Where EAST lands: the same studio, same size and file, rendered hidden (the view frames the
    // tile the same way on its first frame).
    glm::dvec2 east;
    {
        Studio probe(quietOptions());
        probe.initGraphics(W, H, false);
        ASSERT_TRUE(probe.openFile(tilePath));
        probe.renderOffscreen(2);
        auto* v = dynamic_cast<CityView*>(probe.view("City"));
        ASSERT_NE(v, nullptr);
        east = windowPixel(*v, kO + glm::dvec3(25, 4, 9));
        const render::ViewRect& r = v->viewRect();
        ASSERT_TRUE(east.x > r.x && east.x < r.x + r.width && east.y > r.y && east.y < r.y + r.height) << east.x << "," << east.y;
        ASSERT_EQ(v->pickAtWindow(east.x, east.y).value_or("-"), "EAST");
    }
    const fs::path proj = cityDir() / "xdotool_city.fenestra";
    fs::remove(proj);
    const fs::path logPath = cityDir() / "xdotool_city.log";
    const std::string pid = fenestra::test::launchStudioWindow(FENESTRA_STUDIO, cityDir(),
                                                               "'" + tilePath + "' --size 1000x700 --no-recovery --state-dir '" + (cityDir() / "xstate").string() +
                                                                   "' --save-path '" + proj.string() + "' --verbose",
                                                               logPath);
    ASSERT_FALSE(pid.empty()) << "the studio window did not come up";
    auto sh = [](const std::string& c) { return std::system(c.c_str()); };
    const std::string wid = "$(xdotool search --onlyvisible --name Fenestra | head -1)";
    auto waitForLog = [&](const std::string& needle) {
        for (int i = 0; i < 150; ++i) {
            if (fs::exists(logPath) && readFile(logPath.string()).find(needle) != std::string::npos) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        return false;
    };
    auto step = [&](const std::string& c) {
        EXPECT_EQ(sh("xdotool " + c), 0) << c;
        std::this_thread::sleep_for(std::chrono::milliseconds(400));
    };
    step("mousemove --window " + wid + " " + std::to_string(int(east.x)) + " " + std::to_string(int(east.y)));
    step("click 1");
    ASSERT_TRUE(waitForLog("ran city-select EAST")) << readFile(logPath.string());
    step("key ctrl+l");
    ASSERT_TRUE(waitForLog("ran city-lidar")) << readFile(logPath.string());
    step("key ctrl+s");
    for (int i = 0; i < 30 && !fs::exists(proj); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    step("key ctrl+q");
    sh(std::string("sleep 1; kill ") + pid + " 2>/dev/null");
    ASSERT_TRUE(fs::exists(proj)) << readFile(logPath.string());
    auto doc = loadProject(proj.string());
    ASSERT_EQ(doc->scans().pending().size(), 1u);
    EXPECT_EQ(doc->scans().pending().front().sourcePath, tilePath + "#EAST");
    EXPECT_TRUE(doc->scans().pending().front().mesh);
}
