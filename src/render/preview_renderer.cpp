#include "render/preview_renderer.h"

#include "algo/photo/facade_export.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace fenestra::render {

PreviewRenderer::PreviewRenderer(std::shared_ptr<ImageCache> images) : m_shader(ShaderProgram::fromEmbedded("preview")), m_images(std::move(images)) {}

void PreviewRenderer::frame(const Document& doc, OrbitCamera& cam, float aspect) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (std::size_t i = 0; i < doc.facades().size(); ++i)
        for (const TexturedQuad& q : extrudeFacade(doc, i))
            for (const glm::dvec3& p : q.p) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
    if (lo.x > hi.x) {
        lo = glm::dvec3(0);
        hi = glm::dvec3(1);
    }
    cam.target = glm::vec3((lo + hi) * 0.5);
    const float radius = float(glm::length(hi - lo) * 0.5);
    // The narrower of the two fields of view decides (a tall split view is narrow).
    const float halfY = glm::radians(cam.fovYDegrees * 0.5f);
    const float halfX = std::atan(std::tan(halfY) * std::max(aspect, 1e-3f));
    cam.distance = std::max(radius, 0.1f) / std::tan(std::min(halfX, halfY)) * 1.05f;
    cam.yaw = -0.45f;
    cam.pitch = 0.25f;
}

void PreviewRenderer::draw(const Document& doc, const OrbitCamera& cam, const ViewRect& view) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    m_shader.use();
    m_shader.set("u_mvp", cam.projection(float(view.width) / float(std::max(1, view.height))) * cam.view());
    m_shader.set("u_texture", 0);
    m_shader.set("u_lightDir", glm::normalize(glm::vec3(-0.4f, 0.6f, 0.7f)));
    for (std::size_t fi = 0; fi < doc.facades().size(); ++fi) {
        const Facade& f = doc.facades()[fi];
        GpuMesh& mesh = m_cache.get(fi, doc.revision() * 131 + fi, Primitive::Triangles, [&](std::vector<Vertex>& v) {
            for (const TexturedQuad& q : extrudeFacade(doc, fi)) {
                const glm::vec3 n = glm::normalize(glm::cross(glm::vec3(q.p[1] - q.p[0]), glm::vec3(q.p[2] - q.p[0])));
                // uv from the export has v up (OBJ); our textures store the top row first.
                auto vert = [&](int i) { return Vertex{glm::vec3(q.p[i]), glm::vec4(n, 0.0f), glm::vec2(q.uv[i][0], 1.0 - q.uv[i][1])}; };
                for (int i : {0, 1, 2, 0, 2, 3}) v.push_back(vert(i));
            }
        });
        Texture2D* tex = nullptr;
        if (!f.imagePath.empty() && !m_failed.count(f.imagePath)) {
            auto it = m_textures.find(f.imagePath);
            if (it == m_textures.end()) {
                try {
                    auto t = std::make_unique<Texture2D>();
                    t->upload(*m_images->get(f.imagePath));
                    it = m_textures.emplace(f.imagePath, std::move(t)).first;
                } catch (const std::exception&) {
                    m_failed[f.imagePath] = true;  // the 2-D view reports the error
                }
            }
            if (it != m_textures.end()) tex = it->second.get();
        }
        if (tex) tex->bind(0);
        m_shader.set("u_useTexture", tex ? 1 : 0);
        mesh.draw();
    }
    m_cache.evictUntouched();
    glDisable(GL_DEPTH_TEST);
}

}  // namespace fenestra::render
