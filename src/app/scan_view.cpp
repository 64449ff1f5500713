#include "app/scan_view.h"

#include "algo/scan_tools.h"
#include "app/camera_input.h"
#include "app/scan_actions.h"
#include "app/studio.h"
#include "model/commands/point_commands.h"
#include "model/error.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace fenestra {

namespace {

double nowSeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr double kRestDelay = 0.25;  // seconds without camera motion before drawing at rest density

bool layersBounds(const Document& doc, glm::dvec3& lo, glm::dvec3& hi, bool selectedOnly) {
    lo = glm::dvec3(1e300);
    hi = glm::dvec3(-1e300);
    bool any = false;
    for (const ScanLayer& l : doc.scans().all()) {
        if (l.cloud) {
            const std::size_t step = selectedOnly ? 1 : std::max<std::size_t>(1, l.pointCount() / 200000);
            for (std::size_t i = 0; i < l.pointCount(); i += step) {
                if (!l.pointVisible(i) || (selectedOnly && !(l.state(i) & kPointSelected))) continue;
                const glm::dvec3 p = l.transformedWorld(i);
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
                any = true;
            }
        } else if (l.mesh && !selectedOnly) {
            for (std::uint32_t v = 0; v < l.mesh->vertices.size(); ++v) {
                const glm::dvec3 p(l.transform * glm::dvec4(l.mesh->world(v), 1.0));
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
                any = true;
            }
        }
    }
    return any;
}

}  // namespace

ScanView::ScanView(Studio& studio)
    : m_studio(studio), m_copc([this](const std::string& line) { m_studio.log(LogEntry::Info, line); }) {
    // scan-icp's RMS report goes to this studio's log (the registry has no studio to talk to).
    setScanActionLog([this](const std::string& line) { m_studio.log(LogEntry::Info, line); });
}

ScanView::~ScanView() {
    setScanActionLog({});
    if (m_pickWorker.joinable()) m_pickWorker.join();
}

bool ScanView::animating() const {
    if (m_picking && !m_picking->ready() && !m_pickLayers.empty()) return true;  // progress shown
    if (m_pickStale || m_copc.busy()) return true;
    return m_lastMotion >= 0.0 && nowSeconds() - m_lastMotion < kRestDelay + 0.1;
}

void ScanView::syncPicking(bool wait) {
    const ScanLayers& scans = m_studio.session().document().scans();
    std::vector<ScanLayerId> ids;
    std::vector<const void*> geometry;
    for (const auto& l : scans.all()) {
        ids.push_back(l.id);
        geometry.push_back(l.cloud ? static_cast<const void*>(l.cloud.get()) : static_cast<const void*>(l.mesh.get()));
    }
    if (ids == m_pickLayers && geometry == m_pickGeometry && m_picking) {
        m_pickStale = false;
        return;
    }
    m_pickStale = true;
    if (!wait && m_picking && !m_picking->ready() && m_pickWorker.joinable()) return;
    m_pickStale = false;
    if (m_pickWorker.joinable()) m_pickWorker.join();
    m_pickLayers = ids;
    m_pickGeometry = geometry;
    m_picking = std::make_unique<render::PickingScene>();
    if (ids.empty()) return;
    m_picking->setOrigin(scans.all().front().origin());
    // The geometry is shared and immutable, so the worker can read it while the UI goes on.
    std::vector<std::pair<ScanLayerId, std::shared_ptr<const PointCloud>>> clouds;
    std::vector<std::pair<ScanLayerId, std::shared_ptr<const Mesh>>> meshes;
    for (const auto& l : scans.all()) {
        if (l.cloud) clouds.emplace_back(l.id, l.cloud);
        if (l.mesh) meshes.emplace_back(l.id, l.mesh);
    }
    render::PickingScene* scene = m_picking.get();
    m_pickWorker = std::thread([scene, clouds, meshes] {
        try {
            for (const auto& [id, c] : clouds) scene->addPoints(id, c);
            for (const auto& [id, m] : meshes) scene->addMesh(id, m);
            scene->build();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "fenestra: picking scene: %s\n", e.what());
        }
    });
}

bool ScanView::waitForPicking() {
    syncPicking(true);
    if (m_pickWorker.joinable()) m_pickWorker.join();
    return m_picking && m_picking->ready();
}

render::PickCamera ScanView::pickCamera() const {
    render::PickCamera c;
    const glm::dvec3 origin = m_picking ? m_picking->origin() : glm::dvec3(0.0);
    const double aspect = m_rect.height > 0 ? double(m_rect.width) / m_rect.height : 1.0;
    c.viewProjection = m_camera.projection(aspect) * m_camera.view(origin);
    c.renderOrigin = origin;
    c.width = std::max(1, m_rect.width);
    c.height = std::max(1, m_rect.height);
    return c;
}

ScanPick ScanView::describe(const render::PickResult& r) const {
    ScanPick p;
    p.result = r;
    p.layer = static_cast<ScanLayerId>(r.owner);
    const ScanLayer* l = m_studio.session().document().scans().find(p.layer);
    char buf[256];
    std::string d;
    if (!l) return p;
    if (r.kind == render::PickKind::Point && l->cloud) {
        const PointCloud& c = *l->cloud;
        std::snprintf(buf, sizeof buf, "%s  point %u\nworld %.3f, %.3f, %.3f\n", l->name.c_str(), r.element, r.position.x,
                      r.position.y, r.position.z);
        d += buf;
        if (c.hasColors()) {
            const auto& col = c.colors[r.element];
            std::snprintf(buf, sizeof buf, "rgb %d %d %d\n", col.r, col.g, col.b);
            d += buf;
        }
        if (c.hasIntensity()) {
            std::snprintf(buf, sizeof buf, "intensity %g\n", c.intensity[r.element]);
            d += buf;
        }
        if (c.hasNormals()) {
            const auto& n = c.normals[r.element];
            std::snprintf(buf, sizeof buf, "normal %.3f %.3f %.3f\n", n.x, n.y, n.z);
            d += buf;
        }
        for (const auto& s : c.scalars)
            if (s.values.size() == c.size()) {
                std::snprintf(buf, sizeof buf, "%s %g\n", s.name.c_str(), s.values[r.element]);
                d += buf;
            }
    } else {
        std::snprintf(buf, sizeof buf, "%s  face %u%s\nworld %.3f, %.3f, %.3f\n", l->name.c_str(), r.element,
                      l->mesh && r.element < l->mesh->faceLabels.size() ? (" " + l->mesh->faceLabels[r.element]).c_str() : "",
                      r.position.x, r.position.y, r.position.z);
        d += buf;
    }
    p.description = d;
    return p;
}

std::optional<ScanPick> ScanView::pickAtWindow(double x, double y) {
    syncPicking();
    if (m_pickStale || !m_picking || !m_picking->ready()) return std::nullopt;
    float scale = 1.0f, sy = 1.0f;
    if (GLFWwindow* w = glfwGetCurrentContext()) glfwGetWindowContentScale(w, &scale, &sy);
    const Document& doc = m_studio.session().document();
    const auto filter = [&doc](std::uint64_t owner, render::PickKind kind, std::uint32_t e) {
        const ScanLayer* l = doc.scans().find(static_cast<ScanLayerId>(owner));
        if (!l || !l->visible) return false;
        return kind != render::PickKind::Point || l->pointVisible(e);
    };
    // The BVH holds the layers as read; a registered layer is picked by moving the ray into its
    // file coordinates instead (one pick per distinct transform, the camera composed with the
    // layer's model matrix), the hit moved back. Rigid transforms keep the depths comparable.
    std::vector<glm::dmat4> transforms;
    for (const ScanLayer& l : doc.scans().all())
        if (std::find(transforms.begin(), transforms.end(), l.transform) == transforms.end()) transforms.push_back(l.transform);
    const render::PickCamera base = pickCamera();
    render::PickResult best;
    for (const glm::dmat4& t : transforms) {
        render::PickCamera cam = base;
        cam.viewProjection = base.viewProjection * transformAbout(t, base.renderOrigin);
        const auto only = [&](std::uint64_t owner, render::PickKind kind, std::uint32_t e) {
            const ScanLayer* l = doc.scans().find(static_cast<ScanLayerId>(owner));
            return l && l->transform == t && filter(owner, kind, e);
        };
        render::PickResult r = m_picking->pickAt(cam, x - m_rect.x, y - m_rect.y, render::pickRadiusPixels(m_pickRadius, scale), only);
        if (!r.hit) continue;
        r.position = glm::dvec3(t * glm::dvec4(r.position, 1.0));
        if (!best.hit || r.depth < best.depth) best = r;
    }
    if (!best.hit) return std::nullopt;
    return describe(best);
}

void ScanView::selectInWindow(const std::vector<glm::dvec2>& poly, bool lasso, bool add, bool remove) {
    Session& s = m_studio.session();
    const Document& doc = s.document();
    ScreenProjection proj;
    const glm::dvec3 origin = doc.scans().empty() ? glm::dvec3(0.0) : doc.scans().all().front().origin();
    const double aspect = m_rect.height > 0 ? double(m_rect.width) / m_rect.height : 1.0;
    proj.viewProjection = m_camera.projection(aspect) * m_camera.view(origin);
    proj.origin = origin;
    proj.width = std::max(1, m_rect.width);
    proj.height = std::max(1, m_rect.height);
    std::vector<glm::dvec2> local;
    for (const auto& p : poly) local.push_back(p - glm::dvec2(m_rect.x, m_rect.y));
    try {
        Transaction tx(s.undoStack(), remove ? "Deselect points" : "Select points");
        for (const ScanLayer& l : doc.scans().all()) {
            if (!l.cloud || !l.visible) continue;
            ScreenProjection lp = proj;  // a registered layer is projected through its model matrix
            if (l.hasTransform()) lp.viewProjection = proj.viewProjection * transformAbout(l.transform, origin);
            std::vector<std::uint32_t> idx = lasso ? selectPointsInLasso(l, lp, local)
                                                   : selectPointsInRect(l, lp, local.front(), local.back());
            if (!add && !remove && l.countWith(kPointSelected) > 0)
                tx.add(SetPointStates::forAll(l.id, kPointSelected, {0, kPointSelected}, "Clear selection"));
            if (idx.empty()) continue;
            const PointStateChange change = remove ? PointStateChange{0, kPointSelected} : PointStateChange{kPointSelected, 0};
            try {
                tx.add(std::make_unique<SetPointStates>(l.id, std::move(idx), change, "Select points"));
            } catch (const InvalidStateError&) {
                // Already in the wanted state: nothing to record for this layer.
            }
        }
        tx.commit();
    } catch (const Error& e) {
        m_studio.log(LogEntry::Error, e.what());
    }
    m_studio.requestRedraw();
}

void ScanView::fitToSelection() {
    glm::dvec3 lo, hi;
    const Document& doc = m_studio.session().document();
    if (layersBounds(doc, lo, hi, true) || layersBounds(doc, lo, hi, false)) m_camera.fit(lo, hi);
    m_studio.requestRedraw();
}

void ScanView::input(const ViewInput& in, const render::ViewRect& rect) {
    m_rect = rect;
    bool moved = false;
    const bool selecting = m_tool == ScanTool::SelectRect || m_tool == ScanTool::SelectLasso;
    if (in.pressed[0]) {
        m_pressX = in.mouseX;
        m_pressY = in.mouseY;
        m_drag.assign(1, {in.mouseX, in.mouseY});
        m_dragging = selecting;
    }
    if (in.down[0] && (in.dx != 0 || in.dy != 0)) {
        if (m_dragging) {
            if (m_tool == ScanTool::SelectLasso) m_drag.push_back({in.mouseX, in.mouseY});
            else m_drag.resize(1), m_drag.push_back({in.mouseX, in.mouseY});
            m_studio.requestRedraw();
        } else {
            m_camera.orbit(in.dx * 0.008, -in.dy * 0.008);
            moved = true;
        }
    }
    if (m_dragging) {
        ImDrawList* dl = ImGui::GetForegroundDrawList();
        const ImU32 col = IM_COL32(255, 220, 40, 255);
        if (m_tool == ScanTool::SelectRect && m_drag.size() == 2)
            dl->AddRect(ImVec2(float(m_drag[0].x), float(m_drag[0].y)), ImVec2(float(m_drag[1].x), float(m_drag[1].y)), col);
        else
            for (std::size_t i = 1; i < m_drag.size(); ++i)
                dl->AddLine(ImVec2(float(m_drag[i - 1].x), float(m_drag[i - 1].y)), ImVec2(float(m_drag[i].x), float(m_drag[i].y)), col);
    }
    if (in.released[0]) {
        const bool click = std::hypot(in.mouseX - m_pressX, in.mouseY - m_pressY) < 4.0;
        if (m_dragging && !click) {
            if (m_tool == ScanTool::SelectLasso) m_drag.push_back({in.mouseX, in.mouseY});
            else m_drag.resize(1), m_drag.push_back({in.mouseX, in.mouseY});
            selectInWindow(m_drag, m_tool == ScanTool::SelectLasso, in.shift, in.ctrl);
        } else if (click) {
            if (auto p = pickAtWindow(in.mouseX, in.mouseY)) {
                m_pick = p;
                if (m_tool == ScanTool::Measure) {
                    if (m_measure.size() == 2) m_measure.clear();
                    m_measure.push_back(*p);
                }
            } else {
                m_pick.reset();
            }
            m_studio.requestRedraw();
        }
        m_dragging = false;
        m_drag.clear();
    }
    if (panAndZoom(m_camera, in, rect.height)) moved = true;
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureKeyboard && in.hovered) {
        const double step = m_camera.distance * 0.02 * (in.shift ? 5.0 : 1.0);
        double f = 0, r = 0, u = 0;
        if (ImGui::IsKeyDown(GLFW_KEY_W)) f += step;
        if (ImGui::IsKeyDown(GLFW_KEY_S)) f -= step;
        if (ImGui::IsKeyDown(GLFW_KEY_D)) r += step;
        if (ImGui::IsKeyDown(GLFW_KEY_A)) r -= step;
        if (ImGui::IsKeyDown(GLFW_KEY_E)) u += step;
        if (ImGui::IsKeyDown(GLFW_KEY_Q)) u -= step;
        if (f != 0 || r != 0 || u != 0) {
            m_camera.fly(f, r, u);
            moved = true;
        }
        if (ImGui::IsKeyPressed(GLFW_KEY_F)) fitToSelection();
        if (in.alt || io.KeyAlt) {
            // Nudge shortcuts: Alt+←/→ x, Alt+↑/↓ y, Alt+PgUp/PgDn z, Alt+[ / ] yaw (one undo step each).
            const struct {
                int key;
                NudgeAxis axis;
                int sign;
            } keys[] = {{GLFW_KEY_LEFT, NudgeAxis::X, -1},      {GLFW_KEY_RIGHT, NudgeAxis::X, +1},        {GLFW_KEY_DOWN, NudgeAxis::Y, -1},
                        {GLFW_KEY_UP, NudgeAxis::Y, +1},        {GLFW_KEY_PAGE_DOWN, NudgeAxis::Z, -1},    {GLFW_KEY_PAGE_UP, NudgeAxis::Z, +1},
                        {GLFW_KEY_LEFT_BRACKET, NudgeAxis::Yaw, -1}, {GLFW_KEY_RIGHT_BRACKET, NudgeAxis::Yaw, +1}};
            for (const auto& k : keys)
                if (m_studio.keyPressedThisFrame(k.key)) nudge(k.axis, k.sign);
        }
    }
    if (moved) {
        m_lastMotion = nowSeconds();
        m_studio.requestRedraw();
    }
}

void ScanView::render(const render::ViewRect& rect, int) {
    m_rect = rect;
    if (!m_renderer) {
        m_renderer = std::make_unique<render::ScanRenderer>();
        // The software rasteriser draws ~1.4 M points/s per core (bench_points): keep moving
        // frames near 10 fps there; a GPU draws everything.
        const bool software = render::ScanRenderer::softwareRasterizer();
        if (movingBudget == 0 && restBudget == 0) {
            movingBudget = software ? 200000 : 0;
            restBudget = software ? 2000000 : 0;
        }
    }
    Document& doc = m_studio.session().document();
    if (doc.revision() != m_revision || m_pickStale) {
        m_revision = doc.revision();
        syncPicking();
    }
    if (doc.scans().empty()) {
        m_framed = false;
        return;
    }
    if (!m_framed) {
        glm::dvec3 lo, hi;
        if (layersBounds(doc, lo, hi, false)) m_camera.fit(lo, hi);
        m_framed = true;
    }
    const bool moving = m_lastMotion >= 0.0 && nowSeconds() - m_lastMotion < kRestDelay;
    const double aspect = rect.height > 0 ? double(rect.width) / rect.height : 1.0;
    const std::size_t budget = streamBudget > 0 ? streamBudget : restBudget > 0 ? restBudget : 10000000;
    if (m_copc.update(doc, m_camera, aspect, moving, budget)) {
        m_revision = doc.revision();
        syncPicking();
    }
    m_settings.budget = moving ? movingBudget : restBudget;
    m_renderer->sync(doc.scans(), m_settings);
    m_renderer->draw(doc.scans(), m_camera.view(m_renderer->origin()), m_camera.projection(aspect), m_settings);
}

ActionArgs nudgeArgs(NudgeAxis axis, int sign, double step, double stepDegrees) {
    ActionArgs a;
    const char* key = axis == NudgeAxis::X ? "dx" : axis == NudgeAxis::Y ? "dy" : axis == NudgeAxis::Z ? "dz" : "yaw";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", sign * (axis == NudgeAxis::Yaw ? stepDegrees : step));
    a.named[key] = buf;
    return a;
}

bool ScanView::nudge(NudgeAxis axis, int sign) {
    const Document& doc = m_studio.session().document();
    ScanLayerId target = kNoScanLayer;
    for (const ScanLayer& l : doc.scans().all())
        if (l.isCloud() && (target == kNoScanLayer || l.id == m_nudgeLayer)) target = l.id;
    if (target == kNoScanLayer) return false;
    ActionArgs a = nudgeArgs(axis, sign, m_nudgeStep, m_nudgeDegrees);
    a.named["scan"] = std::to_string(target);
    return m_studio.runAction("scan-nudge", a);
}

void ScanView::registrationPanel() {
    const Document& doc = m_studio.session().document();
    bool anyCloud = false, anyMesh = false;
    for (const ScanLayer& l : doc.scans().all()) anyCloud = anyCloud || l.isCloud(), anyMesh = anyMesh || l.isMesh();
    if (!anyCloud) return;
    if (!ImGui::CollapsingHeader("Registration (nudge, ICP)")) return;
    // The layer that moves: the chosen one, else the last cloud (what scan-nudge picks).
    const ScanLayer* target = nullptr;
    for (const ScanLayer& l : doc.scans().all())
        if (l.isCloud() && (!target || l.id == m_nudgeLayer)) target = &l;
    if (ImGui::BeginCombo("Layer", target ? target->name.c_str() : "")) {
        for (const ScanLayer& l : doc.scans().all())
            if (l.isCloud() && ImGui::Selectable((std::to_string(l.id) + " " + l.name).c_str(), target && l.id == target->id)) m_nudgeLayer = l.id;
        ImGui::EndCombo();
    }
    ImGui::SetNextItemWidth(80);
    ImGui::InputDouble("step m", &m_nudgeStep, 0.0, 0.0, "%.3f");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    ImGui::InputDouble("step °", &m_nudgeDegrees, 0.0, 0.0, "%.2f");
    m_nudgeStep = std::clamp(m_nudgeStep, 0.001, 10.0);
    m_nudgeDegrees = std::clamp(m_nudgeDegrees, 0.01, 45.0);
    const struct {
        const char* label;
        NudgeAxis axis;
        int sign;
    } buttons[] = {{"-x", NudgeAxis::X, -1}, {"+x", NudgeAxis::X, +1}, {"-y", NudgeAxis::Y, -1}, {"+y", NudgeAxis::Y, +1},
                   {"-z", NudgeAxis::Z, -1}, {"+z", NudgeAxis::Z, +1}, {"-yaw", NudgeAxis::Yaw, -1}, {"+yaw", NudgeAxis::Yaw, +1}};
    for (int i = 0; i < 8; ++i) {
        if (i % 2) ImGui::SameLine();
        else if (i) ImGui::SameLine(0, 14);
        if (ImGui::ArrowButton(buttons[i].label, buttons[i].sign < 0 ? ImGuiDir_Left : ImGuiDir_Right)) nudge(buttons[i].axis, buttons[i].sign);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s (Alt+%s in the view)", buttons[i].label,
                                                      buttons[i].axis == NudgeAxis::X ? (buttons[i].sign < 0 ? "Left" : "Right")
                                                      : buttons[i].axis == NudgeAxis::Y ? (buttons[i].sign < 0 ? "Down" : "Up")
                                                      : buttons[i].axis == NudgeAxis::Z ? (buttons[i].sign < 0 ? "PgDn" : "PgUp")
                                                                                        : (buttons[i].sign < 0 ? "[" : "]"));
    }
    ImGui::TextUnformatted("   x          y          z         yaw");
    if (!anyMesh) ImGui::BeginDisabled();
    if (ImGui::Button("ICP to mesh") && target) {
        ActionArgs a;
        a.named["scan"] = std::to_string(target->id);
        m_studio.runAction("scan-icp", a);
    }
    if (!anyMesh) ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Reset") && target) {
        ActionArgs a;
        a.named["scan"] = std::to_string(target->id);
        m_studio.runAction("scan-reset-transform", a);
    }
    if (target && target->hasTransform()) {
        const glm::dmat4& t = target->transform;
        ImGui::Text("moved %.3f %.3f %.3f m, yaw %.3f°", t[3][0], t[3][1], t[3][2], std::atan2(t[0][1], t[0][0]) * 180.0 / 3.14159265358979323846);
    } else {
        ImGui::TextUnformatted("as read from the file");
    }
}

void ScanView::toolbar() {
    const char* tools[] = {"Navigate", "Measure", "Rect select", "Lasso"};
    for (int i = 0; i < 4; ++i) {
        if (i) ImGui::SameLine();
        if (ImGui::RadioButton(tools[i], m_tool == ScanTool(i))) m_tool = ScanTool(i);
    }
    ImGui::SameLine();
    if (ImGui::Button("Top")) {
        glm::dvec3 lo, hi;
        if (layersBounds(m_studio.session().document(), lo, hi, false)) m_camera.presetTop(lo, hi);
        m_studio.requestRedraw();
    }
    ImGui::SameLine();
    if (ImGui::Button("Front of wall")) {
        // The wall is the plane fitted to the selected points; without a selection, look along +y.
        const Document& doc = m_studio.session().document();
        bool done = false;
        for (const ScanLayer& l : doc.scans().all()) {
            if (!l.cloud || l.countWith(kPointSelected) < 3) continue;
            try {
                const Plane p = fitPlaneToSelection(l);
                glm::dvec3 lo, hi;
                layersBounds(doc, lo, hi, true);
                glm::dvec3 n = p.normal;
                // Outward = towards the current eye side.
                if (glm::dot(m_camera.eye() - p.point, n) < 0) n = -n;
                m_camera.presetFront(p.point, n, std::max(glm::length(hi - lo), 1.0));
                done = true;
            } catch (const Error& e) {
                m_studio.log(LogEntry::Error, e.what());
            }
            break;
        }
        if (!done) {
            glm::dvec3 lo, hi;
            if (layersBounds(doc, lo, hi, false))
                m_camera.presetFront(0.5 * (lo + hi), {0, -1, 0}, std::max(hi.x - lo.x, hi.z - lo.z));
        }
        m_studio.requestRedraw();
    }
    ImGui::SameLine();
    if (ImGui::Button("Fit (F)")) fitToSelection();
    m_copc.toolbar();
    if (m_picking && !m_picking->ready() && !m_pickLayers.empty()) {
        ImGui::SameLine();
        ImGui::ProgressBar(m_picking->progress(), ImVec2(120, 0), "picking BVH");
    }
}

void ScanView::panel() {
    Document& doc = m_studio.session().document();
    if (doc.scans().empty()) {
        ImGui::TextWrapped("No scan open. File › Open a .ply/.las/.xyz/.pcd cloud or an .obj/.off/.gml mesh, or run open-scan PATH.");
        return;
    }
    for (const ScanLayer& l : doc.scans().all()) {
        const glm::dvec3 o = l.origin();
        ImGui::Text("%u %s: %zu %s, shift %.2f %.2f %.2f", l.id, l.name.c_str(), l.cloud ? l.pointCount() : l.mesh->faces.size(),
                    l.cloud ? "points" : "faces", o.x, o.y, o.z);
        if (l.cloud)
            ImGui::Text("   selected %zu, hidden %zu, deleted %zu", l.countWith(kPointSelected), l.countWith(kPointHidden),
                        l.countWith(kPointDeleted));
    }
    m_copc.panel();
    ImGui::Separator();
    const char* modes[] = {"RGB", "Intensity", "Height", "Normal", "Scalar field"};
    int mode = int(m_settings.colorMode);
    if (ImGui::Combo("Colour", &mode, modes, 5)) m_settings.colorMode = render::PointColorMode(mode);
    if (m_settings.colorMode == render::PointColorMode::Scalar) {
        static char field[64] = "";
        if (ImGui::InputText("Field", field, sizeof field)) m_settings.scalarField = field;
    }
    ImGui::SliderFloat("Point size", &m_settings.pointSize, 1.0f, 8.0f, "%.0f px");
    ImGui::Checkbox("Wireframe", &m_settings.wireframe);
    ImGui::SliderFloat("Mesh opacity", &m_settings.meshOpacity, 0.0f, 1.0f);
    ImGui::SliderFloat("Pick radius", &m_pickRadius, 0.0f, 12.0f, "%.0f px");
    ImGui::Text("drawn %zu points (budget moving %zu, rest %zu; 0 = all)", drawnPoints(), movingBudget, restBudget);
    ImGui::Separator();
    registrationPanel();
    ImGui::Separator();
    if (m_pick) ImGui::TextUnformatted(m_pick->description.c_str());
    if (m_pick) {
        if (const ScanLayer* l = doc.scans().find(m_pick->layer)) {
            try {
                ImGui::Text("height above lowest point %.3f m", m_pick->result.position.z - lowestPointZ(*l));
            } catch (const Error&) {
            }
            if (l->cloud && l->countWith(kPointSelected) >= 3) {
                try {
                    const Plane p = fitPlaneToSelection(*l);
                    ImGui::Text("distance to plane of selection %.3f m (rms %.3f m)", p.signedDistance(m_pick->result.position), p.rms);
                } catch (const Error&) {
                }
            }
        }
    }
    if (m_measure.size() == 2) {
        const Measurement m = measure(m_measure[0].result.position, m_measure[1].result.position);
        ImGui::Text("distance %.3f m (horizontal %.3f, vertical %.3f)", m.distance, m.horizontal, m.vertical);
    } else if (m_measure.size() == 1) {
        ImGui::TextUnformatted("Measure: click a second point");
    }
    ImGui::Separator();
    for (const char* id : {"scan-hide-selected", "scan-delete-selected", "scan-show-all", "scan-clear-selection"}) {
        if (ImGui::Button(id)) m_studio.runAction(id);
        ImGui::SameLine();
    }
    ImGui::NewLine();
}

namespace {

class ScanPanel : public Panel {
public:
    explicit ScanPanel(Studio& s) : m_studio(s) {}
    std::string title() const override { return "Scan"; }
    void draw() override {
        if (auto* v = dynamic_cast<ScanView*>(m_studio.view("Scan"))) v->panel();
    }

private:
    Studio& m_studio;
};

}  // namespace

void registerScanViewer(StudioExtensions& ext) {
    ext.views.push_back([](Studio& s) { return std::make_unique<ScanView>(s); });
    ext.panels.push_back([](Studio& s) { return std::make_unique<ScanPanel>(s); });
    ext.openers.push_back({[](const std::string& e) { return isScanExtension(e); },
                           [](Studio& s, const std::string& path) {
                               openScanOrMesh(s.session(), path);
                               if (auto* v = s.view("Scan")) {
                                   const auto& views = s.views();
                                   for (std::size_t i = 0; i < views.size(); ++i)
                                       if (views[i].get() == v) s.setSecondaryView(static_cast<int>(i));
                               }
                               s.requestRedraw();
                           }});
}

}  // namespace fenestra
