#pragma once
// The studio's view and panel interfaces. A View draws with the render engine (render/engine.h)
// into a rectangle of the central area and handles the mouse and keys there; a Panel is an ImGui
// window. Other modules add theirs in app_views.cpp (one line each, see registerStudioViews):
// the façade view and the 2.5-D preview are registered there; the scan viewer (issue 4) adds its
// point-cloud/mesh view the same way.
//
// Input contract: the studio calls View::input only when ImGui does not want the mouse/keyboard
// (io.WantCaptureMouse / io.WantCaptureKeyboard are false) and the cursor is inside the view's
// rectangle (or a drag started there). Coordinates are window pixels, origin top-left.

#include "render/engine.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fenestra {
class Studio;

struct ViewInput {
    double mouseX = 0, mouseY = 0;      // window pixels
    double dx = 0, dy = 0;              // mouse motion since last frame
    double wheel = 0;                   // wheel steps this frame (+ = away from the user)
    bool pressed[3] = {false, false, false};   // went down this frame: left, right, middle
    bool released[3] = {false, false, false};
    bool down[3] = {false, false, false};
    bool doubleClicked = false;         // left
    bool ctrl = false, shift = false, alt = false;
    bool hovered = false;               // cursor inside the view's rectangle
};

class View {
public:
    virtual ~View() = default;
    /// Shown in the view selector ("Façade", "3-D preview", "Scan" …).
    virtual std::string name() const = 0;
    /// Mouse and keys for this frame (see the input contract above). Edits go through
    /// Studio::runAction, never to the document directly.
    virtual void input(const ViewInput& in, const render::ViewRect& rect) = 0;
    /// Draws into the current framebuffer; beginView(rect, …) has been called (cleared, scissored).
    virtual void render(const render::ViewRect& rect, int framebufferHeight) = 0;
    /// ImGui content for the view's own bar (above it); optional.
    virtual void toolbar() {}
    /// True while the view animates or waits for data; the studio then keeps redrawing.
    virtual bool animating() const { return false; }
};

class Panel {
public:
    virtual ~Panel() = default;
    virtual std::string title() const = 0;
    /// ImGui content of the panel (inside Begin/End, which the studio calls).
    virtual void draw() = 0;
};

/// A panel whose content is drawn by a function, e.g. a view's own panel() (the City tab).
class FunctionPanel : public Panel {
public:
    FunctionPanel(std::string title, std::function<void()> content) : m_title(std::move(title)), m_content(std::move(content)) {}
    std::string title() const override { return m_title; }
    void draw() override {
        if (m_content) m_content();
    }

private:
    std::string m_title;
    std::function<void()> m_content;
};

using ViewFactory = std::function<std::unique_ptr<View>(Studio&)>;
using PanelFactory = std::function<std::unique_ptr<Panel>(Studio&)>;

/// Where views and panels are registered (app_views.cpp). The studio instantiates them in order.
struct StudioExtensions {
    std::vector<ViewFactory> views;
    std::vector<PanelFactory> panels;
    /// File openers for `fenestra FILE` and File › Open: the first whose `accepts` returns true
    /// for the (lower-case) extension opens the file. Images and projects are built in.
    struct FileOpener {
        std::function<bool(const std::string& extension)> accepts;
        std::function<void(Studio&, const std::string& path)> open;
    };
    std::vector<FileOpener> openers;
};

/// Fills `ext` with every view, panel and opener of the studio (app_views.cpp).
void registerStudioViews(StudioExtensions& ext);

}  // namespace fenestra
