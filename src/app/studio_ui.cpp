// The studio's ImGui panels and the routing of input to the views. Panels never touch the
// document: every button runs an action (Studio::runAction / invoke).
#include "app/studio.h"

#include "app/facade_view.h"
#include "render/facade_renderer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <sstream>

namespace fenestra {
namespace {

struct Shortcut {
    int key = -1;
    bool ctrl = false, shift = false, alt = false;
};

Shortcut parse(const std::string& text) {
    Shortcut s;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, '+')) {
        if (part == "Ctrl") s.ctrl = true;
        else if (part == "Shift") s.shift = true;
        else if (part == "Alt") s.alt = true;
        else if (part.size() == 1 && std::isalpha(static_cast<unsigned char>(part[0]))) s.key = GLFW_KEY_A + (std::toupper(part[0]) - 'A');
        else if (part.size() == 1 && std::isdigit(static_cast<unsigned char>(part[0]))) s.key = GLFW_KEY_0 + (part[0] - '0');
        else if (part.size() >= 2 && part[0] == 'F' && std::isdigit(static_cast<unsigned char>(part[1]))) s.key = GLFW_KEY_F1 + std::stoi(part.substr(1)) - 1;
        else if (part == "Delete") s.key = GLFW_KEY_DELETE;
        else if (part == "Enter") s.key = GLFW_KEY_ENTER;
        else if (part == "Esc") s.key = GLFW_KEY_ESCAPE;
    }
    return s;
}

// Shortcuts that are not an action's primary one (shown in the help window too).
const std::pair<const char*, const char*> kExtraBindings[] = {{"Ctrl+Y", "redo"}};

const char* kClassNames[] = {"inherit", "wall", "window", "door", "balcony", "roof", "shop", "cornice", "sill", "ornament", "glass", "frame"};
const char* kFillNames[] = {"none", "group", "cluster id", "material", "class"};

void placeWindow(const render::ViewRect& r) {
    ImGui::SetNextWindowPos(ImVec2(float(r.x), float(r.y)));
    ImGui::SetNextWindowSize(ImVec2(float(r.width), float(r.height)));
}

constexpr ImGuiWindowFlags kFixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

}  // namespace

void Studio::buildUi() {
    const StudioLayout l = layout();
    m_templateStudio.frame();  // collects a finished background job (issue 6)
    menuBar();
    toolbarWindow(l);
    leftPanels(l);
    rightPanels(l);
    statusBar(l);
    m_templateStudio.drawUi();  // template library/editor windows, façade overlay, sculpt depth bar
    if (m_helpOpen) helpWindow();
    if (m_paletteOpen) paletteWindow();
    popups();
    handleShortcuts();
    dispatchViewInput(l);
    if (m_session.document().revision() != m_lastRevision) {
        m_lastRevision = m_session.document().revision();
        requestRedraw();
    }
    if (m_autoSplitPreview && m_autoSplitPreview->plan.revision != m_session.document().revision()) {
        m_autoSplitPreview.reset();
        log(LogEntry::Info, "auto-split preview dropped: the document changed");
    }
}

void Studio::menuBar() {
    if (!ImGui::BeginMainMenuBar()) return;
    auto item = [this](const char* id) {
        const Action* a = m_actions.find(id);
        if (!a) return;
        const bool enabled = !a->enabled || a->enabled(m_session);
        if (ImGui::MenuItem(a->label.c_str(), a->shortcut.empty() ? nullptr : a->shortcut.c_str(), false, enabled)) invoke(id);
        if (ImGui::IsItemHovered() && !a->help.empty()) ImGui::SetTooltip("%s", a->help.c_str());
    };
    if (ImGui::BeginMenu("File")) {
        item("open-file");
        item("city-open");
        if (ImGui::BeginMenu("Open recent", !m_recent.empty())) {
            for (const std::string& r : m_recent)
                if (ImGui::MenuItem(r.c_str())) openFile(r);
            ImGui::EndMenu();
        }
        ImGui::Separator();
        item("save");
        item("save-as");
        item("export-obj");
        item("export-labels");
        item("screenshot");
        ImGui::Separator();
        item("quit");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        const std::string u = "Undo " + m_session.undoStack().undoLabel(), r = "Redo " + m_session.undoStack().redoLabel();
        if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, m_session.undoStack().canUndo())) invoke("undo");
        if (ImGui::MenuItem(r.c_str(), "Ctrl+Shift+Z", false, m_session.undoStack().canRedo())) invoke("redo");
        ImGui::Separator();
        item("group-create");
        item("sync-group-create");
        item("select");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Tools")) {
        for (const char* t : {"tool-select", "tool-split-h", "tool-split-v", "tool-remove-line", "tool-polygon", "tool-rectify"}) item(t);
        ImGui::Separator();
        item("autosplit-preview");
        item("autosplit-next");
        item("autosplit-accept");
        item("autosplit-cancel");
        item("autosplit");
        ImGui::Separator();
        item("city-lidar");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Templates")) {
        m_templateStudio.menuItems();
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        item("view-fit");
        item("view-1to1");
        item("view-preview");
        item("fill");
        item("palette");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Help")) {
        item("help");
        ImGui::EndMenu();
    }
    ImGui::EndMainMenuBar();
}

void Studio::toolbarWindow(const StudioLayout& l) {
    placeWindow(l.toolbar);
    ImGui::Begin("##toolbar", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
    const std::pair<Tool, const char*> tools[] = {{Tool::Select, "tool-select"}, {Tool::SplitH, "tool-split-h"}, {Tool::SplitV, "tool-split-v"},
                                                  {Tool::RemoveLine, "tool-remove-line"}, {Tool::Polygon, "tool-polygon"}, {Tool::Rectify, "tool-rectify"}};
    for (const auto& [t, id] : tools) {
        const bool active = m_tool == t;
        if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
        const std::string label = std::string(toolName(t)) + " (" + m_actions.find(id)->shortcut + ")";
        if (ImGui::Button(label.c_str())) invoke(id);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m_actions.find(id)->help.c_str());
        if (active) ImGui::PopStyleColor();
        ImGui::SameLine();
    }
    ImGui::TextDisabled("|");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    ImGui::Combo("Fill", &m_fillMode, kFillNames, 5);
    ImGui::SameLine();
    bool preview = m_secondary > 0;
    if (ImGui::Checkbox("3-D preview (F3)", &preview)) invoke("view-preview");
    // Second row: the automatic split's parameters (Section 4.1: k clusters, Potts weight λ).
    int dir = m_autoSplit.direction == SplitDirection::Horizontal ? 0 : 1;
    ImGui::TextUnformatted("Auto-split:");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    if (ImGui::Combo("dir", &dir, "rows (h)\0columns (v)\0")) m_autoSplit.direction = dir == 0 ? SplitDirection::Horizontal : SplitDirection::Vertical;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::InputInt("k (0 auto)", &m_autoSplit.k);
    m_autoSplit.k = std::clamp(m_autoSplit.k, 0, 16);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    ImGui::DragFloat("lambda (<0 default)", &m_autoSplit.lambda, 0.05f, -1.0f, 1000.0f, "%.2f");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    ImGui::Combo("mode", &m_autoSplit.mode, "paper\0improved\0grid\0");
    ImGui::SameLine();
    if (ImGui::Button("Auto-split selection (A)")) invoke("autosplit-preview");
    ImGui::End();
}

void Studio::shapeTreeNode(NodeId id) {
    const Document& doc = m_session.document();
    const Shape& s = doc.tree().shape(id);
    const bool selected = std::find(m_session.selection().begin(), m_session.selection().end(), id) != m_session.selection().end();
    ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_SpanAvailWidth;
    if (s.isLeaf()) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
    if (selected) flags |= ImGuiTreeNodeFlags_Selected;
    char label[160];
    const std::string path = doc.pathOf(id);
    std::snprintf(label, sizeof label, "%s  %s%.0fx%.0f%s##%llu", path.c_str(), s.isLeaf() ? "" : (s.splitDirection == SplitDirection::Horizontal ? "h " : "v "),
                  s.rect.w, s.rect.h, s.clusterId != kNoCluster ? (" c" + std::to_string(s.clusterId)).c_str() : "", static_cast<unsigned long long>(id));
    const bool open = ImGui::TreeNodeEx(label, flags);
    if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) {
        ActionArgs a;
        a.positional = {path};
        if (ImGui::GetIO().KeyCtrl) {
            for (NodeId n : m_session.selection())
                if (n != id) a.positional.push_back(doc.pathOf(n));
            if (selected) a.positional.erase(a.positional.begin());
        }
        runAction("select", a);
    }
    if (open && !s.isLeaf()) {
        for (NodeId c : s.children) shapeTreeNode(c);
        ImGui::TreePop();
    }
}

void Studio::leftPanels(const StudioLayout& l) {
    placeWindow({l.left.x, l.left.y, l.left.width, l.left.height * 3 / 5});
    ImGui::Begin("Shapes", nullptr, kFixed);
    const Document& doc = m_session.document();
    if (doc.facades().empty()) ImGui::TextWrapped("No façade yet: File > Open an image (or drop one on the window).");
    for (const Facade& f : doc.facades())
        if (ImGui::TreeNodeEx(f.name.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
            shapeTreeNode(f.root);
            ImGui::TreePop();
        }
    ImGui::End();
    placeWindow({l.left.x, l.left.y + l.left.height * 3 / 5, l.left.width, l.left.height - l.left.height * 3 / 5});
    ImGui::Begin("Groups & sync-groups", nullptr, kFixed);
    groupsPanel();
    ImGui::End();
}

void Studio::groupsPanel() {
    const Document& doc = m_session.document();
    ImGui::SetNextItemWidth(120);
    ImGui::InputText("##newgroup", &m_groupName);
    ImGui::SameLine();
    auto create = [this](const char* id) {
        ActionArgs a;
        a.named["name"] = m_groupName.empty() ? "group" + std::to_string(m_session.document().nextGroupId()) : m_groupName;
        if (runAction(id, a)) m_groupName.clear();
    };
    if (ImGui::SmallButton("Group")) create("group-create");
    ImGui::SameLine();
    if (ImGui::SmallButton("Sync")) create("sync-group-create");
    ImGui::Separator();
    const GroupId active = m_session.activeSyncGroup();
    if (active != kNoGroup && ImGui::SmallButton("Deactivate sync")) runAction("sync-activate", ActionArgs{{"none"}, {}, {}});
    for (const Group& g : doc.groups()) {
        ImGui::PushID(static_cast<int>(g.id));
        const std::string name = g.name;
        auto args = [&name](std::string extra = {}) {
            ActionArgs a;
            a.positional = {name};
            (void)extra;
            return a;
        };
        if (m_renaming == g.id) {
            ImGui::SetNextItemWidth(140);
            if (ImGui::InputText("##rename", &m_renameBuffer, ImGuiInputTextFlags_EnterReturnsTrue)) {
                ActionArgs a = args();
                a.named["to"] = m_renameBuffer;
                runAction("group-rename", a);
                m_renaming = kNoGroup;
            }
        } else {
            ImGui::Text("%s%s (%zu)", g.sync ? (g.id == active ? "[sync*] " : "[sync] ") : "", g.name.c_str(), g.members.size());
            if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) {
                m_renaming = g.id;
                m_renameBuffer = g.name;
            }
        }
        if (ImGui::SmallButton("sel")) {
            ActionArgs a = args();
            a.named["op"] = "set";
            runAction("select-group", a);
        }
        ImGui::SameLine();
        if (ImGui::SmallButton("+sel")) {
            ActionArgs a = args();
            a.named["op"] = "add";
            runAction("select-group", a);
        }
        ImGui::SameLine();
        if (ImGui::SmallButton("-sel")) {
            ActionArgs a = args();
            a.named["op"] = "subtract";
            runAction("select-group", a);
        }
        ImGui::SameLine();
        if (ImGui::SmallButton("add")) runAction("group-add", args());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Add the selected shapes to the group");
        ImGui::SameLine();
        if (ImGui::SmallButton("sub")) runAction("group-subtract", args());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Remove the selected shapes from the group");
        if (g.sync && g.id != active && ImGui::SmallButton("activate")) runAction("sync-activate", args());
        if (g.sync && g.id != active) ImGui::SameLine();
        if (ImGui::SmallButton("attrs")) {
            // The Attributes panel's depth and class, applied to every member (Section 4.4).
            ActionArgs a = args();
            a.named["depth"] = std::to_string(m_editDepth);
            a.named["class"] = kClassNames[m_editClass];
            runAction("set-group", a);
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Set the Attributes panel's depth and class on every member");
        if (ImGui::SmallButton("rename")) {
            m_renaming = g.id;
            m_renameBuffer = g.name;
        }
        ImGui::SameLine();
        if (ImGui::SmallButton(g.sync ? "release" : "delete")) runAction(g.sync ? "sync-release" : "group-delete", args());
        ImGui::PopID();
    }
}

void Studio::attributesPanel() {
    const Document& doc = m_session.document();
    const Selection& sel = m_session.selection();
    if (sel.empty()) {
        ImGui::TextDisabled("Nothing selected.");
        return;
    }
    const Shape& s = doc.tree().shape(sel.front());
    ImGui::Text("%zu selected; first %s", sel.size(), doc.pathOf(s.id).c_str());
    ImGui::Text("rect %.0f,%.0f %.0fx%.0f  cluster %d", s.rect.x, s.rect.y, s.rect.w, s.rect.h, s.clusterId);
    ImGui::Text("depth %.2f  class %s  material %s", doc.tree().effectiveDepth(s.id), toString(doc.tree().effectiveSemantic(s.id)),
                doc.tree().effectiveMaterial(s.id) ? std::to_string(*doc.tree().effectiveMaterial(s.id)).c_str() : "-");
    ImGui::Separator();
    auto apply = [this](const char* key, const std::string& value) {
        ActionArgs a;
        a.named[key] = value;
        runAction("set", a);
    };
    ImGui::SetNextItemWidth(120);
    ImGui::DragFloat("##depth", &m_editDepth, 0.5f, -1000.0f, 1000.0f, "%.1f");
    ImGui::SameLine();
    if (ImGui::Button("Set depth")) apply("depth", std::to_string(m_editDepth));
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("##material", &m_editMaterial);
    ImGui::SameLine();
    if (ImGui::Button("Set material")) apply("material", std::to_string(m_editMaterial));
    ImGui::SetNextItemWidth(120);
    ImGui::Combo("##class", &m_editClass, kClassNames, IM_ARRAYSIZE(kClassNames));
    ImGui::SameLine();
    if (ImGui::Button("Set class")) apply("class", kClassNames[m_editClass]);
    if (ImGui::Button("Inherit depth")) apply("depth", "inherit");
    ImGui::SameLine();
    if (ImGui::Button("Inherit all")) {
        ActionArgs a;
        a.named = {{"depth", "inherit"}, {"material", "inherit"}, {"class", "inherit"}};
        runAction("set", a);
    }
    if (s.isLeaf() && !s.polygons.empty()) {
        ImGui::Text("%zu polygon(s)", s.polygons.size());
        ImGui::SameLine();
        if (ImGui::SmallButton("remove last")) {
            ActionArgs a;
            a.positional = {doc.pathOf(s.id)};
            a.named["index"] = std::to_string(s.polygons.size() - 1);
            runAction("polygon-remove", a);
        }
    }
}

void Studio::historyPanel() {
    const UndoStack& u = m_session.undoStack();
    if (ImGui::Selectable("(initial)", u.appliedCount() == 0)) runAction("history-jump", ActionArgs{{}, {{"applied", "0"}}, {}});
    for (std::size_t i = 0; i < u.size(); ++i) {
        const bool applied = i < u.appliedCount();
        const std::string label = std::to_string(i + 1) + ". " + u.label(i) + "##h" + std::to_string(i);
        if (!applied) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        if (ImGui::Selectable(label.c_str(), i + 1 == u.appliedCount())) runAction("history-jump", ActionArgs{{}, {{"applied", std::to_string(i + 1)}}, {}});
        if (!applied) ImGui::PopStyleColor();
    }
    if (u.trimmedCount()) ImGui::TextDisabled("(%zu older steps trimmed)", u.trimmedCount());
}

void Studio::logPanel() {
    for (const LogEntry& e : m_log) {
        if (e.level == LogEntry::Error)
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", e.text.c_str());
        else
            ImGui::TextWrapped("%s", e.text.c_str());
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
}

void Studio::rightPanels(const StudioLayout& l) {
    const int h1 = l.right.height * 2 / 5, h2 = l.right.height * 3 / 10;
    placeWindow({l.right.x, l.right.y, l.right.width, h1});
    ImGui::Begin("Attributes", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar);
    // Extension panels (view.h: the scan viewer's, …) are tabs beside the attributes.
    if (ImGui::BeginTabBar("##rightTabs")) {
        if (ImGui::BeginTabItem("Attributes")) {
            attributesPanel();
            ImGui::EndTabItem();
        }
        for (auto& p : m_panels)
            if (ImGui::BeginTabItem(p->title().c_str())) {
                p->draw();
                ImGui::EndTabItem();
            }
        ImGui::EndTabBar();
    }
    ImGui::End();
    placeWindow({l.right.x, l.right.y + h1, l.right.width, h2});
    ImGui::Begin("History", nullptr, kFixed);
    historyPanel();
    ImGui::End();
    placeWindow({l.right.x, l.right.y + h1 + h2, l.right.width, l.right.height - h1 - h2});
    ImGui::Begin("Log", nullptr, kFixed);
    logPanel();
    ImGui::End();
}

void Studio::statusBar(const StudioLayout& l) {
    placeWindow(l.status);
    ImGui::Begin("##status", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
    m_templateStudio.statusBarItems();  // progress bar + Cancel while a background job runs
    ImGui::TextUnformatted(statusLine().c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("| %s | %s", toolName(m_tool), m_status.c_str());
    ImGui::End();
}

void Studio::helpWindow() {
    ImGui::SetNextWindowSize(ImVec2(620, 480), ImGuiCond_FirstUseEver);
    if (ImGui::Begin("Keyboard shortcuts and tools", &m_helpOpen)) {
        ImGui::TextWrapped("Mouse in the façade view: left = current tool; right/middle drag = pan; wheel = zoom at the cursor. "
                           "Select tool: click selects, repeat climbs to the parent; Ctrl toggles; Ctrl+Alt selects by cluster id "
                           "(repeat climbs to cousins); Shift selects in sync; drag a split line to move it. 3-D preview: left drag orbits, "
                           "right drag pans, wheel dollies, double-click reframes.");
        if (ImGui::BeginTable("keys", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY)) {
            ImGui::TableSetupColumn("Key", ImGuiTableColumnFlags_WidthFixed, 110);
            ImGui::TableSetupColumn("Action", ImGuiTableColumnFlags_WidthFixed, 170);
            ImGui::TableSetupColumn("What it does");
            ImGui::TableHeadersRow();
            auto row = [](const std::string& k, const Action& a) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(k.c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(a.label.c_str());
                ImGui::TableNextColumn();
                ImGui::TextWrapped("%s", a.help.c_str());
            };
            for (const Action& a : m_actions.all())
                if (!a.shortcut.empty()) row(a.shortcut, a);
            for (const auto& [k, id] : kExtraBindings)
                if (const Action* a = m_actions.find(id)) row(k, *a);
            ImGui::EndTable();
        }
    }
    ImGui::End();
}

void Studio::paletteWindow() {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, 90), ImGuiCond_Always, ImVec2(0.5f, 0.0f));
    ImGui::SetNextWindowSize(ImVec2(560, 380));
    if (!ImGui::Begin("Command palette", &m_paletteOpen, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::End();
        return;
    }
    if (m_paletteFocus) {
        ImGui::SetKeyboardFocusHere();
        m_paletteFocus = false;
    }
    ImGui::SetNextItemWidth(-1);
    const bool enter = ImGui::InputTextWithHint("##filter", "type to filter; Enter runs the first; or a whole script line", &m_paletteFilter,
                                                ImGuiInputTextFlags_EnterReturnsTrue);
    const std::string f = m_paletteFilter;
    auto matches = [&f](const Action& a) {
        if (f.empty()) return true;
        auto low = [](std::string s) {
            std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
            return s;
        };
        const std::string q = low(f.substr(0, f.find(' ')));
        return low(a.id).find(q) != std::string::npos || low(a.label).find(q) != std::string::npos;
    };
    std::string run;
    ImGui::BeginChild("list");
    for (const Action& a : m_actions.all()) {
        if (!matches(a)) continue;
        const bool enabled = !a.enabled || a.enabled(m_session);
        if (!enabled) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        const std::string label = a.label + "  -  " + a.syntax + (a.shortcut.empty() ? "" : "   [" + a.shortcut + "]") + "##" + a.id;
        if (ImGui::Selectable(label.c_str())) run = a.id;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", a.help.c_str());
        if (!enabled) ImGui::PopStyleColor();
        if (enter && run.empty()) run = f.find(' ') != std::string::npos ? std::string("\n") : a.id;
    }
    ImGui::EndChild();
    ImGui::End();
    if (run == "\n") {
        runLine(m_paletteFilter);  // a full script line with arguments
        m_paletteOpen = false;
        m_paletteFilter.clear();
    } else if (!run.empty()) {
        m_paletteOpen = false;
        m_paletteFilter.clear();
        invoke(run);
    }
}

void Studio::popups() {
    if (m_prompt.open) {
        ImGui::OpenPopup("Prompt");
        m_prompt.open = false;
    }
    if (ImGui::BeginPopupModal("Prompt", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted(m_prompt.label.c_str());
        if (m_prompt.focus) {
            ImGui::SetKeyboardFocusHere();
            m_prompt.focus = false;
        }
        ImGui::SetNextItemWidth(460);
        bool ok = ImGui::InputText("##value", &m_prompt.value, ImGuiInputTextFlags_EnterReturnsTrue);
        if (m_prompt.actionId == "open-file" && !m_recent.empty()) {
            ImGui::TextDisabled("Recent files:");
            for (const std::string& r : m_recent)
                if (ImGui::Selectable(r.c_str())) {
                    m_prompt.value = r;
                    ok = true;
                }
        }
        ok = ImGui::Button("OK") || ok;
        ImGui::SameLine();
        const bool cancel = ImGui::Button("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE);
        if (ok && !m_prompt.value.empty()) {
            ActionArgs a;
            if (m_prompt.key.empty())
                a.positional = {m_prompt.value};
            else
                a.named[m_prompt.key] = m_prompt.value;
            if (m_prompt.actionId == "open-file") {
                openFile(m_prompt.value);
            } else if (runAction(m_prompt.actionId, a)) {
                if (m_prompt.actionId == "save" || m_prompt.actionId == "save-as") addRecent(m_prompt.value);
                log(LogEntry::Info, m_prompt.actionId + " " + m_prompt.value);
            }
            ImGui::CloseCurrentPopup();
        } else if (cancel) {
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
    if (m_quitPrompt) {
        ImGui::OpenPopup("Unsaved changes");
        m_quitPrompt = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted("The project has unsaved changes. Save before quitting?");
        if (ImGui::Button("Save")) {
            invoke("save");
            if (!m_session.modified()) m_quit = true;
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard")) {
            m_quit = true;
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
    if (m_recoveryPrompt) {
        ImGui::OpenPopup("Recover last session?");
        m_recoveryPrompt = false;
    }
    if (ImGui::BeginPopupModal("Recover last session?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("Fenestra did not shut down cleanly. An autosave exists:\n%s", recoveryPath().c_str());
        if (ImGui::Button("Recover")) {
            recoverLastSession();
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard")) {
            discardRecovery();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

void Studio::handleShortcuts() {
    const ImGuiIO& io = ImGui::GetIO();
    std::vector<std::pair<int, int>> keys;
    keys.swap(studioKeyQueue());
    m_frameKeys.clear();
    if (io.WantCaptureKeyboard || io.WantTextInput) return;
    m_frameKeys = keys;
    for (const auto& [key, mods] : keys) {
        auto pressed = [key = key, mods = mods](const Shortcut& s) {
            return s.key >= 0 && s.key == key && s.ctrl == ((mods & GLFW_MOD_CONTROL) != 0) && s.shift == ((mods & GLFW_MOD_SHIFT) != 0) &&
                   s.alt == ((mods & GLFW_MOD_ALT) != 0);
        };
        bool done = false;
        for (const Action& a : m_actions.all()) {
            if (a.shortcut.empty() || !pressed(parse(a.shortcut))) continue;
            invoke(a.id);
            done = true;
            break;
        }
        for (const auto& [k, id] : kExtraBindings)
            if (!done && pressed(parse(k))) {
                invoke(id);
                done = true;
            }
    }
}

bool Studio::keyPressedThisFrame(int glfwKey) const {
    for (const auto& k : m_frameKeys)
        if (k.first == glfwKey) return true;
    return false;
}

void Studio::dispatchViewInput(const StudioLayout& l) {
    const ImGuiIO& io = ImGui::GetIO();
    ViewInput in;
    in.mouseX = io.MousePos.x;
    in.mouseY = io.MousePos.y;
    in.dx = io.MouseDelta.x;
    in.dy = io.MouseDelta.y;
    if (!ImGui::IsMousePosValid()) in.dx = in.dy = 0;
    in.ctrl = io.KeyCtrl;
    in.shift = io.KeyShift;
    in.alt = io.KeyAlt;
    const bool mouseFree = !io.WantCaptureMouse;
    for (int b = 0; b < 3; ++b) {
        in.down[b] = io.MouseDown[b];
        in.pressed[b] = mouseFree && ImGui::IsMouseClicked(b);
        in.released[b] = ImGui::IsMouseReleased(b);
    }
    in.doubleClicked = mouseFree && ImGui::IsMouseDoubleClicked(0);
    in.wheel = mouseFree ? io.MouseWheel : 0.0f;
    const bool second = m_secondary > 0 && m_secondary < static_cast<int>(m_views.size());
    const bool anyPressed = in.pressed[0] || in.pressed[1] || in.pressed[2];
    if (anyPressed) m_activeView = l.primary.contains(in.mouseX, in.mouseY) ? 0 : second && l.secondary.contains(in.mouseX, in.mouseY) ? m_secondary : -1;
    const bool anyDown = in.down[0] || in.down[1] || in.down[2] || in.released[0] || in.released[1] || in.released[2];
    auto feed = [&](int index, const render::ViewRect& rect) {
        ViewInput v = in;
        v.hovered = mouseFree && rect.contains(in.mouseX, in.mouseY);
        const bool owner = m_activeView == index && anyDown;
        if (!v.hovered && !owner) {
            // Not ours this frame: no clicks, but keep the view's drag state consistent.
            for (int b = 0; b < 3; ++b) v.pressed[b] = false;
            v.wheel = 0;
            v.doubleClicked = false;
            if (m_activeView != index) {
                for (int b = 0; b < 3; ++b) v.released[b] = false;
            }
        }
        if (!mouseFree && !owner) return;
        m_views[static_cast<std::size_t>(index)]->input(v, rect);
    };
    if (m_views.empty()) return;
    feed(0, l.primary);
    if (second) feed(m_secondary, l.secondary);
    if (!anyDown) m_activeView = -1;
}

}  // namespace fenestra
