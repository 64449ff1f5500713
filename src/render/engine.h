#pragma once
// Fenestra's thin render engine over OpenGL 3.3 core (loaded through libepoxy). Everything the
// studio draws — the photo, shape outlines, the 3-D preview, and views added by other modules (the
// scan viewer's point clouds and meshes) — goes through these few types. No GL type or header
// appears here: ids are plain unsigned ints, so including this header costs nothing.
//
// Threading and context: every object must be created, used and destroyed on the thread whose GL
// context is current. GlContext makes one (a visible window for the studio, a hidden one for
// offscreen rendering: tests, --screenshot, benchmarks; both need an X display, e.g. Xvfb).
//
// Coordinates: Camera2D maps façade units (pixels, origin top-left, y down) to a viewport in
// window pixels (origin top-left). OrbitCamera looks at a target in the 3-D OBJ frame of
// algo/photo/facade_export.h (metres, y up, z towards the viewer). Matrices are column-major glm.
//
// Errors: creation failures (no display, shader compile/link errors, incomplete framebuffer)
// throw fenestra::InvalidStateError with the GL/GLFW message.

#include "model/geometry.h"
#include "model/image.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

struct GLFWwindow;

namespace fenestra::render {

// ---- context ---------------------------------------------------------------------------------

struct ContextOptions {
    int width = 1280;
    int height = 800;
    bool visible = true;  // false: hidden window, render into a RenderTarget
    std::string title = "Fenestra";
};

/// A GLFW window with an OpenGL 3.3 core context, made current on construction. Initialises GLFW
/// on first use. Throws InvalidStateError when no display or no suitable GL is available.
class GlContext {
public:
    explicit GlContext(const ContextOptions& options);
    ~GlContext();
    GlContext(const GlContext&) = delete;
    GlContext& operator=(const GlContext&) = delete;

    GLFWwindow* window() const { return m_window; }
    void makeCurrent();
    /// "4.5 (Core Profile) Mesa 22.3.6" etc., and the renderer ("llvmpipe …").
    std::string versionString() const;
    std::string rendererString() const;

private:
    GLFWwindow* m_window = nullptr;
};

// ---- shaders ---------------------------------------------------------------------------------

/// Names of the shaders embedded from shaders/*.glsl at build time ("basic.vert", …).
std::vector<std::string> embeddedShaderNames();
/// The source of an embedded shader; throws InvalidArgumentError for an unknown name.
std::string embeddedShaderSource(const std::string& name);

/// A linked program. fromEmbedded("basic") links shaders/basic.vert.glsl + basic.frag.glsl.
/// Uniform setters look the location up once and cache it; unknown names are ignored (GL's rule).
class ShaderProgram {
public:
    /// Throws InvalidStateError with the compile/link log (naming the shader file).
    static ShaderProgram fromEmbedded(const std::string& name);
    static ShaderProgram fromSources(const std::string& label, const std::string& vertex, const std::string& fragment);
    ShaderProgram() = default;
    ~ShaderProgram();
    ShaderProgram(ShaderProgram&& o) noexcept;
    ShaderProgram& operator=(ShaderProgram&& o) noexcept;

    void use() const;
    void set(const char* name, int v) const;
    void set(const char* name, float v) const;
    void set(const char* name, const glm::vec3& v) const;
    void set(const char* name, const glm::vec4& v) const;
    void set(const char* name, const glm::mat4& m) const;
    unsigned id() const { return m_program; }

private:
    int location(const char* name) const;
    unsigned m_program = 0;
};

// ---- geometry --------------------------------------------------------------------------------

/// The one vertex layout of the engine: attribute 0 position, 1 colour (or any vec4: the preview
/// passes normals), 2 texture coordinates.
struct Vertex {
    glm::vec3 position{0.0f};
    glm::vec4 color{1.0f};
    glm::vec2 uv{0.0f};
};

enum class Primitive { Triangles, Lines, Points };

/// A vertex array + vertex buffer. upload() replaces the contents (glBufferData, grows as needed);
/// draw() issues one draw call. Cheap to keep around; upload only when the source changed (callers
/// key their meshes by a node id + version or a document revision, see GpuCache).
class GpuMesh {
public:
    GpuMesh();
    ~GpuMesh();
    GpuMesh(const GpuMesh&) = delete;
    GpuMesh& operator=(const GpuMesh&) = delete;

    void upload(const std::vector<Vertex>& vertices, Primitive primitive);
    void draw() const;
    std::size_t vertexCount() const { return m_count; }

private:
    unsigned m_vao = 0;
    unsigned m_vbo = 0;
    std::size_t m_count = 0;
    std::size_t m_capacity = 0;
    Primitive m_primitive = Primitive::Triangles;
};

/// An RGB8 texture with linear filtering, clamped at the edges.
class Texture2D {
public:
    Texture2D();
    ~Texture2D();
    Texture2D(const Texture2D&) = delete;
    Texture2D& operator=(const Texture2D&) = delete;

    void upload(const ImageRgb8& image);
    void bind(int unit = 0) const;
    int width() const { return m_width; }
    int height() const { return m_height; }
    unsigned id() const { return m_texture; }

private:
    unsigned m_texture = 0;
    int m_width = 0;
    int m_height = 0;
};

/// A framebuffer object with an RGBA8 colour and a depth attachment: the offscreen target for
/// tests and screenshots. bind() makes it the draw target and sets the viewport to its size.
class RenderTarget {
public:
    RenderTarget(int width, int height);
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    void resize(int width, int height);
    void bind() const;
    static void bindDefault(int width, int height);
    /// The colour attachment, top row first (flipped from GL's bottom-up order).
    ImageRgb8 readPixels() const;
    int width() const { return m_width; }
    int height() const { return m_height; }

private:
    void create();
    void destroy();
    unsigned m_fbo = 0;
    unsigned m_color = 0;
    unsigned m_depth = 0;
    int m_width = 0;
    int m_height = 0;
};

/// Reads the currently bound framebuffer's region (window pixels, origin top-left) into an image.
ImageRgb8 readFramebuffer(int x, int y, int width, int height, int framebufferHeight);

// ---- viewport state --------------------------------------------------------------------------

/// A rectangle of the window in pixels, origin top-left (as ImGui and GLFW report them).
struct ViewRect {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
    bool contains(double px, double py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

/// Sets glViewport + scissor to `rect` of a framebuffer `framebufferHeight` pixels high and
/// clears it to `clear`.
void beginView(const ViewRect& rect, int framebufferHeight, const glm::vec4& clear);
void endView();

/// Pan/zoom of a 2-D image view. screen = (image - center) * zoom + viewCentre.
struct Camera2D {
    double centerX = 0.0;  // façade units at the middle of the view
    double centerY = 0.0;
    double zoom = 1.0;     // screen pixels per façade unit

    Vec2 toScreen(Vec2 image, const ViewRect& view) const;
    Vec2 toImage(Vec2 screen, const ViewRect& view) const;
    /// Zooms by `factor` keeping the image point under `screen` fixed.
    void zoomAt(Vec2 screen, double factor, const ViewRect& view);
    void fit(double imageWidth, double imageHeight, const ViewRect& view, double margin = 0.95);
    /// Orthographic matrix mapping façade units to clip space for `view`.
    glm::mat4 matrix(const ViewRect& view) const;
};

/// An orbit camera around `target` (yaw/pitch in radians, distance in metres), perspective.
struct OrbitCamera {
    glm::vec3 target{0.0f};
    float yaw = 0.0f;
    float pitch = 0.0f;
    float distance = 10.0f;
    float fovYDegrees = 40.0f;

    glm::vec3 eye() const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    void orbit(float dYaw, float dPitch);
    void dolly(float factor);
};

// ---- caching ---------------------------------------------------------------------------------

/// A GPU mesh cache keyed by (key, version): get() rebuilds a mesh only when the version it was
/// built from differs. Keys are node ids, document-revision slots or anything unique to the caller;
/// `build` fills the vertices. evictExcept() drops meshes whose key was not touched since the last
/// call (nodes that disappeared).
class GpuCache {
public:
    template <class Build>
    GpuMesh& get(std::uint64_t key, std::uint64_t version, Primitive primitive, Build&& build) {
        Slot& slot = m_slots[key];
        slot.touched = true;
        if (!slot.mesh || slot.version != version) {
            if (!slot.mesh) slot.mesh = std::make_unique<GpuMesh>();
            std::vector<Vertex> v;
            build(v);
            slot.mesh->upload(v, primitive);
            slot.version = version;
            ++m_uploads;
        }
        return *slot.mesh;
    }
    void evictUntouched();
    std::size_t size() const { return m_slots.size(); }
    std::size_t uploads() const { return m_uploads; }

private:
    struct Slot {
        std::unique_ptr<GpuMesh> mesh;
        std::uint64_t version = ~0ull;
        bool touched = false;
    };
    std::unordered_map<std::uint64_t, Slot> m_slots;
    std::size_t m_uploads = 0;
};

// ---- 2-D drawing helpers -------------------------------------------------------------------

/// Appends two triangles for an axis-aligned rectangle (z = 0) in `color`.
void appendRect(std::vector<Vertex>& out, const Rect& r, const glm::vec4& color);
/// Appends a line segment of `width` units as two triangles (lines wider than 1 px are not
/// portable in a core profile).
void appendLine(std::vector<Vertex>& out, Vec2 a, Vec2 b, double width, const glm::vec4& color);
/// Appends the outline of `r` (four lines of `width`, inside the rectangle's border).
void appendOutline(std::vector<Vertex>& out, const Rect& r, double width, const glm::vec4& color);

}  // namespace fenestra::render
