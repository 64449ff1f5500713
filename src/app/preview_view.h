#pragma once
// The 2.5-D preview view: leaves extruded by depth, textured with the photo, orbit camera
// (left drag orbits, right/middle drag pans, wheel dollies). It rebuilds its mesh when the
// document revision changes, so a depth edit shows at once.

#include "app/view.h"
#include "render/preview_renderer.h"

namespace fenestra {

class PreviewView : public View {
public:
    explicit PreviewView(Studio& studio);
    std::string name() const override { return "3-D preview"; }
    void input(const ViewInput& in, const render::ViewRect& rect) override;
    void render(const render::ViewRect& rect, int framebufferHeight) override;
    void reframe() { m_framePending = true; }

private:
    Studio& m_studio;
    std::unique_ptr<render::PreviewRenderer> m_renderer;
    render::OrbitCamera m_camera;
    bool m_framePending = true;
    std::size_t m_facadeCount = 0;
};

}  // namespace fenestra
