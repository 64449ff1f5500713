#include "app/facade_view.h"

#include "app/studio.h"

#include <imgui.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace fenestra {
namespace {

std::string num(double v) {
    std::ostringstream o;
    o.precision(10);
    o << v;
    return o.str();
}

}  // namespace

FacadeView::FacadeView(Studio& studio) : m_studio(studio), m_renderer(std::make_unique<render::FacadeRenderer>(studio.images())) {}

void FacadeView::oneToOne() {
    m_camera.zoom = 1.0;
    m_studio.requestRedraw();
}

void FacadeView::finishPolygon() {
    const Document& doc = m_studio.session().document();
    if (m_pending.size() < 3 || m_pendingFacade < 0) {
        m_pending.clear();
        return;
    }
    const double ox = render::FacadeRenderer::layoutOffset(doc, m_pendingFacade);
    const Vec2 first{m_pending[0].x - ox, m_pending[0].y};
    const NodeId leaf = doc.tree().deepestAt(doc.facades()[static_cast<std::size_t>(m_pendingFacade)].root, first);
    if (leaf == kNoNode) {
        m_pending.clear();
        return;
    }
    const Rect r = doc.tree().shape(leaf).rect;
    std::string pts;
    for (const Vec2& p : m_pending) {
        if (!pts.empty()) pts += ',';
        pts += num(std::clamp((p.x - ox - r.x) / r.w, 0.0, 1.0)) + "," + num(std::clamp((p.y - r.y) / r.h, 0.0, 1.0));
    }
    ActionArgs a;
    a.positional = {doc.pathOf(leaf)};
    a.named["points"] = pts;
    m_pending.clear();
    m_studio.runAction("polygon-add", a);
}

void FacadeView::input(const ViewInput& in, const render::ViewRect& rect) {
    const Document& doc = m_studio.session().document();
    m_lastRect = rect;
    const Vec2 mouse{in.mouseX, in.mouseY};
    const Vec2 p = m_camera.toImage(mouse, rect);
    if (p.x != m_cursor.x || p.y != m_cursor.y) m_studio.requestRedraw();
    m_cursor = p;

    if (in.wheel != 0 && in.hovered) {
        m_camera.zoomAt(mouse, std::pow(1.15, in.wheel), rect);
        m_studio.requestRedraw();
    }
    if ((in.pressed[1] || in.pressed[2]) && in.hovered) m_panning = true;
    if (m_panning) {
        m_camera.centerX -= in.dx / m_camera.zoom;
        m_camera.centerY -= in.dy / m_camera.zoom;
        if (!in.down[1] && !in.down[2]) m_panning = false;
    }

    // Keys for tools in progress (ImGui does not want the keyboard when we get here).
    if (m_studio.keyPressedThisFrame(GLFW_KEY_ESCAPE)) m_pending.clear();
    if ((m_studio.keyPressedThisFrame(GLFW_KEY_ENTER) || m_studio.keyPressedThisFrame(GLFW_KEY_KP_ENTER)) && m_studio.tool() == Tool::Polygon) finishPolygon();

    const double tol = 6.0 / m_camera.zoom;
    const Tool tool = m_studio.tool();
    Vec2 local;
    const int fi = render::FacadeRenderer::facadeAt(doc, p, &local);
    const NodeId under = fi >= 0 ? doc.tree().deepestAt(doc.facades()[static_cast<std::size_t>(fi)].root, local) : kNoNode;

    m_state.hoveredLine = {};
    m_state.previewLine.reset();
    m_state.pendingPoints = m_pending;
    m_state.closePending = tool == Tool::Rectify;
    if (!m_pending.empty() && tool == Tool::Polygon) m_state.pendingPoints.push_back(p);

    switch (tool) {
        case Tool::Select: {
            if (m_drag.valid()) {
                // Dragging a split line: clamp into the parent, show it at the cursor.
                const Shape& s = doc.tree().shape(m_drag.node);
                const double ox = render::FacadeRenderer::layoutOffset(doc, doc.facadeIndexOf(m_drag.node));
                const bool h = m_drag.direction == SplitDirection::Horizontal;
                m_dragPos = h ? p.y : p.x - ox;
                const std::vector<double> lines = doc.tree().splitPositions(m_drag.node);
                const double lo = m_drag.index > 0 ? lines[static_cast<std::size_t>(m_drag.index - 1)] : s.rect.start(m_drag.direction);
                const double hi = m_drag.index + 1 < static_cast<int>(lines.size()) ? lines[static_cast<std::size_t>(m_drag.index + 1)]
                                                                                       : s.rect.start(m_drag.direction) + s.rect.extent(m_drag.direction);
                m_dragPos = std::clamp(m_dragPos, lo + 1.0, hi - 1.0);
                if (in.dx != 0 || in.dy != 0) m_dragMoved = true;
                m_state.hoveredLine = m_drag;
                if (h) {
                    m_state.hoveredLine.a.y = m_state.hoveredLine.b.y = m_dragPos;
                } else {
                    m_state.hoveredLine.a.x = m_state.hoveredLine.b.x = m_dragPos + ox;
                }
                if (in.released[0]) {
                    if (m_dragMoved) {
                        ActionArgs a;
                        a.positional = {doc.pathOf(m_drag.node)};
                        a.named["index"] = std::to_string(m_drag.index);
                        a.named["at"] = num(std::round(m_dragPos));
                        m_studio.runAction("move-line", a);
                    }
                    m_drag = {};
                }
                break;
            }
            const render::SplitLineRef near = in.hovered ? render::FacadeRenderer::lineNear(doc, p, tol) : render::SplitLineRef{};
            m_state.hoveredLine = near;
            if (in.pressed[0] && in.hovered) {
                if (near.valid() && !in.ctrl && !in.shift) {
                    m_drag = near;
                    m_dragMoved = false;
                } else {
                    m_clickPending = true;
                }
            }
            if (in.released[0] && m_clickPending) {
                m_clickPending = false;
                ActionArgs a;
                a.named["x"] = num(local.x);
                a.named["y"] = num(local.y);
                a.named["facade"] = std::to_string(std::max(fi, 0));
                a.named["mode"] = in.ctrl && in.alt ? "cluster" : in.ctrl ? "toggle" : in.shift ? "sync" : "single";
                if (fi < 0) {
                    m_studio.runAction("select");
                } else {
                    m_studio.runAction("click", a);
                }
            }
            break;
        }
        case Tool::SplitH:
        case Tool::SplitV: {
            if (under == kNoNode) break;
            const Rect r = doc.tree().shape(under).rect;
            const double ox = render::FacadeRenderer::layoutOffset(doc, fi);
            const bool h = tool == Tool::SplitH;
            const double at = std::round(h ? local.y : local.x);
            if (h)
                m_state.previewLine = std::make_pair(Vec2{r.x + ox, at}, Vec2{r.right() + ox, at});
            else
                m_state.previewLine = std::make_pair(Vec2{at + ox, r.y}, Vec2{at + ox, r.bottom()});
            if (in.pressed[0] && in.hovered) {
                ActionArgs a;
                a.positional = {doc.pathOf(under)};
                a.named["dir"] = h ? "h" : "v";
                a.named["at"] = num(at);
                m_studio.runAction("split", a);
            }
            break;
        }
        case Tool::RemoveLine: {
            const render::SplitLineRef near = in.hovered ? render::FacadeRenderer::lineNear(doc, p, tol) : render::SplitLineRef{};
            m_state.hoveredLine = near;
            if (in.pressed[0] && near.valid()) {
                ActionArgs a;
                a.positional = {doc.pathOf(near.node)};
                a.named["index"] = std::to_string(near.index);
                m_studio.runAction("remove-line", a);
            }
            break;
        }
        case Tool::Polygon: {
            if (in.doubleClicked) {
                finishPolygon();
                break;
            }
            if (in.pressed[0] && in.hovered && fi >= 0) {
                if (m_pending.empty()) m_pendingFacade = fi;
                if (fi == m_pendingFacade) m_pending.push_back(p);
            }
            break;
        }
        case Tool::Rectify: {
            if (in.pressed[0] && in.hovered && fi >= 0) {
                if (m_pending.empty()) m_pendingFacade = fi;
                if (fi == m_pendingFacade) m_pending.push_back(p);
                if (m_pending.size() == 4) {
                    const Facade& f = doc.facades()[static_cast<std::size_t>(m_pendingFacade)];
                    const double ox = render::FacadeRenderer::layoutOffset(doc, m_pendingFacade);
                    std::string corners;
                    for (const Vec2& c : m_pending) corners += (corners.empty() ? "" : ",") + num(c.x - ox) + "," + num(c.y);
                    namespace fs = std::filesystem;
                    const fs::path src(f.imagePath);
                    ActionArgs a;
                    a.named["facade"] = std::to_string(m_pendingFacade);
                    a.named["corners"] = corners;
                    a.named["out"] = (src.parent_path() / (src.stem().string() + "_rectified.png")).string();
                    m_pending.clear();
                    if (m_studio.runAction("rectify", a)) {
                        m_studio.setTool(Tool::Select);
                        m_fitPending = true;
                    }
                }
            }
            break;
        }
    }
    m_state.pendingPoints = m_pending;
    if (!m_pending.empty() && tool == Tool::Polygon) m_state.pendingPoints.push_back(p);
}

void FacadeView::render(const render::ViewRect& rect, int) {
    const Document& doc = m_studio.session().document();
    m_lastRect = rect;
    if (doc.facades().size() != m_facadeCount) {
        m_facadeCount = doc.facades().size();
        m_fitPending = true;
    }
    if (m_fitPending && !doc.facades().empty()) {
        const Vec2 s = render::FacadeRenderer::layoutSize(doc);
        m_camera.fit(s.x, s.y, rect);
        m_fitPending = false;
    }
    m_state.fill = static_cast<render::FillMode>(m_studio.fillMode());
    m_state.previewLines.clear();
    if (const AutoSplitPreview* p = m_studio.autoSplitPreview(); p && p->plan.revision == doc.revision()) {
        for (const AutoSplitApplication& a : p->plan.options[static_cast<std::size_t>(p->index)].apps) {
            const Rect r = doc.tree().shape(a.node).rect;
            const double ox = render::FacadeRenderer::layoutOffset(doc, doc.facadeIndexOf(a.node));
            for (double at : a.positions) {
                if (a.direction == SplitDirection::Horizontal)
                    m_state.previewLines.emplace_back(Vec2{r.x + ox, at}, Vec2{r.right() + ox, at});
                else
                    m_state.previewLines.emplace_back(Vec2{at + ox, r.y}, Vec2{at + ox, r.bottom()});
            }
        }
    }
    m_renderer->draw(m_studio.session(), m_camera, rect, m_state);
}

}  // namespace fenestra
