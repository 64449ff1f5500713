#include "app/studio.h"

#include "app/scan_actions.h"

#include "algo/photo/rectify.h"
#include "app/facade_view.h"
#include "io/scan_layer_io.h"
#include "model/actions/script.h"
#include "model/atomic_file.h"
#include "model/error.h"
#include "model/project_file.h"
#include "render/facade_renderer.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fenestra {
namespace fs = std::filesystem;

std::vector<std::pair<int, int>>& studioKeyQueue() {
    static std::vector<std::pair<int, int>> q;
    return q;
}

namespace {

// Incremented by every GLFW input callback: the loop sleeps in glfwWaitEventsTimeout and renders
// only when this moved (or something asked for a redraw), so an idle studio costs nothing.
unsigned long g_events = 0;
Studio* g_dropTarget = nullptr;

void onAnyEvent(GLFWwindow*, double, double) { ++g_events; }
void onButton(GLFWwindow*, int, int, int) { ++g_events; }
void onKey(GLFWwindow*, int key, int, int action, int mods) {
    ++g_events;
    if (action == GLFW_PRESS || action == GLFW_REPEAT) studioKeyQueue().push_back({key, mods});
}
void onChar(GLFWwindow*, unsigned) { ++g_events; }
void onSize(GLFWwindow*, int, int) { ++g_events; }
void onEnter(GLFWwindow*, int) { ++g_events; }
void onFocus(GLFWwindow*, int) { ++g_events; }
void onDrop(GLFWwindow*, int count, const char** paths) {
    ++g_events;
    for (int i = 0; i < count && g_dropTarget; ++i) g_dropTarget->openFile(paths[i]);
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool isImageExtension(const std::string& e) {
    return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" || e == ".webp" || e == ".ppm";
}


}  // namespace

const char* toolName(Tool t) {
    switch (t) {
        case Tool::Select: return "Select";
        case Tool::SplitH: return "Split H";
        case Tool::SplitV: return "Split V";
        case Tool::RemoveLine: return "Remove line";
        case Tool::Polygon: return "Polygon";
        case Tool::Rectify: return "Rectify";
    }
    return "?";
}

StudioLayout StudioLayout::compute(int w, int h, bool secondary) {
    StudioLayout l;
    l.toolbar = {0, kMenuHeight, w, kToolbarHeight};
    const int top = kMenuHeight + kToolbarHeight;
    const int bottom = h - kStatusHeight;
    l.status = {0, bottom, w, kStatusHeight};
    l.left = {0, top, kLeftWidth, std::max(0, bottom - top)};
    l.right = {std::max(0, w - kRightWidth), top, kRightWidth, std::max(0, bottom - top)};
    l.central = {kLeftWidth, top, std::max(1, w - kLeftWidth - kRightWidth), std::max(1, bottom - top)};
    l.primary = l.central;
    if (secondary) {
        l.primary.width = l.central.width / 2;
        l.secondary = {l.central.x + l.primary.width, l.central.y, l.central.width - l.primary.width, l.central.height};
    }
    return l;
}

Studio::Studio(StudioOptions options)
    : m_options(std::move(options)), m_images(std::make_shared<ImageCache>()), m_actions(makeStandardActions(m_images)) {
    registerRectifyAction(m_actions, m_images);
    registerStudioActions(m_actions, *this);
    registerStudioViews(m_extensions);
    registerScanActions(m_actions);  // open-scan, open-mesh, scan-* (app/scan_actions.h)
    registerCityActions(m_actions, *this);  // city-open, city-select, city-lidar (app/city_tile.h)
    loadRecent();
    m_lastAutosave = OperationLog::monotonicSeconds();
    if (m_options.offerRecovery && recoveryAvailable()) m_recoveryPrompt = true;
}

Studio::~Studio() {
    makeCurrent();  // GL objects of the views belong to this studio's context
    m_views.clear();
    m_panels.clear();
    if (m_imguiReady) {
        makeCurrent();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext(m_imgui);
    }
    m_offscreen.reset();
    if (g_dropTarget == this) g_dropTarget = nullptr;
}

// ---- actions ---------------------------------------------------------------------------------

void Studio::loadProjectScans() {
    // The model reads projects without point-cloud files; the scans they name load here.
    for (const std::string& problem : resolveScanLayers(m_session.document()))
        log(LogEntry::Error, problem + " (the scan stays in the project and is saved back unchanged)");
}

bool Studio::runAction(const std::string& id, const ActionArgs& args) {
    try {
        m_actions.run(m_session, id, args);
        m_session.pruneSelection();
        if (id == "open") loadProjectScans();
        if (m_options.verbose) {
            std::string line = "ran " + id;
            for (const auto& w : args.positional) line += " " + w;
            for (const auto& [k, v] : args.named) line += " " + k + "=" + v;
            log(LogEntry::Info, line);
        }
        requestRedraw();
        return true;
    } catch (const std::exception& e) {
        log(LogEntry::Error, id + ": " + e.what());
        requestRedraw();
        return false;
    }
}

bool Studio::runLine(const std::string& line) {
    try {
        const auto lines = parseScript(line, "command", fs::current_path().string());
        bool ok = true;
        for (const ScriptLine& l : lines) ok = runAction(l.action, l.args) && ok;
        return ok;
    } catch (const std::exception& e) {
        log(LogEntry::Error, e.what());
        return false;
    }
}

void Studio::runScriptFile(const std::string& path) {
    const std::string text = readFile(path);
    const auto lines = parseScript(text, path, fs::absolute(path).parent_path().string());
    runScript(m_actions, m_session, lines, path, [this](const ScriptLine& l) {
        m_session.pruneSelection();
        log(LogEntry::Info, "script line " + std::to_string(l.number) + ": " + l.action);
    });
    requestRedraw();
}

void Studio::invoke(const std::string& id) {
    const Action* a = m_actions.find(id);
    if (!a) return;
    auto prompt = [this, &id](std::string label, std::string key, std::string value = {}) {
        m_prompt = {id, std::move(label), std::move(key), std::move(value), true, true};
    };
    if (id == "autosplit") {
        runAction(id, autoSplitArgs());
    } else if (id == "save" && m_session.projectPath().empty()) {
        if (!m_defaultSavePath.empty()) {
            ActionArgs args;
            args.positional = {m_defaultSavePath};
            if (runAction("save", args)) {
                addRecent(m_defaultSavePath);
                log(LogEntry::Info, "saved " + m_defaultSavePath);
            }
        } else {
            prompt("Save project as", "", "facade.fenestra");
        }
    } else if (id == "save") {
        if (runAction("save")) log(LogEntry::Info, "saved " + m_session.projectPath());
    } else if (id == "open" || id == "open-image" || id == "open-file") {
        m_prompt = {"open-file", "Open image or project", "", "", true, true};
    } else if (id == "save-as") {
        prompt("Save project as", "", m_session.projectPath().empty() ? "facade.fenestra" : m_session.projectPath());
    } else if (id == "export-obj") {
        prompt("Export model to (.obj or .glb)", "", "facade.obj");
    } else if (id == "city-open") {
        prompt("Open city model tile (.gml, .city.json, .jsonl)", "", "tile.city.json");
    } else if (id == "export-labels") {
        prompt("Export label map to", "", "labels.png");
    } else if (id == "group-create" || id == "sync-group-create") {
        prompt(id == "group-create" ? "New group name" : "New sync-group name", "name", id == "group-create" ? "group" : "sync");
    } else if (id == "screenshot") {
        prompt("Screenshot to", "", "fenestra.png");
    } else {
        runAction(id);
    }
}

ActionArgs Studio::autoSplitArgs() const {
    static const char* modes[] = {"paper", "improved", "grid"};
    ActionArgs args;
    const int mode = std::clamp(m_autoSplit.mode, 0, 2);
    args.named["dir"] = toString(m_autoSplit.direction);
    // k = 0 means automatic; only the grid mode has that, the clustering modes then use their 2.
    if (m_autoSplit.k > 0 || mode == 2) args.named["k"] = std::to_string(m_autoSplit.k);
    if (m_autoSplit.lambda >= 0) args.named["lambda"] = std::to_string(m_autoSplit.lambda);
    args.named["mode"] = modes[mode];
    return args;
}

void Studio::startAutoSplitPreview() {
    const ActionArgs args = autoSplitArgs();
    AutoSplitPreview p;
    p.plan = planAutoSplit(m_session, *m_images, args.shapesOrSelection(m_session), args.direction(), autoSplitParamsFromArgs(args));
    m_autoSplitPreview = std::move(p);
    requestRedraw();
}

void Studio::nextAutoSplitAlternative() {
    if (!m_autoSplitPreview) throw InvalidStateError("no auto-split preview: press A first");
    AutoSplitPreview& p = *m_autoSplitPreview;
    p.index = (p.index + 1) % static_cast<int>(p.plan.options.size());
    requestRedraw();
}

int Studio::acceptAutoSplitPreview() {
    if (!m_autoSplitPreview) throw InvalidStateError("no auto-split preview to accept: press A first");
    const AutoSplitPreview p = std::move(*m_autoSplitPreview);
    m_autoSplitPreview.reset();
    requestRedraw();
    return applyAutoSplitPlan(m_session, p.plan, p.index);
}

void Studio::cancelAutoSplitPreview() {
    if (m_autoSplitPreview) requestRedraw();
    m_autoSplitPreview.reset();
}

bool Studio::openFile(const std::string& path) {
    const std::string ext = lower(fs::path(path).extension().string());
    for (const auto& o : m_extensions.openers)
        if (o.accepts(ext)) {
            try {
                o.open(*this, path);
                addRecent(path);
                return true;
            } catch (const std::exception& e) {
                log(LogEntry::Error, path + ": " + e.what());
                return false;
            }
        }
    ActionArgs a;
    a.positional = {path};
    bool ok = false;
    if (isImageExtension(ext)) {
        ok = runAction("open-image", a);
    } else if (ext == ".fenestra" || ext == ".json") {
        if (m_session.modified()) log(LogEntry::Info, "the previous project had unsaved changes; they are in the recovery file until the next autosave");
        ok = runAction("open", a);
    } else {
        log(LogEntry::Error, path + ": unknown file type '" + ext + "' (images: png, jpg, tif…; projects: .fenestra)");
        return false;
    }
    if (ok) {
        addRecent(path);
        log(LogEntry::Info, "opened " + path);
        if (auto* v = dynamic_cast<FacadeView*>(view("Façade"))) v->fit();
    }
    return ok;
}

void Studio::log(LogEntry::Level level, std::string text) {
    m_status = text;
    m_log.push_back({level, std::move(text)});
    while (m_log.size() > 500) m_log.pop_front();
    if (level == LogEntry::Error || m_options.verbose) std::fprintf(stderr, "fenestra: %s\n", m_log.back().text.c_str());
}

void Studio::setTool(Tool t) {
    m_tool = t;
    if (auto* v = dynamic_cast<FacadeView*>(view("Façade"))) v->cancelPending();
    requestRedraw();
}

View* Studio::view(const std::string& name) {
    for (auto& v : m_views)
        if (v->name() == name) return v.get();
    return nullptr;
}

void Studio::togglePreview() {
    if (m_secondary >= 0) {
        m_secondary = -1;
    } else {
        for (std::size_t i = 0; i < m_views.size(); ++i)
            if (m_views[i]->name() == "3-D preview") m_secondary = static_cast<int>(i);
    }
    requestRedraw();
}

void Studio::requestQuit() {
    if (m_session.modified() && !m_session.document().facades().empty())
        m_quitPrompt = true;
    else
        m_quit = true;
}

std::string Studio::statusLine() const {
    const OperationLog& l = m_session.document().log();
    if (m_autoSplitPreview) {
        const AutoSplitPreview& p = *m_autoSplitPreview;
        const AutoSplitPlan::Option& o = p.plan.options[static_cast<std::size_t>(p.index)];
        char buf[320];
        std::snprintf(buf, sizeof buf, "Auto-split preview %d/%zu: %s, %d line(s)  |  N next, Enter or A apply, Esc cancel", p.index + 1,
                      p.plan.options.size(), o.description.c_str(), o.lines);
        return buf;
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "split-ops %d  selection-ops %d  attribute-ops %d  undo %d  modeling time %d:%02d  |  %zu shapes, %zu selected%s",
                  l.splitOps, l.selectionOps, l.attributeOps, l.undoOps, int(l.modelingSeconds) / 60, int(l.modelingSeconds) % 60,
                  m_session.document().tree().size(), m_session.selection().size(), m_session.modified() ? "  (modified)" : "");
    return buf;
}

// ---- files -----------------------------------------------------------------------------------

std::string Studio::stateDir() const {
    if (!m_options.stateDir.empty()) return m_options.stateDir;
    if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) return (fs::path(x) / "fenestra").string();
    if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".local/state/fenestra").string();
    return (fs::temp_directory_path() / "fenestra-state").string();
}

std::string Studio::recoveryPath() const { return (fs::path(stateDir()) / "recovery.fenestra").string(); }

void Studio::autosaveNow() {
    if (m_session.document().revision() == m_autosavedRevision) return;
    try {
        fs::create_directories(stateDir());
        saveProject(m_session.document(), recoveryPath());
        m_autosavedRevision = m_session.document().revision();
    } catch (const std::exception& e) {
        log(LogEntry::Error, std::string("autosave failed: ") + e.what());
    }
}

void Studio::maybeAutosave() {
    if (!m_options.enableAutosave) return;
    const double now = OperationLog::monotonicSeconds();
    if (now - m_lastAutosave < m_options.autosaveSeconds) return;
    m_lastAutosave = now;
    if (m_session.modified()) autosaveNow();
}

bool Studio::recoveryAvailable() const {
    std::error_code ec;
    return fs::exists(recoveryPath(), ec);
}

bool Studio::recoverLastSession() {
    try {
        m_session.replaceDocument(loadProject(recoveryPath()), "");
        loadProjectScans();
        log(LogEntry::Info, "recovered the last session from " + recoveryPath() + " (save it under a name)");
        if (auto* v = dynamic_cast<FacadeView*>(view("Façade"))) v->fit();
        requestRedraw();
        return true;
    } catch (const std::exception& e) {
        log(LogEntry::Error, std::string("recovery failed: ") + e.what());
        return false;
    }
}

void Studio::discardRecovery() {
    std::error_code ec;
    fs::remove(recoveryPath(), ec);
}

void Studio::loadRecent() {
    std::ifstream in(fs::path(stateDir()) / "recent.txt");
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) m_recent.push_back(line);
}

void Studio::addRecent(const std::string& path) {
    std::error_code ec;
    const std::string abs = fs::absolute(path, ec).lexically_normal().string();
    m_recent.erase(std::remove(m_recent.begin(), m_recent.end(), abs), m_recent.end());
    m_recent.insert(m_recent.begin(), abs);
    if (m_recent.size() > 10) m_recent.resize(10);
    if (!m_options.enableAutosave) return;  // scripts and tests leave the user's list alone
    try {
        fs::create_directories(stateDir());
        std::string text;
        for (const auto& r : m_recent) text += r + "\n";
        writeFileAtomically((fs::path(stateDir()) / "recent.txt").string(), text);
    } catch (const std::exception&) {
        // A read-only state dir only costs the recent list; not worth interrupting the user.
    }
}

// ---- graphics --------------------------------------------------------------------------------

void Studio::initGraphics(int width, int height, bool visible) {
    m_context = std::make_unique<render::GlContext>(render::ContextOptions{width, height, visible, "Fenestra"});
    GLFWwindow* w = m_context->window();
    // Our callbacks first: ImGui's backend chains to them when it installs its own.
    glfwSetCursorPosCallback(w, onAnyEvent);
    glfwSetScrollCallback(w, onAnyEvent);
    glfwSetMouseButtonCallback(w, onButton);
    glfwSetKeyCallback(w, onKey);
    glfwSetCharCallback(w, onChar);
    glfwSetWindowSizeCallback(w, onSize);
    glfwSetCursorEnterCallback(w, onEnter);
    glfwSetWindowFocusCallback(w, onFocus);
    glfwSetDropCallback(w, onDrop);
    g_dropTarget = this;
    IMGUI_CHECKVERSION();
    m_imgui = ImGui::CreateContext();
    ImGui::SetCurrentContext(m_imgui);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is fixed (StudioLayout); no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 0.0f;
    ImGui_ImplGlfw_InitForOpenGL(w, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    m_imguiReady = true;
    for (const auto& f : m_extensions.views) m_views.push_back(f(*this));
    for (const auto& f : m_extensions.panels) m_panels.push_back(f(*this));
    if (m_views.size() > 1 && m_secondary >= static_cast<int>(m_views.size())) m_secondary = -1;
}

StudioLayout Studio::layout() const {
    int w = 1280, h = 800;
    if (m_context) glfwGetWindowSize(m_context->window(), &w, &h);
    return StudioLayout::compute(w, h, m_secondary > 0 && m_secondary < static_cast<int>(m_views.size()));
}

void Studio::renderViews(int fbW, int fbH) {
    const StudioLayout l = layout();
    glDisable(GL_SCISSOR_TEST);
    glViewport(0, 0, fbW, fbH);
    glClearColor(0.11f, 0.11f, 0.12f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (!m_views.empty()) {
        render::beginView(l.primary, fbH, {0.16f, 0.16f, 0.18f, 1.0f});
        m_views[0]->render(l.primary, fbH);
        render::endView();
    }
    if (m_secondary > 0 && m_secondary < static_cast<int>(m_views.size())) {
        render::beginView(l.secondary, fbH, {0.20f, 0.22f, 0.26f, 1.0f});
        m_views[static_cast<std::size_t>(m_secondary)]->render(l.secondary, fbH);
        render::endView();
    }
}

void Studio::makeCurrent() {
    if (m_context) m_context->makeCurrent();
    if (m_imgui) ImGui::SetCurrentContext(m_imgui);
}

void Studio::uiPass() {
    makeCurrent();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    buildUi();
    ImGui::Render();
}

void Studio::runWindow() {
    GLFWwindow* w = m_context->window();
    unsigned long seen = ~0ul;
    while (!m_quit) {
        glfwWaitEventsTimeout(m_redrawFrames > 0 ? 0.0 : 0.5);
        if (glfwWindowShouldClose(w)) {
            glfwSetWindowShouldClose(w, GLFW_FALSE);
            requestQuit();
            requestRedraw();
        }
        maybeAutosave();
        const bool animating = std::any_of(m_views.begin(), m_views.end(), [](const auto& v) { return v->animating(); });
        if (g_events == seen && m_redrawFrames <= 0 && !animating) continue;  // idle: nothing to draw
        // ImGui needs a frame or two after an event to settle (hover, popups): keep a short tail.
        if (g_events != seen) requestRedraw(3);
        seen = g_events;
        --m_redrawFrames;
        uiPass();
        int fbW = 0, fbH = 0;
        glfwGetFramebufferSize(w, &fbW, &fbH);
        render::RenderTarget::bindDefault(fbW, fbH);
        renderViews(fbW, fbH);
        glDisable(GL_SCISSOR_TEST);
        glViewport(0, 0, fbW, fbH);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glfwSwapBuffers(w);
    }
    if (m_options.enableAutosave) discardRecovery();  // clean exit: nothing to recover
}

ImageRgb8 Studio::renderOffscreen(int frames) {
    if (!m_context) throw InvalidStateError("no graphics context (initGraphics first)");
    makeCurrent();
    int fbW = 0, fbH = 0;
    glfwGetFramebufferSize(m_context->window(), &fbW, &fbH);
    if (!m_offscreen)
        m_offscreen = std::make_unique<render::RenderTarget>(fbW, fbH);
    else
        m_offscreen->resize(fbW, fbH);
    for (int i = 0; i < frames; ++i) {
        glfwPollEvents();
        uiPass();
        m_offscreen->bind();
        renderViews(fbW, fbH);
        glDisable(GL_SCISSOR_TEST);
        glViewport(0, 0, fbW, fbH);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }
    glFinish();
    ImageRgb8 img = m_offscreen->readPixels();
    render::RenderTarget::bindDefault(fbW, fbH);
    return img;
}

}  // namespace fenestra
