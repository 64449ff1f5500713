// The model-only actions. Each `run` is one gesture: it calls one function of editing.h (one
// transaction, one undo step) or changes only view state (selection).

#include "model/actions/action_registry.h"

#include "model/error.h"
#include "model/project_file.h"


namespace fenestra {
namespace {

bool hasDocument(const Session& s) { return !s.document().facades().empty(); }

NodeId singleShape(const Session& s, const ActionArgs& a) {
    const auto shapes = a.shapesOrSelection(s);
    if (shapes.size() != 1) throw InvalidArgumentError("this needs exactly one shape (" + std::to_string(shapes.size()) + " given or selected)");
    return shapes[0];
}

GroupId groupNamed(const Session& s, const std::string& name) { return s.document().groupByName(name).id; }

std::vector<NodeId> shapesFrom(const Session& s, const ActionArgs& a, std::size_t first) { return a.shapesOrSelection(s, first); }

Polygon parsePolygon(const ActionArgs& a) {
    const std::vector<double> v = a.numbers("points");
    if (v.size() % 2 != 0) throw InvalidArgumentError("points=… needs x,y pairs");
    Polygon p;
    for (std::size_t i = 0; i + 1 < v.size(); i += 2) p.points.push_back({v[i], v[i + 1]});
    return p;
}

AttributeEdit parseAttributeEdit(const ActionArgs& a) {
    AttributeEdit e;
    bool any = false;
    if (a.has("depth")) {
        e.depth = a.string("depth") == "inherit" ? std::optional<double>() : std::optional<double>(a.number("depth"));
        any = true;
    }
    if (a.has("material")) {
        e.material = a.string("material") == "inherit" ? std::optional<int>() : std::optional<int>(a.integer("material"));
        any = true;
    }
    if (a.has("class")) {
        e.semantic = a.string("class") == "inherit" ? SemanticClass::Unset : semanticClassFromString(a.string("class"));
        any = true;
    }
    if (a.has("color")) {
        if (a.string("color") == "inherit") {
            e.color = std::optional<Color>();
        } else {
            const std::vector<double> c = a.numbers("color");
            if (c.size() != 3 && c.size() != 4) throw InvalidArgumentError("color=r,g,b[,a] with components in 0..1");
            e.color = std::optional<Color>(Color{float(c[0]), float(c[1]), float(c[2]), c.size() == 4 ? float(c[3]) : 1.0f});
        }
        any = true;
    }
    for (const auto& [k, v] : a.named)
        if (k.rfind("extra.", 0) == 0) {
            if (v.empty())
                e.extraErase.push_back(k.substr(6));
            else
                e.extraSet.emplace_back(k.substr(6), v);
            any = true;
        }
    if (!any) throw InvalidArgumentError("nothing to set: give depth=, material=, class=, color= or extra.KEY=");
    return e;
}

}  // namespace

void registerModelActions(ActionRegistry& r) {
    // ---- selection (Section 4.3) ----
    r.add({"select", "Select", "select [SHAPE…]", "Makes the given shapes the selection (none: clears it).", "", OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) {
               Selection sel;
               for (const auto& p : a.positional) sel.push_back(s.document().nodeAtPath(p));
               s.setSelection(sel);
           }});
    r.add({"click", "Click", "click x=X y=Y [facade=F] [mode=single|toggle|cluster|sync]",
           "A click at a façade point with the paper's selection semantics: repeat climbs to the parent; toggle (Ctrl); cluster-id (Ctrl+Alt); sync (Shift).",
           "", OpCategory::Selection, hasDocument, [](Session& s, const ActionArgs& a) {
               const int f = a.integerOr("facade", 0);
               if (f < 0 || f >= static_cast<int>(s.document().facades().size())) throw InvalidArgumentError("no façade " + std::to_string(f));
               const NodeId hit = s.document().tree().deepestAt(s.document().facades()[static_cast<std::size_t>(f)].root, {a.number("x"), a.number("y")});
               if (hit == kNoNode) {
                   s.setSelection({});
                   return;
               }
               const std::string mode = a.stringOr("mode", "single");
               if (mode == "single")
                   s.setSelection(singleSelect(s.document(), s.selection(), hit));
               else if (mode == "toggle")
                   s.setSelection(toggleSelect(s.document(), s.selection(), hit));
               else if (mode == "cluster")
                   s.setSelection(clusterSelect(s.document(), hit, s.nextClusterLevel(hit)));
               else if (mode == "sync") {
                   if (s.activeSyncGroup() == kNoGroup) throw InvalidStateError("no sync-group is active");
                   s.setSelection(syncSelect(s.document(), s.activeSyncGroup(), hit));
               } else
                   throw InvalidArgumentError("mode=" + mode + ": expected single, toggle, cluster or sync");
           }});
    r.add({"select-cluster", "Select by cluster id", "select-cluster SHAPE [level=L]",
           "Selects same-cluster siblings (level 0), cousins (1, 2, …) or all shapes of the cluster.", "", OpCategory::Selection, hasDocument,
           [](Session& s, const ActionArgs& a) {
               s.setSelection(clusterSelect(s.document(), s.document().nodeAtPath(a.word(0, "shape")), a.integerOr("level", 0)));
           }});
    r.add({"select-sync", "Sync select", "select-sync SHAPE", "Selects the shape and its counterpart in every member of the active sync-group.", "",
           OpCategory::Selection, [](const Session& s) { return s.activeSyncGroup() != kNoGroup; },
           [](Session& s, const ActionArgs& a) { s.setSelection(syncSelect(s.document(), s.activeSyncGroup(), s.document().nodeAtPath(a.word(0, "shape")))); }});
    r.add({"select-group", "Select group", "select-group NAME [op=set|add|subtract]", "Sets, extends or reduces the selection by a group's members.", "",
           OpCategory::Selection, nullptr, [](Session& s, const ActionArgs& a) {
               const GroupId g = groupNamed(s, a.word(0, "group name"));
               const std::string op = a.stringOr("op", "set");
               if (op == "set")
                   s.setSelection(s.document().group(g).members);
               else if (op == "add")
                   s.setSelection(addGroupToSelection(s.document(), s.selection(), g));
               else if (op == "subtract")
                   s.setSelection(subtractGroupFromSelection(s.document(), s.selection(), g));
               else
                   throw InvalidArgumentError("op=" + op + ": expected set, add or subtract");
           }});

    // ---- splits (Sections 4, 4.2) ----
    r.add({"split", "Split", "split [SHAPE…] dir=h|v (at=POS | rel=T[,T…])",
           "Manual split: at an absolute position of one shape, or at relative positions of every given/selected shape; synchronized over the active sync-group.",
           "", OpCategory::Split, hasDocument, [](Session& s, const ActionArgs& a) {
               const SplitDirection d = a.direction();
               if (a.has("at")) {
                   splitAt(s.undoStack(), singleShape(s, a), d, a.number("at"), s.syncScope());
                   return;
               }
               std::vector<NodeId> targets = shapesFrom(s, a, 0);
               const bool sync = targets.size() == 1 && s.syncScope().syncGroup != kNoGroup;
               if (sync) targets = correspondingShapes(s.document(), targets[0], s.syncScope());
               splitRelative(s.undoStack(), targets, d, a.numbers("rel"),
                             targets.size() == 1 ? "Split" : sync ? "Sync-split" : "Group split");
           }});
    r.add({"move-line", "Move split line", "move-line SHAPE index=I at=POS", "Moves split line I of a shape; synchronized over the active sync-group.", "",
           OpCategory::Split, hasDocument, [](Session& s, const ActionArgs& a) {
               moveSplitLine(s.undoStack(), singleShape(s, a), a.integer("index"), a.number("at"), s.syncScope());
           }});
    r.add({"remove-line", "Remove split line", "remove-line SHAPE index=I",
           "Merges children I and I+1 of a shape (their subtrees are removed); synchronized over the active sync-group.", "", OpCategory::Split, hasDocument,
           [](Session& s, const ActionArgs& a) { removeSplitLine(s.undoStack(), singleShape(s, a), a.integer("index"), s.syncScope()); }});

    // ---- groups and sync-groups ----
    r.add({"group-create", "Create group", "group-create name=N [SHAPE…]", "A group of the given or selected shapes.", "Ctrl+G", OpCategory::Selection,
           nullptr, [](Session& s, const ActionArgs& a) { createGroup(s.undoStack(), a.string("name"), shapesFrom(s, a, 0)); }});
    r.add({"group-delete", "Delete group", "group-delete NAME", "Deletes a group (its shapes stay).", "", OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) { deleteGroup(s.undoStack(), groupNamed(s, a.word(0, "group name"))); }});
    r.add({"group-rename", "Rename group", "group-rename NAME to=NEW", "Renames a group.", "", OpCategory::None, nullptr,
           [](Session& s, const ActionArgs& a) { renameGroup(s.undoStack(), groupNamed(s, a.word(0, "group name")), a.string("to")); }});
    r.add({"group-add", "Add to group", "group-add NAME [SHAPE…]", "Adds the given or selected shapes to a group.", "", OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) { addToGroup(s.undoStack(), groupNamed(s, a.word(0, "group name")), shapesFrom(s, a, 1)); }});
    r.add({"group-subtract", "Subtract from group", "group-subtract NAME [SHAPE…]", "Removes the given or selected shapes from a group.", "",
           OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) { subtractFromGroup(s.undoStack(), groupNamed(s, a.word(0, "group name")), shapesFrom(s, a, 1)); }});
    r.add({"group-union", "Union of groups", "group-union A B name=N", "A new group with the members of both.", "", OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) {
               unionGroups(s.undoStack(), groupNamed(s, a.word(0, "first group")), groupNamed(s, a.word(1, "second group")), a.string("name"));
           }});
    r.add({"sync-group-create", "Create sync-group", "sync-group-create name=N [SHAPE…]",
           "A sync-group of the given or selected leaves, made active.", "Ctrl+Shift+G", OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) { s.setActiveSyncGroup(createSyncGroup(s.undoStack(), a.string("name"), shapesFrom(s, a, 0))); }});
    r.add({"sync-activate", "Activate sync-group", "sync-activate NAME|none", "Edits act on every member of this sync-group.", "", OpCategory::None,
           nullptr, [](Session& s, const ActionArgs& a) {
               const std::string& n = a.word(0, "sync-group name");
               s.setActiveSyncGroup(n == "none" ? kNoGroup : groupNamed(s, n));
           }});
    r.add({"sync-release", "Release sync-group", "sync-release NAME", "Releases a sync-group (its shapes stay).", "", OpCategory::Selection, nullptr,
           [](Session& s, const ActionArgs& a) {
               const GroupId g = groupNamed(s, a.word(0, "sync-group name"));
               if (!s.document().group(g).sync) throw InvalidArgumentError("'" + a.positional[0] + "' is not a sync-group");
               deleteGroup(s.undoStack(), g);
           }});

    // ---- attributes and polygons (Section 4.4) ----
    r.add({"set", "Set attributes", "set [SHAPE…] [depth=D|inherit] [material=M|inherit] [class=C|inherit] [color=r,g,b[,a]] [extra.KEY=VALUE]",
           "Sets attributes of the given or selected shapes.", "", OpCategory::Attribute, nullptr,
           [](Session& s, const ActionArgs& a) { setAttributes(s.undoStack(), shapesFrom(s, a, 0), parseAttributeEdit(a)); }});
    r.add({"set-group", "Set group attributes", "set-group NAME [depth=…] [material=…] [class=…] [color=…]", "Sets attributes of every member of a group.",
           "", OpCategory::Attribute, nullptr, [](Session& s, const ActionArgs& a) {
               setAttributes(s.undoStack(), s.document().group(groupNamed(s, a.word(0, "group name"))).members, parseAttributeEdit(a));
           }});
    r.add({"polygon-add", "Add polygon", "polygon-add [SHAPE] points=x,y,x,y,x,y…",
           "Adds a polygon (shape-relative coordinates in 0..1) to a leaf; synchronized over the active sync-group.", "", OpCategory::Attribute, hasDocument,
           [](Session& s, const ActionArgs& a) { addPolygon(s.undoStack(), singleShape(s, a), parsePolygon(a), s.syncScope()); }});
    r.add({"polygon-set", "Edit polygon", "polygon-set [SHAPE] index=I points=…", "Replaces a leaf polygon's points; synchronized.", "",
           OpCategory::Attribute, hasDocument, [](Session& s, const ActionArgs& a) {
               setPolygon(s.undoStack(), singleShape(s, a), a.integer("index"), parsePolygon(a), s.syncScope());
           }});
    r.add({"polygon-remove", "Remove polygon", "polygon-remove [SHAPE] index=I", "Removes a leaf polygon; synchronized.", "", OpCategory::Attribute,
           hasDocument, [](Session& s, const ActionArgs& a) { removePolygon(s.undoStack(), singleShape(s, a), a.integer("index"), s.syncScope()); }});

    // ---- history and files ----
    r.add({"undo", "Undo", "undo", "Undoes the last edit.", "Ctrl+Z", OpCategory::Undo, [](const Session& s) { return s.undoStack().canUndo(); },
           [](Session& s, const ActionArgs&) { s.undoStack().undo(); }});
    r.add({"redo", "Redo", "redo", "Redoes the last undone edit.", "Ctrl+Shift+Z", OpCategory::Undo,
           [](const Session& s) { return s.undoStack().canRedo(); }, [](Session& s, const ActionArgs&) { s.undoStack().redo(); }});
    r.add({"history-jump", "Jump in history", "history-jump applied=N", "Undoes or redoes until N edits are applied.", "", OpCategory::Undo, nullptr,
           [](Session& s, const ActionArgs& a) {
               const int n = a.integer("applied");
               if (n < 0) throw InvalidArgumentError("applied= must be 0 or more");
               s.undoStack().jumpTo(static_cast<std::size_t>(n));
           }});
    r.add({"save", "Save", "save [PATH]", "Saves the project (atomically) to PATH or to its current file.", "Ctrl+S", OpCategory::None, nullptr,
           [](Session& s, const ActionArgs& a) {
               const std::string path = a.positional.empty() ? s.projectPath() : a.filePath(a.positional[0]);
               if (path.empty()) throw InvalidStateError("the project has no file yet: save PATH");
               saveProject(s.document(), path);
               s.setProjectPath(path);
               s.undoStack().markClean();
           }});
    r.add({"open", "Open project", "open PATH", "Opens a project; the current one is kept if the file is bad.", "Ctrl+O", OpCategory::None, nullptr,
           [](Session& s, const ActionArgs& a) {
               const std::string path = a.filePath(a.word(0, "project path"));
               s.replaceDocument(loadProject(path), path);
           }});
}

}  // namespace fenestra
