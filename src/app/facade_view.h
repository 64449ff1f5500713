#pragma once
// The façade view: the photo with pan/zoom and the modeling tools of Musialski et al. 2012
// (Section 4): click selection with the paper's modifiers, manual split with a preview line,
// dragging and removing split lines, the polygon tool at leaves and the four-corner rectify tool.
// Every edit is an action run through Studio::runAction (so it is undoable and scriptable).
//
// Mouse: left = tool; right or middle drag = pan; wheel = zoom at the cursor.
// Select tool modifiers: none = single (repeat climbs to the parent), Ctrl = toggle,
// Ctrl+Alt = cluster-id select (repeat climbs), Shift = sync select.

#include "app/view.h"
#include "render/facade_renderer.h"

namespace fenestra {

class FacadeView : public View {
public:
    explicit FacadeView(Studio& studio);
    std::string name() const override { return "Façade"; }
    void input(const ViewInput& in, const render::ViewRect& rect) override;
    void render(const render::ViewRect& rect, int framebufferHeight) override;

    void fit() { m_fitPending = true; }
    void oneToOne();
    render::Camera2D& camera() { return m_camera; }
    /// Cancels a polygon / rectify in progress.
    void cancelPending() { m_pending.clear(); }
    const render::FacadeRenderer* renderer() const { return m_renderer.get(); }

private:
    void finishPolygon();
    Studio& m_studio;
    std::unique_ptr<render::FacadeRenderer> m_renderer;
    render::Camera2D m_camera;
    render::ViewRect m_lastRect;
    bool m_fitPending = true;
    std::size_t m_facadeCount = 0;
    render::FacadeViewState m_state;

    // Interaction state.
    Vec2 m_cursor{};  // layout units
    bool m_panning = false;
    render::SplitLineRef m_drag;  // split line being dragged
    double m_dragPos = 0;
    bool m_dragMoved = false;
    bool m_clickPending = false;
    std::vector<Vec2> m_pending;  // layout units
    int m_pendingFacade = -1;
};

}  // namespace fenestra
