// The studio side of issue 6: actions, per-frame job handling and the library/editor windows. The
// windows only read the document; every change is an action (the model's template commands).
#include "app/template_studio.h"

#include "app/facade_view.h"
#include "app/sculpt_view.h"
#include "app/studio.h"
#include "algo/template_actions.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/scan_layer_io.h"
#include "model/actions/action_progress.h"
#include "model/commands/template_commands.h"
#include "model/error.h"
#include "render/facade_renderer.h"
#include "render/mesh_preview_renderer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

namespace fenestra {
namespace {

// E1's document actions (src/algo/template_actions.cpp) that the windows call by id.
constexpr const char* kLoadAction = "template-load";
constexpr const char* kRemoveAction = "template-remove";
constexpr const char* kAssignAction = "template-assign";
constexpr const char* kFitAction = "fit-templates";
constexpr const char* kEnhanceAction = "enhance";
constexpr const char* kSplitAction = "facade-split";
constexpr const char* kTemplateWeightAction = "template-weight";
constexpr const char* kShapeWeightAction = "template-shape-weight";

std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

ImU32 templateColour(int index, float alpha) {
    const glm::vec4 c = render::categoryColor(static_cast<std::uint64_t>(std::max(index, 0)), alpha);
    return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a));
}

bool pointInPolygon(const std::vector<ImVec2>& poly, ImVec2 p) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        if ((poly[i].y > p.y) != (poly[j].y > p.y) && p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            in = !in;
    }
    return in;
}

/// Draws `mesh` fitted into [p0, p0 + size]: every face outlined, hole faces filled. Returns the
/// face under the mouse (-1 if none).
int drawThumbnail(ImDrawList* dl, const CodedPlanarMesh& mesh, ImVec2 p0, ImVec2 size, ImU32 colour, ImU32 fill) {
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(30, 30, 34, 255));
    const CodedPlanarMesh::Bounds b = mesh.bounds();
    if (!(b.width() > 0) || !(b.height() > 0)) return -1;
    const float pad = 4.0f;
    const double s = std::min((size.x - 2 * pad) / b.width(), (size.y - 2 * pad) / b.height());
    const double ox = p0.x + size.x * 0.5 - (b.x0 + b.width() * 0.5) * s, oy = p0.y + size.y * 0.5 + (b.y0 + b.height() * 0.5) * s;
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    int hovered = -1;
    std::vector<ImVec2> pts;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        pts.clear();
        for (int v : mesh.faces[f].vertices)
            if (v >= 0 && v < static_cast<int>(mesh.vertices.size()))
                pts.push_back(ImVec2(float(ox + mesh.vertices[static_cast<std::size_t>(v)].x * s), float(oy - mesh.vertices[static_cast<std::size_t>(v)].y * s)));
        if (pts.size() < 3) continue;
        // ImGui fills convex polygons only: right for the rectangles and arches templates are made
        // of; a concave hole face is filled approximately (a thumbnail, an overlay).
        if (mesh.isHoleFace(f)) dl->AddConvexPolyFilled(pts.data(), static_cast<int>(pts.size()), fill);
        dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), colour, ImDrawFlags_Closed, 1.5f);
        if (pointInPolygon(pts, mouse)) hovered = static_cast<int>(f);
    }
    return hovered;
}

// The shapes a placement-weight edit acts on: those named, else the selection's shapes that carry
// a template, else every placed shape of the document.
std::vector<NodeId> placementTargets(const Session& s, const ActionArgs& a) {
    const Document& doc = s.document();
    std::vector<NodeId> nodes;
    if (!a.positional.empty()) return a.shapesOrSelection(s);
    for (NodeId n : s.selection())
        if (doc.tree().contains(n) && doc.tree().shape(n).attributes.templateAssignment) nodes.push_back(n);
    if (!nodes.empty()) return nodes;
    doc.tree().forEach([&](const Shape& sh) {
        if (sh.attributes.templateAssignment) nodes.push_back(sh.id);
    });
    if (nodes.empty()) throw InvalidStateError("no shape has a template: assign or fit templates first");
    return nodes;
}

// The result of a job that ran an action on a copy of the document: the copy's final state
// replaces the document (and back on undo). One command, so one undo step with the action's label.
// Revisions only grow, so caches keyed by them never see an old number again.
class ReplaceDocumentState : public Command {
public:
    ReplaceDocumentState(Document before, Document after, std::string label)
        : m_before(std::move(before)), m_after(std::move(after)), m_label(std::move(label)) {}
    void execute(Document& doc) override { assign(doc, m_after); }
    void undo(Document& doc) override { assign(doc, m_before); }
    std::string label() const override { return m_label; }
    std::size_t memoryBytes() const override {
        return sizeof(*this) + 2 * (m_after.tree().size() * sizeof(Shape) + m_after.templates().size() * 512);
    }

private:
    static void assign(Document& doc, const Document& state) {
        const std::uint64_t revision = doc.revision();
        doc = state;
        while (doc.revision() <= revision) doc.touch();
    }
    Document m_before, m_after;
    std::string m_label;
};

}  // namespace

TemplateStudio::TemplateStudio(ActionRegistry& actions, Studio& studio) : m_studio(studio) {
    registerActions(actions);
    // The template actions read .offc and write meshes through this hook (algo does not link io).
    installTemplateFileIo({[](const std::string& p) { return readCodedMesh(p); }, writeDetailedModel});
    // Redraw when the worker has news: an empty event wakes glfwWaitEvents (thread-safe in GLFW).
    m_tasks.setWakeUp([] { glfwPostEmptyEvent(); });
}

TemplateStudio::~TemplateStudio() = default;

render::OrbitCamera& TemplateStudio::editorCamera() {
    if (!m_editorCamera) m_editorCamera = std::make_unique<render::OrbitCamera>();
    return *m_editorCamera;
}

// ---- actions ----------------------------------------------------------------------------------

void TemplateStudio::registerActions(ActionRegistry& r) {
    Studio& st = m_studio;
    r.add({"template-library", "Template library", "template-library [on|off]",
           "Shows or hides the template library: the document's coded planar meshes, load/edit/assign/fit.", "T", OpCategory::None, nullptr,
           [this](Session&, const ActionArgs& a) {
               m_libraryOpen = a.positional.empty() ? !m_libraryOpen : a.positional[0] == "on";
               m_studio.requestRedraw();
           }});
    r.add({"template-edit", "Edit template", "template-edit NAME", "Opens the template editor on a library entry.", "", OpCategory::None, nullptr,
           [this](Session& s, const ActionArgs& a) {
               const TemplateEntry& e = s.document().templates().get(a.word(0, "template name"));
               m_draft = TemplateDraft(e.mesh, e.name());
               const CodedPlanarMesh::Bounds b = e.mesh.bounds();
               m_scaleW = float(b.width());
               m_scaleH = float(b.height());
               ++m_draftVersion;
               m_previewFramed = false;
               m_editorOpen = true;
               m_studio.requestRedraw();
           }});
    r.add({"template-new", "New template", "template-new [name=N]", "Opens the template editor on a new 1 × 1.5 m window template (Apply adds it).", "",
           OpCategory::None, nullptr, [this](Session& s, const ActionArgs& a) {
               std::string name = a.stringOr("name", "");
               for (int i = 1; name.empty(); ++i)
                   if (!s.document().templates().find("T" + std::to_string(i))) name = "T" + std::to_string(i);
               m_draft = TemplateDraft(rectangleTemplate(name, 1.0, 1.5, {{SculptOp::Difference, 0.5, 0.0, SculptDirection::Into}}));
               m_scaleW = 1.0f;
               m_scaleH = 1.5f;
               ++m_draftVersion;
               m_previewFramed = false;
               m_editorOpen = true;
           }});
    r.add({"template-apply", "Apply template edit", "template-apply",
           "The template editor's draft replaces its library entry (or is added as a new one): one undo step.", "", OpCategory::Attribute,
           [this](const Session&) { return m_editorOpen; }, [this](Session& s, const ActionArgs&) {
               const TemplateLibrary& lib = s.document().templates();
               const std::string& old = m_draft.libraryName();
               TemplateEntry e;
               e.mesh = m_draft.result();  // throws the draft's problem
               if (!old.empty() && lib.find(old)) {
                   e.weight = lib.get(old).weight;
                   replaceTemplate(s.undoStack(), old, e);
               } else {
                   addTemplate(s.undoStack(), e);
               }
               m_draft.setLibraryName(e.name());
           }});
    r.add({"template-duplicate", "Duplicate template", "template-duplicate NAME [as=NEW]", "Adds a copy of a library entry (named NAME-copy unless as= is given).",
           "", OpCategory::Attribute, nullptr, [](Session& s, const ActionArgs& a) {
               const TemplateEntry& e = s.document().templates().get(a.word(0, "template name"));
               TemplateEntry copy = e;
               copy.mesh.name = a.stringOr("as", "");
               for (int i = 1; copy.mesh.name.empty(); ++i) {
                   const std::string n = e.name() + (i == 1 ? "-copy" : "-copy" + std::to_string(i));
                   if (!s.document().templates().find(n)) copy.mesh.name = n;
               }
               addTemplate(s.undoStack(), copy);
           }});
    r.add({"template-save", "Save template as .offc", "template-save NAME PATH", "Writes a library entry as an .offc file (Fig. 13).", "",
           OpCategory::None, nullptr, [](Session& s, const ActionArgs& a) {
               const TemplateEntry& e = s.document().templates().get(a.word(0, "template name"));
               writeCodedMesh(a.filePath(a.word(1, ".offc path")), e.mesh);
           }});
    r.add({"sculpt-view", "Show sculpted model", "sculpt-view [on|off]", "Shows the sculpted 3-D model (coarse model + placed templates) beside the façade.",
           "F4", OpCategory::None, nullptr, [&st](Session&, const ActionArgs& a) {
               const bool on = a.positional.empty() || a.positional[0] != "off";
               int index = -1;
               for (std::size_t i = 0; i < st.views().size(); ++i)
                   if (st.views()[i]->name() == SculptView::kName) index = static_cast<int>(i);
               const bool shown = index >= 0 && st.secondaryView() == index;
               if (a.positional.empty() ? shown : !on)
                   st.setSecondaryView(-1);
               else if (index >= 0)
                   st.setSecondaryView(index);
           }});
    r.add({"enhance-background", "Enhance (background)", "enhance-background [arguments of enhance]",
           "Runs the enhance pipeline (mapping, splitting, fitting, sculpting) off the UI thread with a progress bar; its result is one undo step.",
           "Ctrl+Shift+E", OpCategory::Split, nullptr, [this](Session&, const ActionArgs& a) { startJob(kEnhanceAction, a); }});
    r.add({"facade-split-background", "Split scanned façades (background)", "facade-split-background [arguments of facade-split]",
           "Runs facade-split off the UI thread with a progress bar; its result is one undo step.", "", OpCategory::Split, nullptr,
           [this](Session&, const ActionArgs& a) { startJob(kSplitAction, a); }});
    r.add({"task-apply", "Apply background result", "task-apply", "Applies the finished background job's result (the studio does this by itself).", "",
           OpCategory::Split, [this](const Session&) { return static_cast<bool>(m_pendingApply); }, [this](Session& s, const ActionArgs&) {
               TaskApply apply = std::move(m_pendingApply);
               m_pendingApply = nullptr;
               apply(s);
           }});
    r.add({"task-wait", "Wait for background job", "task-wait", "Blocks until the running background job ends and applies its result (scripts).", "",
           OpCategory::None, nullptr, [this](Session&, const ActionArgs&) {
               m_tasks.wait();
               if (auto out = m_tasks.poll()) {
                   // A script must fail loudly when the job failed or its result did not apply.
                   if (!applyFinished(std::move(*out))) throw InvalidStateError(m_studio.logEntries().back().text);
               }
           }});
    r.add({"task-cancel", "Cancel background job", "task-cancel", "Asks the running background job to stop; nothing of it is applied.", "",
           OpCategory::None, nullptr, [this](Session&, const ActionArgs&) { m_tasks.cancel(); }});
}

}  // namespace fenestra

namespace fenestra {

// ---- background jobs --------------------------------------------------------------------------

void TemplateStudio::startJob(const std::string& actionId, const ActionArgs& args) {
    const Action* action = m_studio.actions().find(actionId);
    if (!action) throw InvalidStateError("'" + actionId + "' is not available in this build");
    if (m_tasks.busy()) throw InvalidStateError("'" + m_tasks.label() + "' is still running: wait for it or cancel it (status bar)");
    const Session& s = m_studio.session();
    if (action->enabled && !action->enabled(s)) throw InvalidStateError("'" + actionId + "' does not apply now (" + action->help + ")");
    // Copied here, on the UI thread: the worker owns its copy and never sees the live session.
    // Point clouds and meshes are shared immutable data, so this costs the shape trees and states.
    auto before = std::make_shared<Document>(s.document());
    const std::string project = s.projectPath();
    const Selection selection = s.selection();
    const GroupId sync = s.activeSyncGroup();
    const std::uint64_t revision = s.document().revision();
    const ActionRegistry* registry = &m_studio.actions();
    ActionArgs jobArgs = args;
    if (actionId == kEnhanceAction && !jobArgs.has("out")) {
        // The menu and Ctrl+Shift+E give no arguments: the detailed mesh goes beside the project.
        namespace fs = std::filesystem;
        const fs::path dir = !project.empty() ? fs::path(project).parent_path() : fs::current_path();
        jobArgs.named["out"] = (dir / (project.empty() ? std::string("detailed.obj") : fs::path(project).stem().string() + "_detailed.obj")).string();
    }
    m_tasks.start(action->label, [=](TaskProgress& progress) -> TaskApply {
        progress.report(0.0, "running " + actionId);
        Session copy;
        copy.replaceDocument(std::make_unique<Document>(*before), project);
        copy.setSelection(selection);
        if (sync != kNoGroup) copy.setActiveSyncGroup(sync);
        const std::size_t steps = copy.undoStack().size();
        // Actions that report stages move the bar; Cancel takes effect at the next stage boundary.
        const ScopedActionProgress listen([&progress](double fraction, const std::string& stage) {
            progress.checkCancelled();
            progress.report(fraction, stage);
        });
        registry->run(copy, actionId, jobArgs);
        progress.checkCancelled();
        progress.report(1.0, "done");
        if (copy.undoStack().size() == steps) return [](Session&) {};  // the action changed nothing
        auto after = std::make_shared<Document>(copy.document());
        const std::string label = copy.undoStack().undoLabel();
        const Selection newSelection = copy.selection();
        return [=](Session& live) {
            if (live.document().revision() != revision)
                throw InvalidStateError("the document changed while '" + actionId + "' ran in the background; nothing was applied — run it again");
            live.undoStack().push(std::make_unique<ReplaceDocumentState>(*before, *after, label));
            live.setSelection(newSelection);
        };
    });
    m_studio.log(LogEntry::Info, action->label + " started in the background");
}

bool TemplateStudio::applyFinished(TaskOutcome out) {
    bool ok = true;
    char took[64];
    std::snprintf(took, sizeof took, " (%.2f s)", out.seconds);
    switch (out.status) {
        case TaskOutcome::Status::Finished:
            m_pendingApply = std::move(out.apply);
            ok = m_studio.runAction("task-apply");
            if (ok) m_studio.log(LogEntry::Info, out.label + " finished" + took);
            m_pendingApply = nullptr;
            break;
        case TaskOutcome::Status::Cancelled: m_studio.log(LogEntry::Info, out.label + " cancelled; nothing changed" + std::string(took)); break;
        case TaskOutcome::Status::Failed:
            m_studio.log(LogEntry::Error, out.label + ": " + out.error);
            ok = false;
            break;
    }
    m_studio.requestRedraw();
    return ok;
}

void TemplateStudio::frame() {
    m_dragHeld = false;
    if (auto out = m_tasks.poll()) applyFinished(std::move(*out));
}

void TemplateStudio::statusBarItems() {
    if (!m_tasks.busy()) return;
    char overlay[160];
    std::snprintf(overlay, sizeof overlay, "%s: %s %.1f s", m_tasks.label().c_str(), m_tasks.stage().c_str(), m_tasks.elapsedSeconds());
    // Jobs that cannot measure their progress report 0 until the end: show a moving bar instead.
    float f = float(m_tasks.fraction());
    if (f <= 0.0f) f = float(std::fmod(m_tasks.elapsedSeconds() * 0.4, 1.0));
    ImGui::ProgressBar(f, ImVec2(260, 0), overlay);
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) m_studio.runAction("task-cancel");
    ImGui::SameLine();
}

void TemplateStudio::menuItems() {
    auto item = [this](const char* id) {
        const Action* a = m_studio.actions().find(id);
        if (!a) return;
        const bool enabled = !a->enabled || a->enabled(m_studio.session());
        if (ImGui::MenuItem(a->label.c_str(), a->shortcut.empty() ? nullptr : a->shortcut.c_str(), false, enabled)) m_studio.invoke(id);
        if (ImGui::IsItemHovered() && !a->help.empty()) ImGui::SetTooltip("%s", a->help.c_str());
    };
    item("template-library");
    item("template-new");
    item(kFitAction);
    ImGui::Separator();
    item("sculpt-view");
    item("enhance-background");
    item("facade-split-background");
    if (m_tasks.busy()) item("task-cancel");
}

// ---- windows ------------------------------------------------------------------------------

void TemplateStudio::depthSlider(const char* label, bool placements, const std::string& name, double current, float width) {
    const bool mine = m_drag.active && m_drag.placements == placements && m_drag.templateName == name;
    float v = float(mine ? m_drag.value : current);
    ImGui::SetNextItemWidth(width);
    if (ImGui::SliderFloat(label, &v, 0.1f, 3.0f, "%.2f")) {
        m_drag = {true, placements, name, double(v)};
        m_studio.requestRedraw();
    }
    if (ImGui::IsItemActive() && m_drag.active && m_drag.placements == placements && m_drag.templateName == name) m_dragHeld = true;
}

double TemplateStudio::currentPlacementWeight() const {
    const Session& s = m_studio.session();
    for (NodeId n : s.selection())
        if (s.document().tree().contains(n))
            if (const auto& a = s.document().tree().shape(n).attributes.templateAssignment) return a->weight;
    double w = 1.0;
    bool found = false;
    s.document().tree().forEach([&](const Shape& sh) {
        if (!found && sh.attributes.templateAssignment) {
            w = sh.attributes.templateAssignment->weight;
            found = true;
        }
    });
    return w;
}

void TemplateStudio::setDepthDrag(const DepthDrag& drag) {
    m_drag = drag;
    m_drag.active = true;
    m_dragExternal = true;
    m_studio.requestRedraw();
}

void TemplateStudio::commitDrag() {
    m_dragExternal = false;
    if (!m_drag.active) return;
    const DepthDrag d = m_drag;
    m_drag = {};
    const Session& s = m_studio.session();
    if (!d.placements) {
        // The library entry's weight (E1's template-weight): one undo step.
        const TemplateEntry* e = s.document().templates().find(d.templateName);
        if (!e || std::abs(e->weight - d.value) < 1e-12) return;
        m_studio.runAction(kTemplateWeightAction, ActionArgs{{d.templateName, num(d.value)}, {}, {}});
        return;
    }
    // The placements' weight (template-shape-weight) of the selected placed tiles, else of all.
    ActionArgs a;
    a.named["weight"] = num(d.value);
    try {
        for (NodeId n : placementTargets(s, ActionArgs{})) a.positional.push_back(s.document().pathOf(n));
    } catch (const Error& e) {
        m_studio.log(LogEntry::Error, e.what());
        return;
    }
    m_studio.runAction(kShapeWeightAction, a);
}

void TemplateStudio::drawUi() {
    facadeOverlay();
    sculptDepthBar();
    if (m_libraryOpen) {
        ImGui::SetNextWindowSize(ImVec2(380, 560), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowPos(ImVec2(290, 100), ImGuiCond_FirstUseEver);
        if (ImGui::Begin("Template library (T)", &m_libraryOpen)) libraryContents();
        ImGui::End();
    }
    if (m_editorOpen) editorWindow();
    // A drag ends when no slider holds it any more (released, or its window closed): one step.
    if (m_drag.active && !m_dragHeld && !m_dragExternal) commitDrag();
}

void TemplateStudio::libraryContents() {
    Session& s = m_studio.session();
    const Document& doc = s.document();
    const TemplateLibrary& lib = doc.templates();
    if (ImGui::Button("Load .offc...")) m_studio.invoke("open-file");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("A coded planar mesh (.offc, Fig. 13); also by drag and drop or `fenestra FILE.offc`");
    ImGui::SameLine();
    if (ImGui::Button("New")) m_studio.runAction("template-new");
    ImGui::SameLine();
    if (ImGui::Button("Fit templates") && m_studio.actions().find(kFitAction)) m_studio.runAction(kFitAction);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Fits every library template to every tile (Fscore, Eq. 5) and regularises the layout (Eq. 8): one undo step");
    if (lib.empty()) ImGui::TextWrapped("The library is empty: load the .offc templates of assets/templates/ or create one with New.");
    const bool haveSelection = !s.selection().empty();
    for (std::size_t i = 0; i < lib.size(); ++i) {
        const TemplateEntry& e = lib.all()[i];
        ImGui::PushID(static_cast<int>(i));
        ImGui::Separator();
        const ImVec2 p0 = ImGui::GetCursorScreenPos();
        const ImVec2 size(72, 72);
        ImGui::InvisibleButton("thumb", size);
        const bool thumbHovered = ImGui::IsItemHovered();
        if (ImGui::IsItemClicked()) m_selectedTemplate = e.name();
        const int face = drawThumbnail(ImGui::GetWindowDrawList(), e.mesh, p0, size, templateColour(static_cast<int>(i), 1.0f),
                                       templateColour(static_cast<int>(i), 0.35f));
        if (thumbHovered) {
            if (face >= 0)
                ImGui::SetTooltip("face %d%s: %s", face, e.mesh.isHoleFace(static_cast<std::size_t>(face)) ? " (hole)" : "",
                                  formatFaceCodes(e.mesh.faces[static_cast<std::size_t>(face)].codes).c_str());
            else
                ImGui::SetTooltip("%s: %zu faces, %zu vertices", e.name().c_str(), e.mesh.faces.size(), e.mesh.vertices.size());
        }
        ImGui::SameLine();
        ImGui::BeginGroup();
        const CodedPlanarMesh::Bounds b = e.mesh.bounds();
        const std::size_t used = doc.shapesUsingTemplate(e.name()).size();
        if (e.name() == m_selectedTemplate)
            ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.3f, 1.0f), "%s", e.name().c_str());
        else
            ImGui::TextUnformatted(e.name().c_str());
        ImGui::SameLine();
        ImGui::TextDisabled("%.2f x %.2f m, %zu face%s, %zu placed", b.width(), b.height(), e.mesh.faces.size(), e.mesh.faces.size() == 1 ? "" : "s", used);
        if (ImGui::SmallButton("Edit")) m_studio.runAction("template-edit", ActionArgs{{e.name()}, {}, {}});
        ImGui::SameLine();
        if (ImGui::SmallButton("Duplicate")) m_studio.runAction("template-duplicate", ActionArgs{{e.name()}, {}, {}});
        ImGui::SameLine();
        if (ImGui::SmallButton("Save...")) {
            m_selectedTemplate = e.name();
            m_savePath = e.name() + ".offc";
            ImGui::OpenPopup("save");
        }
        ImGui::SameLine();
        if (ImGui::SmallButton("Remove")) {
            ActionArgs a{{e.name()}, {}, {}};
            if (used) a.named["clear"] = "1";
            m_studio.runAction(kRemoveAction, a);
        }
        if (ImGui::IsItemHovered() && used) ImGui::SetTooltip("Also clears its %zu placement(s), in the same undo step", used);
        if (!haveSelection) ImGui::BeginDisabled();
        if (ImGui::SmallButton("Assign to selection")) m_studio.runAction(kAssignAction, ActionArgs{{}, {{"template", e.name()}}, {}});
        if (!haveSelection) ImGui::EndDisabled();
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
            ImGui::SetTooltip("Places %s in the selected tiles (in the active sync-group: in the same tile of every member); one undo step", e.name().c_str());
        // The entry's depth weight: live while dragged (the sculpt view previews it), one step on release.
        depthSlider("depth weight", false, e.name(), e.weight, 150);
        ImGui::EndGroup();
        if (ImGui::BeginPopup("save")) {
            ImGui::TextUnformatted(("Save " + e.name() + " as .offc").c_str());
            ImGui::SetNextItemWidth(300);
            const bool enter = ImGui::InputText("##path", &m_savePath, ImGuiInputTextFlags_EnterReturnsTrue);
            if ((ImGui::Button("Save") || enter) && !m_savePath.empty()) {
                if (m_studio.runAction("template-save", ActionArgs{{e.name(), m_savePath}, {}, {}})) m_studio.log(LogEntry::Info, "wrote " + m_savePath);
                ImGui::CloseCurrentPopup();
            }
            ImGui::SameLine();
            if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
            ImGui::EndPopup();
        }
        ImGui::PopID();
    }
    ImGui::Separator();
    // The placements' common depth weight (global depth scale of the live preview).
    ImGui::TextUnformatted("Placements");
    ImGui::SameLine();
    ImGui::TextDisabled(haveSelection ? "(selected tiles)" : "(all placed tiles)");
    depthSlider("depth scale", true, {}, currentPlacementWeight(), 200);
    if (ImGui::Button("Show sculpted model (F4)")) m_studio.runAction("sculpt-view", ActionArgs{{"on"}, {}, {}});
    ImGui::SameLine();
    if (m_tasks.busy()) ImGui::BeginDisabled();
    if (ImGui::Button("Enhance (Ctrl+Shift+E)")) m_studio.invoke("enhance-background");
    if (m_tasks.busy()) ImGui::EndDisabled();
}

// ---- template editor --------------------------------------------------------------------------

void TemplateStudio::editorWindow() {
    ImGui::SetNextWindowSize(ImVec2(720, 560), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowPos(ImVec2(300, 120), ImGuiCond_FirstUseEver);
    const std::string title = "Template editor: " + (m_draft.libraryName().empty() ? m_draft.mesh().name + " (new)" : m_draft.libraryName()) + "###tpleditor";
    if (!ImGui::Begin(title.c_str(), &m_editorOpen)) {
        ImGui::End();
        return;
    }
    CodedPlanarMesh& mesh = m_draft.mesh();
    bool changed = false;
    ImGui::BeginChild("form", ImVec2(400, 0));
    ImGui::SetNextItemWidth(160);
    changed |= ImGui::InputText("name", &mesh.name);
    const CodedPlanarMesh::Bounds b = mesh.bounds();
    ImGui::Text("bounds %.3f x %.3f m", b.width(), b.height());
    ImGui::SetNextItemWidth(90);
    ImGui::InputFloat("w", &m_scaleW, 0, 0, "%.3f");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::InputFloat("h", &m_scaleH, 0, 0, "%.3f");
    ImGui::SameLine();
    if (ImGui::Button("Scale to")) {
        try {
            m_draft.scaleTo(m_scaleW, m_scaleH);
            changed = true;
        } catch (const Error& e) {
            m_studio.log(LogEntry::Error, e.what());
        }
    }
    ImGui::Separator();
    int removeFace = -1;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        ImGui::PushID(static_cast<int>(f));
        const bool open = ImGui::TreeNodeEx("face", ImGuiTreeNodeFlags_DefaultOpen, "face %zu (%zu vertices)%s", f, mesh.faces[f].vertices.size(),
                                            mesh.isHoleFace(f) ? "  hole" : "");
        if (open) {
            std::string text = m_draft.codeText(f);
            ImGui::SetNextItemWidth(300);
            const FaceCodeStatus& st0 = m_draft.status(f);
            if (!st0.ok) ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0.45f, 0.12f, 0.12f, 1.0f));
            if (ImGui::InputText("codes", &text)) {
                m_draft.setCodeText(f, text);
                changed = true;
            }
            if (!st0.ok) ImGui::PopStyleColor();
            const FaceCodeStatus& st = m_draft.status(f);
            if (!st.ok) {
                // The error inline, with a caret under the offending column.
                if (st.column > 0) ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.45f, 1.0f), "%s^", std::string(static_cast<std::size_t>(st.column - 1), ' ').c_str());
                ImGui::PushTextWrapPos(ImGui::GetCursorPos().x + 380);
                ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.45f, 1.0f), "%s", st.message.c_str());
                ImGui::PopTextWrapPos();
            }
            for (std::size_t k = 0; k < mesh.faces[f].vertices.size(); ++k) {
                const int vi = mesh.faces[f].vertices[k];
                if (vi < 0 || vi >= static_cast<int>(mesh.vertices.size())) continue;
                float xy[2] = {float(mesh.vertices[static_cast<std::size_t>(vi)].x), float(mesh.vertices[static_cast<std::size_t>(vi)].y)};
                ImGui::PushID(static_cast<int>(k));
                ImGui::SetNextItemWidth(200);
                char label[24];
                std::snprintf(label, sizeof label, "v%d", vi);
                if (ImGui::InputFloat2(label, xy, "%.3f")) {
                    try {
                        m_draft.setVertex(static_cast<std::size_t>(vi), {xy[0], xy[1]});
                        changed = true;
                    } catch (const Error& e) {
                        m_studio.log(LogEntry::Error, e.what());
                    }
                }
                ImGui::PopID();
            }
            if (ImGui::SmallButton("remove face")) removeFace = static_cast<int>(f);
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
    if (removeFace >= 0 && mesh.faces.size() > 1) {
        m_draft.removeFace(static_cast<std::size_t>(removeFace));
        changed = true;
    }
    ImGui::Separator();
    ImGui::TextUnformatted("Add a face (template metres)");
    ImGui::SetNextItemWidth(180);
    ImGui::InputFloat2("corner x, y", &m_archX, "%.3f");
    ImGui::SetNextItemWidth(180);
    ImGui::InputFloat2("width, height", &m_archW, "%.3f");
    if (ImGui::Button("Add rectangle")) {
        try {
            m_draft.addRectangle(m_archX, m_archY, m_archW, m_archH);
            changed = true;
        } catch (const Error& e) {
            m_studio.log(LogEntry::Error, e.what());
        }
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::InputInt("segments", &m_archSegments);
    m_archSegments = std::clamp(m_archSegments, 2, 64);
    ImGui::SameLine();
    if (ImGui::Button("Add arch")) {
        try {
            m_draft.addArch(m_archX, m_archY, m_archW, m_archH, m_archSegments);
            changed = true;
        } catch (const Error& e) {
            m_studio.log(LogEntry::Error, e.what());
        }
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("A rectangle topped by a half circle of diameter w, as one polygon face of %d arc segments", m_archSegments);
    ImGui::Separator();
    const std::optional<std::string> problem = m_draft.problem();
    if (problem) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPos().x + 380);
        ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.45f, 1.0f), "%s", problem->c_str());
        ImGui::PopTextWrapPos();
        ImGui::BeginDisabled();
    }
    if (ImGui::Button(m_draft.libraryName().empty() ? "Add to library" : "Apply")) m_studio.runAction("template-apply");
    if (problem) ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Close")) m_editorOpen = false;
    ImGui::EndChild();
    if (changed) ++m_draftVersion;

    ImGui::SameLine();
    ImGui::BeginChild("preview", ImVec2(0, 0));
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const int pw = std::max(64, int(avail.x)), ph = std::max(64, int(std::min(avail.y - 40, avail.x * 1.2f)));
    renderEditorPreview(pw, ph);
    if (m_previewTarget) {
        // GL textures are bottom-up: flip v.
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(m_previewTarget->texture())), ImVec2(float(pw), float(ph)), ImVec2(0, 1),
                     ImVec2(1, 0));
        if (ImGui::IsItemHovered() && ImGui::IsMouseDragging(0)) {
            const ImVec2 d = ImGui::GetIO().MouseDelta;
            editorCamera().orbit(-d.x * 0.01f, d.y * 0.01f);
            m_studio.requestRedraw();
        }
        if (ImGui::IsItemHovered() && ImGui::GetIO().MouseWheel != 0) {
            editorCamera().dolly(float(std::pow(0.88, ImGui::GetIO().MouseWheel)));
            m_studio.requestRedraw();
        }
        if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) m_previewFramed = false;
    }
    if (!m_previewProblem.empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.45f, 1.0f), "%s", m_previewProblem.c_str());
        ImGui::PopTextWrapPos();
    } else {
        ImGui::TextDisabled("sculpted in %.1f ms; drag rotates, wheel zooms", m_editorPreviewMs);
    }
    ImGui::EndChild();
    ImGui::End();
}

void TemplateStudio::renderEditorPreview(int width, int height) {
    try {
        if (!m_previewRenderer) {
            m_previewRenderer = std::make_unique<render::MeshPreviewRenderer>();
            m_previewTarget = std::make_unique<render::TextureTarget>(width, height);
        }
        m_previewTarget->resize(width, height);
        if (m_previewBuilt != m_draftVersion) {
            m_previewBuilt = m_draftVersion;
            // The last valid state stays on screen while the draft does not parse.
            if (auto p = m_draft.problem()) {
                m_previewProblem = *p;
            } else {
                const auto t0 = std::chrono::steady_clock::now();
                const Mesh block = templateBlockMesh(m_draft.mesh());
                m_editorPreviewMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
                m_previewRenderer->setMesh(block, m_draftVersion);
                m_previewProblem.clear();
            }
        }
        if (!m_previewFramed && m_previewRenderer->hasMesh()) {
            m_previewRenderer->frame(editorCamera(), float(width) / float(height));
            m_previewFramed = true;
        }
        m_previewTarget->begin({0.20f, 0.22f, 0.26f, 1.0f});
        m_previewRenderer->draw(editorCamera(), {0, 0, width, height});
        m_previewTarget->end();
    } catch (const std::exception& e) {
        m_previewProblem = e.what();
    }
}

ImageRgb8 TemplateStudio::editorPreviewImage() const { return m_previewTarget ? m_previewTarget->readPixels() : ImageRgb8(); }

// ---- the façade view's template overlay -----------------------------------------------------------

void TemplateStudio::facadeOverlay() {
    m_hoveredTemplate.clear();
    auto* view = dynamic_cast<FacadeView*>(m_studio.views().empty() ? nullptr : m_studio.views()[0].get());
    const Document& doc = m_studio.session().document();
    if (!view || doc.templates().empty()) return;
    const render::ViewRect rect = m_studio.layout().primary;
    const render::Camera2D& cam = view->camera();
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    dl->PushClipRect(ImVec2(float(rect.x), float(rect.y)), ImVec2(float(rect.x + rect.width), float(rect.y + rect.height)), true);
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const bool mouseInView = rect.contains(mouse.x, mouse.y) && !ImGui::GetIO().WantCaptureMouse;
    std::string tooltip;
    std::vector<ImVec2> pts;
    for (std::size_t fi = 0; fi < doc.facades().size(); ++fi) {
        const Facade& f = doc.facades()[fi];
        const double ox = render::FacadeRenderer::layoutOffset(doc, static_cast<int>(fi));
        const double mpu = f.metresPerUnit > 0 ? f.metresPerUnit : 0.01;
        std::vector<NodeId> stack{f.root};
        while (!stack.empty()) {
            const Shape& s = doc.tree().shape(stack.back());
            stack.pop_back();
            for (NodeId c : s.children) stack.push_back(c);
            if (!s.attributes.templateAssignment) continue;
            const TemplateAssignment& a = *s.attributes.templateAssignment;
            const int index = doc.templates().indexOf(a.name);
            if (index < 0) continue;
            const CodedPlanarMesh& m = doc.templates().all()[static_cast<std::size_t>(index)].mesh;
            // Template metres (y up) from the assignment's origin (façade units, y down).
            const double x0 = s.rect.x + a.offset.x + ox, y0 = s.rect.y + a.offset.y;
            auto screen = [&](Vec2 q) {
                const Vec2 p = cam.toScreen({x0 + q.x / mpu, y0 - q.y / mpu}, rect);
                return ImVec2(float(p.x), float(p.y));
            };
            const ImU32 line = templateColour(index, 0.95f), fill = templateColour(index, 0.22f);
            bool hovered = false;
            for (std::size_t fc = 0; fc < m.faces.size(); ++fc) {
                pts.clear();
                for (int v : m.faces[fc].vertices) pts.push_back(screen(m.vertices[static_cast<std::size_t>(v)]));
                if (pts.size() < 3) continue;
                if (m.isHoleFace(fc)) dl->AddConvexPolyFilled(pts.data(), static_cast<int>(pts.size()), fill);
                dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), line, ImDrawFlags_Closed, 2.0f);
                hovered = hovered || (mouseInView && pointInPolygon(pts, mouse));
            }
            if (hovered) {
                m_hoveredTemplate = a.name;
                char buf[200];
                std::snprintf(buf, sizeof buf, "%s on %s, weight %.2f%s", a.name.c_str(), doc.pathOf(s.id).c_str(), a.weight,
                              a.score ? (", Fscore " + num(*a.score)).c_str() : " (assigned by hand)");
                tooltip = buf;
            }
        }
    }
    dl->PopClipRect();
    if (!tooltip.empty()) ImGui::SetTooltip("%s", tooltip.c_str());
}

// ---- the sculpt view's depth bar ------------------------------------------------------------------

void TemplateStudio::sculptDepthBar() {
    const int index = m_studio.secondaryView();
    if (index <= 0 || index >= static_cast<int>(m_studio.views().size())) return;
    auto* view = dynamic_cast<SculptView*>(m_studio.views()[static_cast<std::size_t>(index)].get());
    if (!view) return;
    const render::ViewRect r = m_studio.layout().secondary;
    ImGui::SetNextWindowPos(ImVec2(float(r.x + 6), float(r.y + 6)));
    ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(float(std::max(60, r.width - 12)), 80.0f));
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("##sculptbar", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                     ImGuiWindowFlags_NoFocusOnAppearing);
    depthSlider("depth", true, {}, currentPlacementWeight(), 160);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Depth weight of the placements (selected tiles, or all): live preview while dragging, one undo step on release");
    ImGui::SameLine();
    ImGui::TextDisabled("%s", view->statusText().c_str());
    ImGui::End();
}

}  // namespace fenestra
