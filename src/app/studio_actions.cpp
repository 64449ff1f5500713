// The studio's own actions: tools, view, palette, help, save-as, quit, screenshot. They change view
// state only (never the document), so they are not undoable; they sit in the same registry as the
// model's, so menus, shortcuts, the palette and scripts reach them alike.
#include "app/facade_view.h"
#include "app/studio.h"

#include "algo/image.h"
#include "model/error.h"

namespace fenestra {

void registerStudioActions(ActionRegistry& r, Studio& st) {
    auto tool = [&r, &st](const char* id, const char* label, const char* key, Tool t, const char* help) {
        r.add({id, label, id, help, key, OpCategory::None, nullptr, [&st, t](Session&, const ActionArgs&) { st.setTool(t); }});
    };
    tool("tool-select", "Select tool", "S", Tool::Select,
         "Click selects (repeat climbs to the parent), Ctrl toggles, Ctrl+Alt selects by cluster id, Shift selects in sync; drag a split line to move it.");
    tool("tool-split-h", "Horizontal split tool", "H", Tool::SplitH, "Click splits the shape under the cursor by a horizontal line (synchronized in the active sync-group).");
    tool("tool-split-v", "Vertical split tool", "V", Tool::SplitV, "Click splits the shape under the cursor by a vertical line (synchronized in the active sync-group).");
    tool("tool-remove-line", "Remove split line tool", "R", Tool::RemoveLine, "Click a split line to remove it (its two shapes merge).");
    tool("tool-polygon", "Polygon tool", "P", Tool::Polygon, "Click the corners of a polygon in a leaf; Enter or double-click closes it, Esc cancels.");
    tool("tool-rectify", "Rectify tool", "Shift+R", Tool::Rectify,
         "Click the four corners of the façade (top-left, top-right, bottom-right, bottom-left) in a perspective photo: a rectified façade is added.");

    r.add({"view-fit", "Fit view", "view-fit", "Fits the façades into the view.", "F", OpCategory::None, nullptr, [&st](Session&, const ActionArgs&) {
               if (auto* v = dynamic_cast<FacadeView*>(st.view("Façade"))) v->fit();
               st.requestRedraw();
           }});
    r.add({"view-1to1", "Actual pixels", "view-1to1", "One screen pixel per image pixel.", "1", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs&) {
               if (auto* v = dynamic_cast<FacadeView*>(st.view("Façade"))) v->oneToOne();
           }});
    r.add({"view-zoom", "Zoom", "view-zoom factor=F", "Zooms the façade view about its centre.", "", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs& a) {
               if (auto* v = dynamic_cast<FacadeView*>(st.view("Façade"))) v->camera().zoom *= a.number("factor");
               st.requestRedraw();
           }});
    r.add({"view-preview", "Toggle 3-D preview", "view-preview [on|off]", "Shows or hides the 2.5-D preview beside the façade view.", "F3",
           OpCategory::None, nullptr, [&st](Session&, const ActionArgs& a) {
               if (a.positional.empty()) {
                   st.togglePreview();
               } else {
                   const bool on = a.positional[0] == "on";
                   if (on != (st.secondaryView() >= 0)) st.togglePreview();
               }
           }});
    r.add({"view-secondary", "Secondary view", "view-secondary NAME|none", "Shows a view (by name, e.g. \"3-D preview\") beside the façade view.", "",
           OpCategory::None, nullptr, [&st](Session&, const ActionArgs& a) {
               const std::string& n = a.word(0, "view name");
               if (n == "none") {
                   st.setSecondaryView(-1);
                   return;
               }
               for (std::size_t i = 0; i < st.views().size(); ++i)
                   if (st.views()[i]->name() == n) {
                       st.setSecondaryView(static_cast<int>(i));
                       return;
                   }
               throw InvalidArgumentError("no view named '" + n + "'");
           }});
    r.add({"fill", "Fill shapes by", "fill none|group|cluster|material|class", "Colours the leaves by group, cluster id, material or class.", "C",
           OpCategory::None, nullptr, [&st](Session&, const ActionArgs& a) {
               static const char* names[] = {"none", "group", "cluster", "material", "class"};
               if (a.positional.empty()) {
                   st.setFillMode((st.fillMode() + 1) % 5);
                   return;
               }
               for (int i = 0; i < 5; ++i)
                   if (a.positional[0] == names[i]) {
                       st.setFillMode(i);
                       return;
                   }
               throw InvalidArgumentError("fill " + a.positional[0] + ": expected none, group, cluster, material or class");
           }});
    r.add({"autosplit-params", "Auto-split parameters", "autosplit-params [dir=h|v] [k=K] [lambda=L] [mode=grid|paper|improved]",
           "Sets the tool-bar parameters that the A key uses (k=0: automatic, grid mode only).", "", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs& a) {
               AutoSplitSettings& p = st.autoSplit();
               if (a.has("dir")) p.direction = a.direction();
               p.k = a.integerOr("k", p.k);
               if (p.k < 0) throw InvalidArgumentError("k=" + std::to_string(p.k) + ": k must be >= 0 (0 = automatic)");
               p.lambda = float(a.numberOr("lambda", p.lambda));
               if (a.has("mode")) {
                   const std::string m = a.string("mode");
                   if (m == "paper") p.mode = 0;
                   else if (m == "improved") p.mode = 1;
                   else if (m == "grid") p.mode = 2;
                   else throw InvalidArgumentError("mode=" + m + ": expected grid, paper or improved");
               }
           }});
    // Ranked alternatives (docs/studio.md): A previews, N cycles, Enter (or A again) applies one undo step, Esc drops.
    r.add({"autosplit-preview", "Auto-split (preview)", "autosplit-preview",
           "Shows the automatic split of the selection with the tool-bar parameters without applying it; N shows the next-best alternative, "
           "Enter or A applies the one shown (one undo step), Esc drops it.",
           "A", OpCategory::None, [](const Session& s) { return !s.document().facades().empty(); }, [&st](Session&, const ActionArgs&) {
               if (st.autoSplitPreview()) {
                   st.acceptAutoSplitPreview();
               } else {
                   st.startAutoSplitPreview();
               }
           }});
    r.add({"autosplit-next", "Next auto-split alternative", "autosplit-next", "Shows the next-best ranked alternative of the auto-split preview.", "N",
           OpCategory::None, nullptr, [&st](Session&, const ActionArgs&) { st.nextAutoSplitAlternative(); }});
    r.add({"autosplit-accept", "Accept auto-split", "autosplit-accept", "Applies the auto-split alternative shown (one undo step).", "Enter",
           OpCategory::None, nullptr, [&st](Session&, const ActionArgs&) {
               if (st.autoSplitPreview()) st.acceptAutoSplitPreview();  // Enter also closes polygons: no error without a preview
           }});
    r.add({"autosplit-cancel", "Cancel auto-split preview", "autosplit-cancel", "Drops the auto-split preview; the document is unchanged.", "Esc",
           OpCategory::None, nullptr, [&st](Session&, const ActionArgs&) { st.cancelAutoSplitPreview(); }});
    r.add({"palette", "Command palette", "palette", "Lists every action; type to filter, Enter runs.", "Ctrl+P", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs&) { st.openPalette(); }});
    r.add({"help", "Keyboard shortcuts", "help", "Shows every tool and shortcut.", "F1", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs&) { st.toggleHelp(); }});
    r.add({"save-as", "Save as", "save-as PATH", "Saves the project to a new file.", "Ctrl+Shift+S", OpCategory::None, nullptr,
           [&st](Session& s, const ActionArgs& a) {
               ActionArgs b = a;
               b.positional = {a.word(0, "project path")};
               st.actions().find("save")->run(s, b);
           }});
    r.add({"open-file", "Open file", "open-file PATH", "Opens an image (new façade), a project, or a file a view accepts.", "", OpCategory::None,
           nullptr, [&st](Session&, const ActionArgs& a) {
               if (!st.openFile(a.filePath(a.word(0, "path")))) throw InvalidArgumentError("could not open " + a.positional[0]);
           }});
    r.add({"quit", "Quit", "quit", "Quits (asks first when there are unsaved changes).", "Ctrl+Q", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs&) { st.requestQuit(); }});
    r.add({"screenshot", "Screenshot", "screenshot PATH", "Writes the window image (UI and views) as a PNG.", "", OpCategory::None, nullptr,
           [&st](Session&, const ActionArgs& a) { saveImage(a.filePath(a.word(0, "PNG path")), st.renderOffscreen(3)); }});
}

}  // namespace fenestra
