#pragma once
// The sculpted model in 3-D (issue 6, Peethambaran & Wang 2017 Section 4.4): the coarse model
// rectified onto the document's LiDAR façades with every placed template sculpted into it.
//
// Two meshes, as the issue asks for a live depth slider:
//  * the PREVIEW (algo/sculpt/sculpt_preview.h: no booleans) — rebuilt when the document changes and
//    updated in place while a depth slider is dragged (TemplateStudio::depthDrag(): only the boxes'
//    vertices move), so a drag redraws in well under 100 ms for 520 elements;
//  * the EXACT mesh (sculpt.h, corefinement with the Nef fallback) — computed on a worker thread
//    from copied inputs whenever the document settles, and shown instead of the preview once it is
//    ready for the revision on screen. A newer revision supersedes a job still running (its result
//    is dropped).
// The coarse model is the document's first mesh layer, or (none) the box fitted to the first
// scan's wall planes (computed once per scan in the background, as the sculpt action does).
//
// Controls: left drag orbits, right/middle drag pans, wheel dollies, double-click reframes.

#include "app/view.h"
#include "model/coded_mesh.h"
#include "model/mesh.h"
#include "model/shape.h"
#include "render/mesh_preview_renderer.h"

#include <memory>
#include <string>

namespace fenestra {

namespace sculpt {
class SculptPreview;
}

/// The template editor's preview: a wall block (the template's bounds plus 0.3 m on every side,
/// 1 m thick, or deeper than the deepest code) with `mesh` placed 0.3 m from its lower-left corner
/// and sculpted exactly (sculpt.h). Throws InvalidArgumentError as sculpt::sculpt.
Mesh templateBlockMesh(const CodedPlanarMesh& mesh, double depthScale = 1.0);

class SculptView : public View {
public:
    static constexpr const char* kName = "Sculpt";
    explicit SculptView(Studio& studio);
    ~SculptView() override;
    std::string name() const override { return kName; }
    void input(const ViewInput& in, const render::ViewRect& rect) override;
    void render(const render::ViewRect& rect, int framebufferHeight) override;
    bool animating() const override;

    /// Brings the meshes up to date with the document and the depth drag (render() does this):
    /// rebuilds or updates the preview, starts the exact job, collects a finished one.
    void update();
    /// Blocks until the exact mesh of the current revision is ready (tests); false when there is
    /// nothing to sculpt or it failed (problem() says why).
    bool waitForExact();

    /// "preview 12 ms, 5200 boxes" / "exact (corefinement …)" / the problem.
    std::string statusText() const;
    const std::string& problem() const { return m_problem; }
    bool showingExact() const { return m_showingExact; }
    /// The mesh on screen (preview or exact); empty when there is none.
    const Mesh& shownMesh() const;
    std::size_t elementCount() const;
    /// Time of the last preview build or in-place depth update (ms, CPU side, without the upload),
    /// of the last GPU upload (triangulation + glBufferData) and of the last draw (glFinish'ed).
    double lastPreviewMs() const { return m_previewMs; }
    double lastUploadMs() const { return m_renderer ? m_renderer->lastUploadMs() : 0.0; }
    double lastDrawMs() const { return m_drawMs; }
    std::size_t previewBuilds() const { return m_previewBuilds; }
    std::size_t previewUpdates() const { return m_previewUpdates; }
    double lastExactMs() const { return m_exactMs; }
    /// glFinish after the draw so lastDrawMs() includes the rasterisation (benchmarks, tests).
    bool measureDraw = false;

private:
    struct Exact;
    struct Coarse;
    void rebuild();
    void applyDrag();
    bool syncCoarse();

    Studio& m_studio;
    std::unique_ptr<render::MeshPreviewRenderer> m_renderer;
    render::OrbitCamera m_camera;
    bool m_framePending = true;
    std::uint64_t m_revision = ~0ull;
    std::uint64_t m_meshVersion = 0;   // GPU upload key
    std::unique_ptr<sculpt::SculptPreview> m_preview;
    std::vector<NodeId> m_elementShapes;      // per element
    std::vector<std::string> m_elementTemplates;
    std::vector<double> m_elementWeights;      // assignment weight per element
    bool m_dragApplied = false;
    std::unique_ptr<Coarse> m_coarse;
    std::unique_ptr<Exact> m_exact;
    bool m_showingExact = false;
    std::string m_problem;
    std::string m_exactPath;
    double m_previewMs = 0.0, m_drawMs = 0.0, m_exactMs = 0.0;
    std::size_t m_previewBuilds = 0, m_previewUpdates = 0;
};

/// Registers the sculpt view, the "Templates" panel tab and the .offc opener (app_views.cpp).
void registerTemplateStudio(StudioExtensions& ext);

}  // namespace fenestra
