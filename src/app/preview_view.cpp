#include "app/preview_view.h"

#include "app/studio.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace fenestra {

PreviewView::PreviewView(Studio& studio) : m_studio(studio), m_renderer(std::make_unique<render::PreviewRenderer>(studio.images())) {}

void PreviewView::input(const ViewInput& in, const render::ViewRect&) {
    if (in.down[0] && (in.dx != 0 || in.dy != 0)) {
        m_camera.orbit(float(-in.dx * 0.01), float(in.dy * 0.01));
        m_studio.requestRedraw();
    }
    if ((in.down[1] || in.down[2]) && (in.dx != 0 || in.dy != 0)) {
        // Pan in the camera plane, scaled so the point under the cursor follows it.
        const glm::mat4 v = m_camera.view();
        const glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
        const float s = m_camera.distance * 0.0015f;
        m_camera.target += (-float(in.dx) * right + float(in.dy) * up) * s;
        m_studio.requestRedraw();
    }
    if (in.wheel != 0 && in.hovered) {
        m_camera.dolly(float(std::pow(0.88, in.wheel)));
        m_studio.requestRedraw();
    }
    if (in.doubleClicked) m_framePending = true;
}

void PreviewView::render(const render::ViewRect& rect, int) {
    const Document& doc = m_studio.session().document();
    if (doc.facades().size() != m_facadeCount) {
        m_facadeCount = doc.facades().size();
        m_framePending = true;
    }
    if (m_framePending && !doc.facades().empty()) {
        render::PreviewRenderer::frame(doc, m_camera, float(rect.width) / float(std::max(1, rect.height)));
        m_framePending = false;
    }
    m_renderer->draw(doc, m_camera, rect);
}

}  // namespace fenestra
