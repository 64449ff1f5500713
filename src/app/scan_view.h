#pragma once
// The scan viewer's 3-D view and panel (issue 4): point clouds and meshes of the document's scan
// layers, Embree picking, measurement, rectangle/lasso selection.
//
// Controls (when ImGui does not want the mouse/keyboard):
//   left drag orbit · right/middle drag pan · wheel zoom · W/A/S/D fly, Q/E down/up (Shift: 5x)
//   left click picks (Navigate), adds a measurement point (Measure), drags a rectangle or lasso
//   (Select tools; Shift adds to the selection, Ctrl removes). F fits to the selection (or all).
//   Alt+←/→, Alt+↑/↓, Alt+PgUp/PgDn, Alt+[ / ] nudge the scan by the step along x, y, z or in yaw
//   (scan-nudge, one undo step each; the Registration part of the panel has the same as buttons,
//   the step, ICP and reset). Registered layers are drawn, picked and selected where they are shown.
// Level of detail: while the camera moves (and 0.25 s after) each frame draws a prefix of the
// LOD-ordered points (movingBudget); at rest it draws restBudget (0 = all). On llvmpipe the
// defaults are 200 k / 2 M points, on a GPU all points in both cases.
// COPC files stream (app/copc_streaming.h): coarse levels first within streamBudget, refined for
// the view when the camera rests.

#include "app/copc_streaming.h"
#include "app/view.h"
#include "model/actions/action_registry.h"
#include "render/embree_picking.h"
#include "render/scan_camera.h"
#include "render/scan_renderer.h"

#include <atomic>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

namespace fenestra {

enum class ScanTool { Navigate, Measure, SelectRect, SelectLasso };
enum class NudgeAxis { X, Y, Z, Yaw };

/// The scan-nudge arguments of one nudge click: ±step metres along an axis, or ±stepDegrees of yaw.
ActionArgs nudgeArgs(NudgeAxis axis, int sign, double step, double stepDegrees);

/// What the panel shows about a pick.
struct ScanPick {
    render::PickResult result;
    ScanLayerId layer = kNoScanLayer;
    std::string description;  // index, world coordinates, attributes
};

class ScanView : public View {
public:
    explicit ScanView(Studio& studio);
    ~ScanView() override;
    std::string name() const override { return "Scan"; }
    void input(const ViewInput& in, const render::ViewRect& rect) override;
    void render(const render::ViewRect& rect, int framebufferHeight) override;
    void toolbar() override;
    bool animating() const override;

    /// The panel's content (picked point, measurements, layer list, display settings).
    void panel();

    // For tests and scripts.
    render::ScanCamera& camera() { return m_camera; }
    render::ScanDrawSettings& settings() { return m_settings; }
    ScanTool tool() const { return m_tool; }
    void setTool(ScanTool t) { m_tool = t; }
    /// Blocks until the picking BVH for the current layers is built; false if there are none.
    bool waitForPicking();
    /// Picks at a window pixel inside the last rendered view rectangle.
    std::optional<ScanPick> pickAtWindow(double x, double y);
    const std::vector<ScanPick>& measurePicks() const { return m_measure; }
    const std::optional<ScanPick>& lastPick() const { return m_pick; }
    /// Applies a rectangle or lasso selection given in window pixels (one undo step).
    void selectInWindow(const std::vector<glm::dvec2>& windowPolygon, bool lasso, bool add, bool remove);
    void fitToSelection();
    /// One nudge of the chosen (else the last) cloud layer by the panel's step via scan-nudge
    /// (one undo step). Returns whether it ran.
    bool nudge(NudgeAxis axis, int sign);
    double nudgeStep() const { return m_nudgeStep; }
    void setNudgeStep(double metres, double degrees) { m_nudgeStep = metres, m_nudgeDegrees = degrees; }
    /// The rectangle the view was last rendered into (window pixels).
    const render::ViewRect& viewRect() const { return m_rect; }
    std::size_t drawnPoints() const { return m_renderer ? m_renderer->lastDrawnPoints() : 0; }
    std::size_t movingBudget = 0, restBudget = 0;  // set on first render from the GL renderer
    /// Points a streamed COPC layer may hold; 0: restBudget, or 10 M when that is 0 (all).
    std::size_t streamBudget = 0;
    CopcStreaming& copcStreaming() { return m_copc; }

private:
    /// Rebuilds the picking scene when layers or their geometry changed. A build in flight is not
    /// waited for unless `wait` (a streamed layer changes geometry every level): the scene is then
    /// stale (picks miss) and rebuilt on a later frame.
    void syncPicking(bool wait = false);
    render::PickCamera pickCamera() const;
    ScanPick describe(const render::PickResult& r) const;
    void registrationPanel();

    Studio& m_studio;
    std::unique_ptr<render::ScanRenderer> m_renderer;
    render::ScanCamera m_camera;
    render::ScanDrawSettings m_settings;
    ScanTool m_tool = ScanTool::Navigate;
    bool m_framed = false;
    double m_lastMotion = -1.0;
    render::ViewRect m_rect;
    std::uint64_t m_revision = ~0ull;

    std::unique_ptr<render::PickingScene> m_picking;
    std::thread m_pickWorker;
    std::vector<ScanLayerId> m_pickLayers;
    std::vector<const void*> m_pickGeometry;  // the clouds/meshes the scene was built from
    bool m_pickStale = false;
    CopcStreaming m_copc;

    std::optional<ScanPick> m_pick;
    std::vector<ScanPick> m_measure;
    std::vector<glm::dvec2> m_drag;  // selection gesture in window pixels
    bool m_dragging = false;
    double m_pressX = 0, m_pressY = 0;
    float m_pickRadius = 4.0f;  // logical pixels
    double m_nudgeStep = 0.05, m_nudgeDegrees = 0.5;  // metres, degrees per nudge
    ScanLayerId m_nudgeLayer = kNoScanLayer;
};

/// Registers the scan view, its panel and the file opener for scans and meshes.
void registerScanViewer(StudioExtensions& ext);

}  // namespace fenestra
