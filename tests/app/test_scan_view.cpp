// The scan viewer inside the studio (hidden window under Xvfb): opening a cloud and a mesh,
// picking through the real view and camera, rectangle selection, hide/delete with undo/redo
// through the action registry, measurement on the picks.
#include "app/scan_view.h"
#include "app/studio.h"
#include "algo/scan_tools.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace fenestra;

namespace {

std::filesystem::path scanDir() {
    const auto d = std::filesystem::temp_directory_path() / "fenestra_scan_view_test";
    std::filesystem::create_directories(d);
    return d;
}

constexpr glm::dvec3 kShift{700000.0, 5300000.0, 20.0};

// 31 x 31 grid at z = 0 (10 cm), index iy * 31 + ix; point 961 is a post 1 m above the centre.
void writeInputs() {
    PointCloud c;
    c.origin = kShift;
    for (int iy = 0; iy <= 30; ++iy)
        for (int ix = 0; ix <= 30; ++ix) {
            c.positions.emplace_back(ix * 0.1f, iy * 0.1f, 0.0f);
            c.colors.emplace_back(200, 80, 40);
        }
    c.positions.emplace_back(1.5f, 1.5f, 1.0f);
    c.colors.emplace_back(255, 255, 255);
    writePointCloud((scanDir() / "grid.ply").string(), c);
    Mesh m;
    m.vertices = {{kShift.x + 5, kShift.y, kShift.z}, {kShift.x + 6, kShift.y, kShift.z}, {kShift.x + 6, kShift.y + 1, kShift.z}, {kShift.x + 5, kShift.y + 1, kShift.z}};
    m.faces = {{0, 1, 2, 3}};
    writeMesh((scanDir() / "plate.obj").string(), m);
}

glm::dvec2 windowPixel(ScanView& v, const glm::dvec3& world) {
    const render::ViewRect& r = v.viewRect();
    ScreenProjection p;
    p.origin = kShift;  // any origin works: matrices are rebuilt relative to it
    p.viewProjection = v.camera().projection(double(r.width) / r.height) * v.camera().view(p.origin);
    p.width = r.width;
    p.height = r.height;
    glm::dvec2 px;
    EXPECT_TRUE(p.project(world, px));
    return px + glm::dvec2(r.x, r.y);
}

}  // namespace

TEST(ScanView, PickSelectHideDeleteUndo) {
    writeInputs();
    StudioOptions o;
    o.stateDir = (scanDir() / "state").string();
    o.offerRecovery = false;
    o.enableAutosave = false;
    Studio st(o);
    st.initGraphics(900, 700, false);
    ASSERT_TRUE(st.openFile((scanDir() / "grid.ply").string()));
    ASSERT_TRUE(st.runLine("open-mesh " + (scanDir() / "plate.obj").string()));
    const ScanLayers& scans = st.session().document().scans();
    ASSERT_EQ(scans.size(), 2u);
    const ScanLayerId cloudId = scans.all()[0].id;
    EXPECT_EQ(scans.all()[0].pointCount(), 962u);

    auto* view = dynamic_cast<ScanView*>(st.view("Scan"));
    ASSERT_NE(view, nullptr);
    st.renderOffscreen(2);
    ASSERT_GT(view->viewRect().width, 0);
    // Top view over the grid.
    view->camera().presetTop(kShift + glm::dvec3(-0.5, -0.5, 0.0), kShift + glm::dvec3(3.5, 3.5, 1.0));
    const ImageRgb8 img = st.renderOffscreen(1);
    EXPECT_EQ(img.width, 900);
    EXPECT_EQ(view->drawnPoints(), 962u);
    ASSERT_TRUE(view->waitForPicking());

    // The post occludes the grid point under it: nearest wins.
    const glm::dvec2 post = windowPixel(*view, kShift + glm::dvec3(1.5, 1.5, 1.0));
    auto pick = view->pickAtWindow(post.x, post.y);
    ASSERT_TRUE(pick.has_value());
    EXPECT_EQ(pick->result.element, 961u);
    EXPECT_NEAR(pick->result.position.x, kShift.x + 1.5, 1e-5);
    EXPECT_NE(pick->description.find("point 961"), std::string::npos) << pick->description;
    const glm::dvec2 corner = windowPixel(*view, kShift + glm::dvec3(0.0, 0.0, 0.0));
    auto pick0 = view->pickAtWindow(corner.x, corner.y);
    ASSERT_TRUE(pick0.has_value());
    EXPECT_EQ(pick0->result.element, 0u);
    EXPECT_NEAR(measure(pick0->result.position, pick->result.position).distance, std::sqrt(1.5 * 1.5 * 2 + 1.0), 1e-5);
    EXPECT_NEAR(pick->result.position.z - lowestPointZ(scans.get(cloudId)), 1.0, 1e-6);

    // Rectangle over x, y in [0.95, 2.05]: 11 x 11 grid points plus the post.
    view->selectInWindow({windowPixel(*view, kShift + glm::dvec3(0.95, 0.95, 0.0)), windowPixel(*view, kShift + glm::dvec3(2.05, 2.05, 0.0))},
                         false, false, false);
    EXPECT_EQ(scans.get(cloudId).countWith(kPointSelected), 122u);
    ASSERT_TRUE(st.runLine("scan-hide-selected"));
    EXPECT_EQ(scans.get(cloudId).countWith(kPointHidden), 122u);
    st.renderOffscreen(1);
    EXPECT_EQ(view->drawnPoints(), 962u);  // drawn, but the shader drops hidden ones
    // The hidden post no longer blocks: the grid point below is picked.
    pick = view->pickAtWindow(post.x, post.y);
    EXPECT_TRUE(!pick || pick->result.element != 961u);

    ASSERT_TRUE(st.runLine("undo"));
    EXPECT_EQ(scans.get(cloudId).countWith(kPointHidden), 0u);
    EXPECT_EQ(scans.get(cloudId).countWith(kPointSelected), 122u);
    ASSERT_TRUE(st.runLine("scan-delete-selected"));
    EXPECT_EQ(scans.get(cloudId).countWith(kPointDeleted), 122u);
    ASSERT_TRUE(st.runLine("undo"));
    ASSERT_TRUE(st.runLine("redo"));
    EXPECT_EQ(scans.get(cloudId).countWith(kPointDeleted), 122u);
    // Show-all does not bring deleted points back; with nothing hidden it is refused (logged).
    EXPECT_FALSE(st.runLine("scan-show-all"));
    // Crop: keep a box, everything else visible is hidden.
    ASSERT_TRUE(st.runLine("scan-crop min=700000,5300000,19 max=700000.45,5300000.45,21"));
    std::size_t visible = 0;
    for (std::size_t i = 0; i < scans.get(cloudId).pointCount(); ++i) visible += scans.get(cloudId).pointVisible(i);
    EXPECT_EQ(visible, 25u);
    EXPECT_FALSE(st.runLine("open-scan " + (scanDir() / "missing.ply").string()));
    EXPECT_NE(st.logEntries().back().text.find("missing.ply"), std::string::npos);
}
