#pragma once
// The studio side of issue 6 (Peethambaran & Wang 2017, Sections 4.3–4.4): the template library
// window, the template editor, the templates drawn on the façade view, the live sculpt-depth
// controls and the background jobs (enhance, LiDAR façade split) with their progress bar.
//
// One object per Studio (a member, so its studio actions are registered with the others). It never
// edits the document itself: library edits, assignments and the results of background jobs go
// through actions (the model's template commands underneath), so every gesture is one undo step.
//
// Studio actions registered here (docs/studio.md):
//   template-library [on|off]      the library window (T)
//   template-edit NAME             opens the template editor on a library entry
//   template-new [name=N]          opens the editor on a new 1 × 1.5 m window template
//   template-apply                 the editor's draft replaces its entry (or is added): one step
//   template-duplicate NAME [as=N] adds a copy of an entry
//   template-save NAME PATH        writes an entry as .offc (not an edit)
//   sculpt-view [on|off]           the sculpted model beside the façade (F4)
//   enhance-background …           the enhance pipeline (same arguments as enhance) off the UI
//                                  thread; the result is one undo step (Ctrl+Shift+E)
//   facade-split-background …      facade-split off the UI thread
//   task-wait / task-cancel        wait for / cancel the running job (scripts, the status bar)
//
// Threading: everything here runs on the UI thread except the job closures of BackgroundTasks,
// which only see copies.

#include "app/background_task.h"
#include "model/image.h"
#include "app/template_editor.h"
#include "model/actions/action_registry.h"

#include <memory>
#include <optional>
#include <string>

namespace fenestra {

class Studio;
namespace render {
class MeshPreviewRenderer;
class TextureTarget;
struct OrbitCamera;
}  // namespace render

/// The live value of a depth slider while it is dragged (not yet in the document).
struct DepthDrag {
    bool active = false;
    bool placements = true;      // true: the placements' weight; false: a library entry's weight
    std::string templateName;    // for !placements
    double value = 1.0;
};

class TemplateStudio {
public:
    TemplateStudio(ActionRegistry& actions, Studio& studio);
    ~TemplateStudio();
    TemplateStudio(const TemplateStudio&) = delete;
    TemplateStudio& operator=(const TemplateStudio&) = delete;

    /// Once per frame before the panels: collects a finished background job and applies it
    /// (action task-apply).
    void frame();
    /// ImGui: the library and editor windows, the templates over the façade view and the sculpt
    /// view's depth bar. Called inside the studio's ImGui frame.
    void drawUi();
    /// ImGui: the status bar's progress bar and Cancel button while a job runs.
    void statusBarItems();
    /// ImGui: entries of the main menu's Templates menu.
    void menuItems();
    /// The library window's content (also the "Templates" tab of the right column).
    void libraryContents();

    BackgroundTasks& tasks() { return m_tasks; }
    const DepthDrag& depthDrag() const { return m_drag; }
    /// What a depth slider does while it is dragged (tests call it directly): the sculpt view
    /// previews `drag.value`; nothing changes in the document until commitDrag().
    void setDepthDrag(const DepthDrag& drag);
    /// What releasing the slider does: the value becomes one undo step (template-shape-weight of
    /// the selected placed tiles or of all placed tiles; template-weight for a library entry).
    void commitDrag();
    bool libraryOpen() const { return m_libraryOpen; }
    bool editorOpen() const { return m_editorOpen; }
    TemplateDraft& draft() { return m_draft; }
    /// The editor preview as last drawn (tests: the render baseline). Empty without graphics.
    ImageRgb8 editorPreviewImage() const;
    /// Draws the editor preview now (normally done by drawUi); throws nothing, logs problems.
    void renderEditorPreview(int width, int height);
    /// Last time (ms) the editor preview mesh was built (sculpting the template into a block).
    double editorPreviewMs() const { return m_editorPreviewMs; }
    /// The editor's orbit camera (drag on the preview image rotates it).
    render::OrbitCamera& editorCamera();
    /// Which placed template is under the mouse in the façade view ("" if none), for the tooltip.
    const std::string& hoveredTemplate() const { return m_hoveredTemplate; }

private:
    void registerActions(ActionRegistry& r);
    void editorWindow();
    void facadeOverlay();
    void sculptDepthBar();
    void depthSlider(const char* label, bool placements, const std::string& name, double current, float width);
    double currentPlacementWeight() const;
    bool applyFinished(TaskOutcome outcome);
    void startJob(const std::string& actionId, const ActionArgs& args);

    Studio& m_studio;
    BackgroundTasks m_tasks;
    TaskApply m_pendingApply;  // consumed by the task-apply action
    std::string m_pendingLabel;

    bool m_libraryOpen = false;
    bool m_editorOpen = false;
    TemplateDraft m_draft;
    std::uint64_t m_draftVersion = 0;  // bumped by every draft edit (preview cache key)
    std::uint64_t m_previewBuilt = ~0ull;
    std::string m_previewProblem;
    double m_editorPreviewMs = 0.0;
    std::string m_selectedTemplate;
    std::string m_loadPath = "window.offc";
    std::string m_savePath;
    std::string m_newName;
    DepthDrag m_drag;
    bool m_dragHeld = false;      // a slider held the drag this frame
    bool m_dragExternal = false;  // setDepthDrag: held until commitDrag
    std::string m_hoveredTemplate;
    // Arch generator / rectangle parameters (template metres).
    float m_archX = 0, m_archY = 0, m_archW = 1.0f, m_archH = 1.5f;
    int m_archSegments = 8;
    float m_scaleW = 1.0f, m_scaleH = 1.0f;

    // GL objects, created on first use with the studio's context current (none without graphics).
    std::unique_ptr<render::MeshPreviewRenderer> m_previewRenderer;
    std::unique_ptr<render::TextureTarget> m_previewTarget;
    std::unique_ptr<render::OrbitCamera> m_editorCamera;
    bool m_previewFramed = false;
};

}  // namespace fenestra
