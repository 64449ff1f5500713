#include "app/city_view.h"

#include "algo/scan_tools.h"
#include "app/camera_input.h"
#include "app/city_tile.h"
#include "app/studio.h"
#include "model/error.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>

namespace fenestra {
namespace {

bool tileBounds(const CityTile& tile, glm::dvec3& lo, glm::dvec3& hi) {
    lo = glm::dvec3(1e300);
    hi = glm::dvec3(-1e300);
    for (const CityTileObject& o : tile.objects())
        for (std::uint32_t v = 0; v < o.mesh->vertices.size(); ++v) {
            lo = glm::min(lo, o.mesh->world(v));
            hi = glm::max(hi, o.mesh->world(v));
        }
    return lo.x <= hi.x;
}

}  // namespace

CityView::CityView(Studio& studio) : m_studio(studio) {
    m_settings.wireframe = true;
    m_settings.meshColor = {0.80f, 0.78f, 0.72f};
}

CityView::~CityView() = default;

void CityView::sync() {
    const CityTile& tile = m_studio.cityTile();
    if (tile.version() == m_tileVersion && m_picking) return;
    m_tileVersion = tile.version();
    // New ids restart at 1, so the renderer (buffers keyed by layer id) starts afresh too.
    m_renderer.reset();
    m_layers = ScanLayers();
    m_picking = std::make_unique<render::PickingScene>();
    m_framed = false;
    if (tile.empty()) return;
    m_origin = tile.objects().front().mesh->origin;
    m_picking->setOrigin(m_origin);
    for (std::size_t i = 0; i < tile.objects().size(); ++i) {
        const CityTileObject& o = tile.objects()[i];
        ScanLayer l;
        l.id = m_layers.allocateId();  // == i + 1
        l.name = o.id;
        l.mesh = o.mesh;
        m_layers.add(std::move(l));
        m_picking->addMesh(i + 1, o.mesh);
    }
    // Edges help on a few buildings; on a triangulated tile (3D BAG) they turn it black.
    std::size_t faces = 0;
    for (const CityTileObject& o : tile.objects()) faces += o.mesh->faces.size();
    m_settings.wireframe = faces < 5000;
    // A tile of a hundred LoD2 buildings builds in milliseconds: on the UI thread, so a click
    // right after opening already picks.
    m_picking->build();
}

std::optional<std::string> CityView::pickAtWindow(double x, double y) {
    sync();
    const CityTile& tile = m_studio.cityTile();
    if (tile.empty() || !m_picking || !m_picking->ready() || m_rect.width <= 0 || m_rect.height <= 0) return std::nullopt;
    if (x < m_rect.x || y < m_rect.y || x >= m_rect.x + m_rect.width || y >= m_rect.y + m_rect.height) return std::nullopt;
    float scale = 1.0f, sy = 1.0f;
    if (GLFWwindow* w = glfwGetCurrentContext()) glfwGetWindowContentScale(w, &scale, &sy);
    render::PickCamera cam;
    cam.viewProjection = m_camera.projection(double(m_rect.width) / m_rect.height) * m_camera.view(m_origin);
    cam.renderOrigin = m_origin;
    cam.width = m_rect.width;
    cam.height = m_rect.height;
    const render::PickResult r = m_picking->pickAt(cam, x - m_rect.x, y - m_rect.y, render::pickRadiusPixels(2.0, scale));
    if (!r.hit || r.owner == 0 || r.owner > tile.objects().size()) return std::nullopt;
    return tile.objects()[r.owner - 1].id;
}

std::optional<glm::dvec2> CityView::windowPixel(const glm::dvec3& world) const {
    if (m_rect.width <= 0 || m_rect.height <= 0) return std::nullopt;
    ScreenProjection p;
    p.origin = m_origin;
    p.viewProjection = m_camera.projection(double(m_rect.width) / m_rect.height) * m_camera.view(m_origin);
    p.width = m_rect.width;
    p.height = m_rect.height;
    glm::dvec2 px;
    if (!p.project(world, px)) return std::nullopt;
    return px + glm::dvec2(m_rect.x, m_rect.y);
}

void CityView::frame(bool top) {
    glm::dvec3 lo, hi;
    if (!tileBounds(m_studio.cityTile(), lo, hi)) return;
    if (top) {
        m_camera.presetTop(lo, hi);
    } else {
        m_camera.fit(lo, hi);
    }
    // fit() fills the vertical field of view; a view narrower than tall needs to step back.
    const double aspect = m_rect.height > 0 ? double(m_rect.width) / m_rect.height : 1.0;
    if (aspect > 0 && aspect < 1) m_camera.distance /= aspect;
    m_studio.requestRedraw();
}

void CityView::input(const ViewInput& in, const render::ViewRect& rect) {
    m_rect = rect;
    bool moved = false;
    if (in.pressed[0]) m_pressX = in.mouseX, m_pressY = in.mouseY;
    if (in.down[0] && (in.dx != 0 || in.dy != 0)) {
        m_camera.orbit(in.dx * 0.008, -in.dy * 0.008);
        moved = true;
    }
    if (in.released[0] && std::hypot(in.mouseX - m_pressX, in.mouseY - m_pressY) < 4.0) {
        ActionArgs a;
        a.positional = {pickAtWindow(in.mouseX, in.mouseY).value_or("none")};
        m_studio.runAction("city-select", a);
    }
    if (panAndZoom(m_camera, in, rect.height)) moved = true;
    if (!ImGui::GetIO().WantCaptureKeyboard && in.hovered && ImGui::IsKeyPressed(GLFW_KEY_F)) frame(false);
    if (moved) m_studio.requestRedraw();
}

void CityView::render(const render::ViewRect& rect, int) {
    m_rect = rect;
    sync();
    const CityTile& tile = m_studio.cityTile();
    if (tile.empty()) return;
    if (!m_renderer) m_renderer = std::make_unique<render::ScanRenderer>();
    if (!m_framed) {
        // Looking north-east and down at the tile, so front walls (facing -y) and roofs show.
        m_camera.yaw = 0.5;
        m_camera.pitch = -0.6;
        frame(false);
        m_framed = true;
    }
    m_renderer->sync(m_layers, m_settings);
    const double aspect = rect.height > 0 ? double(rect.width) / rect.height : 1.0;
    const glm::dmat4 view = m_camera.view(m_renderer->origin()), proj = m_camera.projection(aspect);
    // Two passes over the same buffers: every object but the picked one, then the picked one in
    // the highlight colour (visibility is the renderer's per-layer switch; nothing is re-uploaded).
    const auto selected = static_cast<ScanLayerId>(tile.selectedIndex() + 1);
    for (const ScanLayer& l : m_layers.all()) m_layers.edit(l.id).visible = l.id != selected;
    m_renderer->draw(m_layers, view, proj, m_settings);
    if (tile.selected()) {
        for (const ScanLayer& l : m_layers.all()) m_layers.edit(l.id).visible = l.id == selected;
        render::ScanDrawSettings hi = m_settings;
        hi.meshColor = {1.0f, 0.55f, 0.10f};
        m_renderer->draw(m_layers, view, proj, hi);
    }
}

void CityView::toolbar() {
    if (ImGui::Button("Top")) frame(true);
    ImGui::SameLine();
    if (ImGui::Button("Fit (F)")) frame(false);
    ImGui::SameLine();
    ImGui::Checkbox("Edges", &m_settings.wireframe);
}

void CityView::panel() {
    const CityTile& tile = m_studio.cityTile();
    if (tile.empty()) {
        ImGui::TextWrapped("No city model open. File › Open city model tile (or drop a .gml / .city.json / .jsonl file).");
        return;
    }
    ImGui::TextWrapped("%s", tile.path().c_str());
    ImGui::Text("%zu buildings and parts, CRS %s", tile.objects().size(), tile.model().crs.empty() ? "none" : tile.model().crs.c_str());
    ImGui::Separator();
    if (const CityTileObject* o = tile.selected()) {
        for (const std::string& line : tile.describe(*o)) ImGui::TextUnformatted(line.c_str());
        const Action* a = m_studio.actions().find("city-lidar");
        const std::string label = a ? a->label + " (" + a->shortcut + ")" : "Start LiDAR workflow";
        if (ImGui::Button(label.c_str())) m_studio.invoke("city-lidar");
        if (ImGui::IsItemHovered() && a) ImGui::SetTooltip("%s", a->help.c_str());
    } else {
        ImGui::TextWrapped("Click a building in the City view to pick it.");
    }
    ImGui::Separator();
    if (ImGui::BeginListBox("##objects", ImVec2(-1, 200))) {
        for (const CityTileObject& o : tile.objects()) {
            const std::string row = o.id + "  (" + o.type + ")";
            if (ImGui::Selectable(row.c_str(), tile.selected() && tile.selected()->id == o.id)) {
                ActionArgs args;
                args.positional = {o.id};
                m_studio.runAction("city-select", args);
            }
        }
        ImGui::EndListBox();
    }
}

void registerCityView(StudioExtensions& ext) {
    ext.views.push_back([](Studio& s) { return std::make_unique<CityView>(s); });
    ext.panels.push_back([](Studio& s) {
        return std::make_unique<FunctionPanel>("City", [&s] {
            if (auto* v = dynamic_cast<CityView*>(s.view("City"))) v->panel();
        });
    });
    // First among the openers: the scan viewer's would read a tile as one merged mesh.
    ext.openers.insert(ext.openers.begin(), StudioExtensions::FileOpener({[](const std::string& e) { return e == ".gml" || e == ".xml" || e == ".json" || e == ".jsonl"; },
                           [](Studio& s, const std::string& path) {
                               ActionArgs a;
                               a.positional = {path};
                               if (!s.runAction("city-open", a)) throw InvalidStateError("not opened as a city model (see the log)");
                           }}));
}

}  // namespace fenestra
