#include "render/mesh_preview_renderer.h"

#include "model/error.h"

#include <epoxy/gl.h>

#include <chrono>
#include <cmath>

namespace fenestra::render {
namespace {

glm::dvec3 toDrawing(const glm::dvec3& p) { return {p.x, p.z, -p.y}; }

// Newell's normal: robust for non-convex and slightly non-planar polygons.
glm::dvec3 newellNormal(const std::vector<glm::dvec3>& p) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const glm::dvec3& a = p[i];
        const glm::dvec3& b = p[(i + 1) % p.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

// Ear clipping of a simple polygon given in 2-D, counter-clockwise. Appends index triples; falls
// back to a fan for what it cannot clip (self-touching outlines), so something is always drawn.
void earClip(const std::vector<glm::dvec2>& q, std::vector<int>& tris) {
    std::vector<int> idx(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) idx[i] = static_cast<int>(i);
    std::size_t guard = 0;
    while (idx.size() > 3 && guard++ < q.size() * q.size()) {
        bool clipped = false;
        for (std::size_t i = 0; i < idx.size(); ++i) {
            const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
            if (cross2(q[a], q[b], q[c]) <= 1e-14) continue;  // reflex or degenerate corner
            bool inside = false;
            for (int o : idx) {
                if (o == a || o == b || o == c) continue;
                if (cross2(q[a], q[b], q[o]) >= 0 && cross2(q[b], q[c], q[o]) >= 0 && cross2(q[c], q[a], q[o]) >= 0) {
                    inside = true;
                    break;
                }
            }
            if (inside) continue;
            tris.insert(tris.end(), {a, b, c});
            idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
            clipped = true;
            break;
        }
        if (!clipped) break;
    }
    for (std::size_t i = 1; i + 1 < idx.size(); ++i) tris.insert(tris.end(), {idx[0], idx[i], idx[i + 1]});
}

}  // namespace

bool drawingBounds(const Mesh& mesh, glm::dvec3& lo, glm::dvec3& hi) {
    if (mesh.vertices.empty()) return false;
    lo = glm::dvec3(1e300);
    hi = glm::dvec3(-1e300);
    for (const glm::dvec3& v : mesh.vertices) {
        const glm::dvec3 p = toDrawing(v);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return true;
}

void appendMeshTriangles(const Mesh& mesh, const glm::dvec3& centre, std::vector<Vertex>& out) {
    std::vector<glm::dvec3> poly;
    std::vector<glm::dvec2> flat;
    std::vector<int> tris;
    for (const auto& face : mesh.faces) {
        if (face.size() < 3) continue;
        poly.clear();
        bool valid = true;
        for (std::uint32_t i : face) {
            if (i >= mesh.vertices.size()) {
                valid = false;
                break;
            }
            poly.push_back(toDrawing(mesh.vertices[i]) - centre);
        }
        if (!valid) continue;
        const glm::dvec3 nn = newellNormal(poly);
        const double len = glm::length(nn);
        if (!(len > 1e-18)) continue;
        const glm::dvec3 n = nn / len;
        tris.clear();
        if (poly.size() == 3) {
            tris = {0, 1, 2};
        } else {
            // Project onto the face plane with a right-handed basis so CCW stays CCW.
            const glm::dvec3 a = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            const glm::dvec3 u = glm::normalize(glm::cross(a, n)), v = glm::cross(n, u);
            flat.clear();
            for (const glm::dvec3& p : poly) flat.push_back({glm::dot(p, u), glm::dot(p, v)});
            earClip(flat, tris);
        }
        const glm::vec4 normal(glm::vec3(n), 0.0f);
        for (int t : tris) out.push_back({glm::vec3(poly[static_cast<std::size_t>(t)]), normal, {}});
    }
}

void appendMeshEdges(const Mesh& mesh, const glm::dvec3& centre, std::vector<Vertex>& out) {
    for (const auto& face : mesh.faces)
        for (std::size_t i = 0; i < face.size(); ++i) {
            const std::uint32_t a = face[i], b = face[(i + 1) % face.size()];
            if (a >= mesh.vertices.size() || b >= mesh.vertices.size()) continue;
            out.push_back({glm::vec3(toDrawing(mesh.vertices[a]) - centre), glm::vec4(0.0f), {}});
            out.push_back({glm::vec3(toDrawing(mesh.vertices[b]) - centre), glm::vec4(0.0f), {}});
        }
}

MeshPreviewRenderer::MeshPreviewRenderer() : m_shader(ShaderProgram::fromEmbedded("scan_mesh")) {}

bool MeshPreviewRenderer::setMesh(const Mesh& mesh, std::uint64_t version) {
    if (version == m_version) return false;
    const auto t0 = std::chrono::steady_clock::now();
    m_version = version;
    m_hasMesh = drawingBounds(mesh, m_lo, m_hi);
    const glm::dvec3 centre = m_hasMesh ? 0.5 * (m_lo + m_hi) : glm::dvec3(0.0);
    std::vector<Vertex> tris, edges;
    tris.reserve(mesh.faces.size() * 6);
    appendMeshTriangles(mesh, centre, tris);
    appendMeshEdges(mesh, centre, edges);
    m_lastTriangulateMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    m_triangles.upload(tris, Primitive::Triangles);
    m_edges.upload(edges, Primitive::Lines);
    ++m_uploads;
    m_lastUploadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return true;
}

void MeshPreviewRenderer::frame(OrbitCamera& cam, float aspect) const {
    const glm::dvec3 size = m_hasMesh ? m_hi - m_lo : glm::dvec3(1.0);
    cam.target = glm::vec3(0.0f);  // the mesh is drawn about its bounding-box centre
    const float radius = std::max(float(glm::length(size) * 0.5), 0.05f);
    const float halfY = glm::radians(cam.fovYDegrees * 0.5f);
    const float halfX = std::atan(std::tan(halfY) * std::max(aspect, 1e-3f));
    cam.distance = radius / std::tan(std::min(halfX, halfY)) * 1.05f;
    cam.yaw = -0.5f;
    cam.pitch = 0.3f;
}

void MeshPreviewRenderer::draw(const OrbitCamera& cam, const ViewRect& view, const glm::vec3& colour, bool edges) {
    if (!m_hasMesh) return;
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    m_shader.use();
    m_shader.set("u_mvp", cam.projection(float(view.width) / float(std::max(1, view.height))) * cam.view());
    m_shader.set("u_lightDir", glm::normalize(glm::vec3(-0.4f, 0.7f, 0.6f)));
    m_shader.set("u_lit", 1);
    m_shader.set("u_color", glm::vec4(colour, 1.0f));
    // Edges are drawn on top of their faces: push the faces back a little.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    m_triangles.draw();
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (edges) {
        m_shader.set("u_lit", 0);
        m_shader.set("u_color", glm::vec4(0.12f, 0.12f, 0.14f, 0.9f));
        m_edges.draw();
    }
    glDisable(GL_DEPTH_TEST);
}

// ---- TextureTarget ---------------------------------------------------------------------------

TextureTarget::TextureTarget(int w, int h) : m_width(std::max(1, w)), m_height(std::max(1, h)) { create(); }
TextureTarget::~TextureTarget() { destroy(); }

void TextureTarget::create() {
    glGenTextures(1, &m_texture);
    glBindTexture(GL_TEXTURE_2D, m_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, m_width, m_height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenRenderbuffers(1, &m_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, m_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, m_width, m_height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    GLint previous = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
    glGenFramebuffers(1, &m_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m_texture, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, m_depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        destroy();
        throw InvalidStateError("texture render target " + std::to_string(m_width) + "x" + std::to_string(m_height) + " is incomplete (status " +
                                std::to_string(status) + ")");
    }
}

void TextureTarget::destroy() {
    if (m_fbo) glDeleteFramebuffers(1, &m_fbo);
    if (m_texture) glDeleteTextures(1, &m_texture);
    if (m_depth) glDeleteRenderbuffers(1, &m_depth);
    m_fbo = m_texture = m_depth = 0;
}

void TextureTarget::resize(int w, int h) {
    w = std::max(1, w);
    h = std::max(1, h);
    if (w == m_width && h == m_height) return;
    destroy();
    m_width = w;
    m_height = h;
    create();
}

void TextureTarget::begin(const glm::vec4& clear) {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &m_previousFbo);
    glGetIntegerv(GL_VIEWPORT, m_previousViewport);
    m_previousScissor = glIsEnabled(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glDisable(GL_SCISSOR_TEST);
    glViewport(0, 0, m_width, m_height);
    glClearColor(clear.r, clear.g, clear.b, clear.a);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void TextureTarget::end() {
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(m_previousFbo));
    glViewport(m_previousViewport[0], m_previousViewport[1], m_previousViewport[2], m_previousViewport[3]);
    if (m_previousScissor) glEnable(GL_SCISSOR_TEST);
}

ImageRgb8 TextureTarget::readPixels() const {
    GLint previous = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
    std::vector<unsigned char> rgba(static_cast<std::size_t>(m_width) * m_height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, m_width, m_height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
    ImageRgb8 img(m_width, m_height);
    for (int y = 0; y < m_height; ++y)
        for (int x = 0; x < m_width; ++x) {
            const unsigned char* s = &rgba[(static_cast<std::size_t>(m_height - 1 - y) * m_width + x) * 4];
            unsigned char* d = &img.data[(static_cast<std::size_t>(y) * m_width + x) * 3];
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
        }
    return img;
}

}  // namespace fenestra::render
