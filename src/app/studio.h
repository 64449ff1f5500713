#pragma once
// The studio: one editing Session, the action registry that every edit goes through (menus,
// shortcuts, command palette, scripts, tests), the views of the central area and the ImGui panels
// around them, files (open, save, recent, drop, autosave + crash recovery) and the log.
//
// Frame order (Dear ImGui's): poll/wait events → ImGui NewFrame → buildUi() (panels, then view
// input when !io.WantCaptureMouse / !io.WantCaptureKeyboard) → ImGui::Render → renderViews() →
// ImGui_ImplOpenGL3_RenderDrawData → swap. runWindow() does this for a visible window and redraws
// only when an event arrived or something changed; renderOffscreen() does it into an FBO for
// --screenshot, tests and benchmarks.

#include "algo/algo_actions.h"
#include "app/city_tile.h"
#include "app/template_studio.h"
#include "app/view.h"
#include "render/engine.h"

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct ImGuiContext;

namespace fenestra {

enum class Tool { Select, SplitH, SplitV, RemoveLine, Polygon, Rectify };
const char* toolName(Tool t);

/// Fixed layout of the window: menu bar, tool bar, left and right panel columns, status bar, and
/// the central area split between the primary and the optional secondary view.
struct StudioLayout {
    render::ViewRect toolbar, left, right, status, central, primary, secondary;
    static constexpr int kMenuHeight = 22;
    static constexpr int kToolbarHeight = 64;
    static constexpr int kLeftWidth = 270;
    static constexpr int kRightWidth = 300;
    static constexpr int kStatusHeight = 26;
    static StudioLayout compute(int windowWidth, int windowHeight, bool secondary);
};

struct StudioOptions {
    bool enableAutosave = true;       // off for scripts/screenshots/tests
    bool offerRecovery = true;
    double autosaveSeconds = 60.0;
    bool verbose = false;             // every action and message also on stderr (--verbose)
    std::string stateDir;             // empty: $XDG_STATE_HOME/fenestra or ~/.local/state/fenestra
};

struct LogEntry {
    enum Level { Info, Error } level = Info;
    std::string text;
};

struct AutoSplitSettings {
    SplitDirection direction = SplitDirection::Horizontal;
    int k = 0;             // 0: automatic (grid mode); paper/improved use 2 then
    float lambda = -1.0f;  // < 0: the mode's default
    int mode = 2;          // 0 paper, 1 improved, 2 grid (the default: best on real photos, docs/autosplit.md)
};

/// An automatic split shown in the façade view but not applied yet (key A): its ranked
/// alternatives, the one on screen, and the selection it was computed for. N shows the next-best,
/// Enter (or A again) applies the one shown as ONE undo step, Esc drops it. Any document change
/// drops it too.
struct AutoSplitPreview {
    AutoSplitPlan plan;
    int index = 0;
};

class Studio {
public:
    explicit Studio(StudioOptions options = {});
    ~Studio();

    Session& session() { return m_session; }
    const Session& session() const { return m_session; }
    const ActionRegistry& actions() const { return m_actions; }
    std::shared_ptr<ImageCache> images() const { return m_images; }
    /// Templates, sculpt preview and background jobs of issue 6 (app/template_studio.h).
    TemplateStudio& templateStudio() { return m_templateStudio; }
    const TemplateStudio& templateStudio() const { return m_templateStudio; }
    /// The city model tile of the City view (app/city_tile.h, issue 13); empty until city-open.
    CityTile& cityTile() { return m_cityTile; }
    const CityTile& cityTile() const { return m_cityTile; }

    /// Runs a registry action; an error is logged (and shown in the status bar), never thrown.
    /// Returns whether it succeeded.
    bool runAction(const std::string& id, const ActionArgs& args = {});
    /// Parses one script line ("split 0 dir=h at=120") and runs it like runAction.
    bool runLine(const std::string& line);
    /// Runs a script file; throws what runScript throws (used by --script, which must fail loudly).
    void runScriptFile(const std::string& path);
    /// What a menu entry, shortcut or palette click does: runs the action with the arguments the
    /// UI supplies (tool-bar parameters for autosplit), or asks for a missing path/name first.
    void invoke(const std::string& id);

    /// Opens an image, a project, or anything a registered opener accepts. Errors are logged.
    bool openFile(const std::string& path);

    void log(LogEntry::Level level, std::string text);
    const std::deque<LogEntry>& logEntries() const { return m_log; }

    // ---- view state shared by views and panels ----
    Tool tool() const { return m_tool; }
    void setTool(Tool t);
    AutoSplitSettings& autoSplit() { return m_autoSplit; }
    /// The tool-bar auto-split parameters as action arguments (dir, k, lambda, mode).
    ActionArgs autoSplitArgs() const;
    /// The pending auto-split preview, or nullptr.
    const AutoSplitPreview* autoSplitPreview() const { return m_autoSplitPreview ? &*m_autoSplitPreview : nullptr; }
    /// Computes the ranked alternatives for the selection with the tool-bar parameters and shows
    /// the best as a preview (the document is unchanged). Throws what planAutoSplit throws.
    void startAutoSplitPreview();
    /// Shows the next-ranked alternative (wraps around). Throws InvalidStateError without a preview.
    void nextAutoSplitAlternative();
    /// Applies the alternative shown as one undo step, ends the preview; returns the lines added.
    /// Throws InvalidStateError without a preview (or when the document changed meanwhile).
    int acceptAutoSplitPreview();
    /// Drops the preview (no-op without one).
    void cancelAutoSplitPreview();
    int fillMode() const { return m_fillMode; }  // render::FillMode as int
    void setFillMode(int m) { m_fillMode = m; requestRedraw(); }
    View* view(const std::string& name);
    std::vector<std::unique_ptr<View>>& views() { return m_views; }
    void setSecondaryView(int index) { m_secondary = index; requestRedraw(); }
    int secondaryView() const { return m_secondary; }
    void requestRedraw(int frames = 2) { m_redrawFrames = std::max(m_redrawFrames, frames); }
    void requestQuit();
    /// Whether `glfwKey` was pressed this frame (from the key queue; false while a text field has
    /// the keyboard). Views use it for Enter/Esc so short taps are never lost.
    bool keyPressedThisFrame(int glfwKey) const;
    bool quitRequested() const { return m_quit; }
    void openPalette() { m_paletteOpen = true; m_paletteFocus = true; }
    void toggleHelp() { m_helpOpen = !m_helpOpen; }
    void togglePreview();
    std::string statusLine() const;

    // ---- window / offscreen ----
    /// Creates the GL context (visible or hidden), ImGui and the views. Throws InvalidStateError.
    void initGraphics(int width, int height, bool visible);
    /// The interactive loop; returns when the user quits (after the unsaved-changes prompt).
    void runWindow();
    /// Renders `frames` full frames (UI + views) into an offscreen target of the window size and
    /// returns the last one. Throws InvalidStateError without graphics.
    ImageRgb8 renderOffscreen(int frames = 3);
    /// One ImGui pass (NewFrame … Render) without drawing; what the benchmark times.
    void uiPass();
    /// Only the views (no ImGui) into the current framebuffer.
    void renderViews(int fbWidth, int fbHeight);
    StudioLayout layout() const;
    /// Where the next Ctrl+S saves when the project has no file yet (fenestra --save-path).
    void setDefaultSavePath(std::string p) { m_defaultSavePath = std::move(p); }

    // ---- files ----
    const std::vector<std::string>& recentFiles() const { return m_recent; }
    std::string stateDir() const;
    std::string recoveryPath() const;
    /// Writes the recovery file now if the document changed since the last autosave.
    void autosaveNow();
    /// True when a recovery file from a session that did not end cleanly exists.
    bool recoveryAvailable() const;
    bool recoverLastSession();
    void discardRecovery();

private:
    /// Loads the scan layers an opened project names (io/scan_layer_io.h); problems go to the log.
    void loadProjectScans();
    void buildUi();
    void menuBar();
    void toolbarWindow(const StudioLayout& l);
    void leftPanels(const StudioLayout& l);
    void rightPanels(const StudioLayout& l);
    void statusBar(const StudioLayout& l);
    void popups();
    void shapeTreeNode(NodeId id);
    void groupsPanel();
    void attributesPanel();
    void historyPanel();
    void logPanel();
    void helpWindow();
    void paletteWindow();
    void handleShortcuts();
    void dispatchViewInput(const StudioLayout& l);
    void addRecent(const std::string& path);
    void loadRecent();
    void maybeAutosave();

    StudioOptions m_options;
    std::shared_ptr<ImageCache> m_images;
    ActionRegistry m_actions;
    Session m_session;
    StudioExtensions m_extensions;
    CityTile m_cityTile;
    std::deque<LogEntry> m_log;
    std::string m_status;

    std::unique_ptr<render::GlContext> m_context;
    std::unique_ptr<render::RenderTarget> m_offscreen;
    bool m_imguiReady = false;
    ImGuiContext* m_imgui = nullptr;  // each studio owns its ImGui context (tests run several)
    void makeCurrent();
    std::vector<std::unique_ptr<View>> m_views;
    std::vector<std::unique_ptr<Panel>> m_panels;
    int m_secondary = -1;
    int m_activeView = -1;  // view that owns the current mouse drag

    Tool m_tool = Tool::Select;
    AutoSplitSettings m_autoSplit;
    std::optional<AutoSplitPreview> m_autoSplitPreview;
    int m_fillMode = 0;
    int m_redrawFrames = 2;
    bool m_quit = false;
    bool m_quitPrompt = false;
    bool m_paletteOpen = false;
    bool m_paletteFocus = false;
    bool m_helpOpen = false;
    bool m_recoveryPrompt = false;
    std::string m_paletteFilter;
    std::vector<std::pair<int, int>> m_frameKeys;  // this frame's key presses for views

    // A pending action that needs a path or name from the user (the prompt popup).
    struct Prompt {
        std::string actionId;
        std::string label;     // "Project path", "Group name" …
        std::string key;       // named argument, or "" for the first positional word
        std::string value;
        bool open = false;
        bool focus = false;
    } m_prompt;

    std::vector<std::string> m_recent;
    std::string m_defaultSavePath;
    double m_lastAutosave = 0.0;
    std::uint64_t m_autosavedRevision = 0;
    std::uint64_t m_lastRevision = ~0ull;

    // Attribute editor buffers (Attributes panel).
    float m_editDepth = 0.0f;
    int m_editMaterial = 0;
    int m_editClass = 0;
    std::string m_groupName;
    std::string m_renameBuffer;
    GroupId m_renaming = kNoGroup;

    // Last member: built after m_actions (it registers its actions there), destroyed first, while
    // the GL context still exists (it owns the template editor's preview target).
    TemplateStudio m_templateStudio{m_actions, *this};

    friend class StudioTestAccess;
};

/// Key presses (GLFW key, GLFW modifier bits) since the last frame, recorded by the window's key
/// callback. Shortcuts read this queue rather than ImGui's key state, because Dear ImGui 1.86 has
/// no input queue: a tap whose press and release arrive in one event poll would be lost.
std::vector<std::pair<int, int>>& studioKeyQueue();

/// Adds the studio's own actions (tools, view, palette, help, save-as, quit, screenshot) to its
/// registry (studio_actions.cpp).
void registerStudioActions(ActionRegistry& registry, Studio& studio);

}  // namespace fenestra
