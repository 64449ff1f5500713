#pragma once
// Draws one polygon mesh (model/mesh.h) — a sculpted façade or a template sculpted into a small
// wall block (issue 6) — flat shaded with its edges, seen by an OrbitCamera; and a texture-backed
// offscreen target so a panel can show such a drawing as an ImGui image.
//
// Coordinates: Mesh vertices are metres with +Z up (mesh.h); the OrbitCamera frame of engine.h is
// y up, so vertices are drawn rotated (x, y, z) → (x, z, −y) and relative to the mesh's own
// bounding-box centre (floats stay exact near the origin, large scan shifts do not jitter).
//
// Upload policy: setMesh() uploads only when the caller's version changes. Polygons are ear-clipped
// (non-convex faces draw correctly). Needs a current GL 3.3 context; InvalidStateError for GL errors.

#include "model/mesh.h"
#include "render/engine.h"

#include <cstdint>

namespace fenestra::render {

/// Triangles of `mesh` (ear clipping per polygon, flat face normals in Vertex::color.xyz) in the
/// drawing frame described above, minus `centre` (drawing-frame coordinates). Degenerate faces are
/// skipped. Throws nothing.
void appendMeshTriangles(const Mesh& mesh, const glm::dvec3& centre, std::vector<Vertex>& out);
/// The edges of every face as line segments (same frame).
void appendMeshEdges(const Mesh& mesh, const glm::dvec3& centre, std::vector<Vertex>& out);
/// Bounding box of the mesh in the drawing frame (y up). False for an empty mesh.
bool drawingBounds(const Mesh& mesh, glm::dvec3& lo, glm::dvec3& hi);

class MeshPreviewRenderer {
public:
    MeshPreviewRenderer();

    /// Uploads `mesh` unless `version` equals the last uploaded one. Returns whether it uploaded.
    bool setMesh(const Mesh& mesh, std::uint64_t version);
    /// Draws into the current framebuffer region `view` (beginView first: it needs a depth buffer).
    void draw(const OrbitCamera& camera, const ViewRect& view, const glm::vec3& colour = {0.82f, 0.78f, 0.70f}, bool edges = true);
    /// Points `camera` at the current mesh from the front-left, slightly above, filling `aspect`.
    void frame(OrbitCamera& camera, float aspect) const;

    std::size_t triangleCount() const { return m_triangles.vertexCount() / 3; }
    bool hasMesh() const { return m_hasMesh; }
    double lastUploadMs() const { return m_lastUploadMs; }  // triangulation + upload of the last setMesh
    double lastTriangulateMs() const { return m_lastTriangulateMs; }  // its CPU part (triangles + edges)
    std::size_t uploads() const { return m_uploads; }

private:
    ShaderProgram m_shader;
    GpuMesh m_triangles;
    GpuMesh m_edges;
    std::uint64_t m_version = ~0ull;
    glm::dvec3 m_lo{0.0}, m_hi{0.0};
    bool m_hasMesh = false;
    double m_lastUploadMs = 0.0;
    double m_lastTriangulateMs = 0.0;
    std::size_t m_uploads = 0;
};

/// A framebuffer whose colour attachment is a texture (RGBA8, for ImGui::Image) plus a depth buffer.
class TextureTarget {
public:
    TextureTarget(int width, int height);
    ~TextureTarget();
    TextureTarget(const TextureTarget&) = delete;
    TextureTarget& operator=(const TextureTarget&) = delete;

    void resize(int width, int height);
    /// Binds it as the draw framebuffer, sets the viewport to its size and clears it to `clear`.
    void begin(const glm::vec4& clear);
    /// Rebinds the framebuffer that was bound before begin() and restores the viewport and scissor.
    void end();
    unsigned texture() const { return m_texture; }
    int width() const { return m_width; }
    int height() const { return m_height; }
    /// The colour attachment, top row first.
    ImageRgb8 readPixels() const;

private:
    void create();
    void destroy();
    unsigned m_fbo = 0, m_texture = 0, m_depth = 0;
    int m_width = 0, m_height = 0;
    int m_previousFbo = 0;
    int m_previousViewport[4] = {0, 0, 0, 0};
    bool m_previousScissor = false;
};

}  // namespace fenestra::render
