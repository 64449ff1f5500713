#include "render/engine.h"

#include "model/error.h"
#include "render/embedded_shaders.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace fenestra::render {
namespace {

std::string g_lastGlfwError;

void glfwErrorCallback(int code, const char* text) { g_lastGlfwError = std::to_string(code) + ": " + (text ? text : ""); }

void ensureGlfw() {
    static bool initialised = false;
    if (initialised) return;
    glfwSetErrorCallback(glfwErrorCallback);
    if (!glfwInit()) throw InvalidStateError("cannot initialise GLFW (is there an X display? run under xvfb-run): " + g_lastGlfwError);
    initialised = true;
}

unsigned compile(GLenum type, const std::string& label, const std::string& source) {
    const GLuint s = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[4096] = {0};
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        glDeleteShader(s);
        throw InvalidStateError("shader " + label + (type == GL_VERTEX_SHADER ? ".vert.glsl" : ".frag.glsl") + " does not compile: " + log);
    }
    return s;
}

}  // namespace

// ---- context ---------------------------------------------------------------------------------

GlContext::GlContext(const ContextOptions& o) {
    ensureGlfw();
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    m_window = glfwCreateWindow(std::max(1, o.width), std::max(1, o.height), o.title.c_str(), nullptr, nullptr);
    if (!m_window) throw InvalidStateError("cannot create an OpenGL 3.3 core window: " + g_lastGlfwError);
    glfwMakeContextCurrent(m_window);
}

GlContext::~GlContext() {
    if (m_window) glfwDestroyWindow(m_window);
}

void GlContext::makeCurrent() { glfwMakeContextCurrent(m_window); }

std::string GlContext::versionString() const { return reinterpret_cast<const char*>(glGetString(GL_VERSION)); }
std::string GlContext::rendererString() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }

// ---- shaders ---------------------------------------------------------------------------------

std::vector<std::string> embeddedShaderNames() {
    std::vector<std::string> names;
    for (const auto& e : embedded_shaders::kShaders) names.emplace_back(e.name);
    return names;
}

std::string embeddedShaderSource(const std::string& name) {
    for (const auto& e : embedded_shaders::kShaders)
        if (name == e.name) return e.source;
    throw InvalidArgumentError("no embedded shader '" + name + "' (shaders/" + name + ".glsl)");
}

ShaderProgram ShaderProgram::fromEmbedded(const std::string& name) {
    return fromSources(name, embeddedShaderSource(name + ".vert"), embeddedShaderSource(name + ".frag"));
}

ShaderProgram ShaderProgram::fromSources(const std::string& label, const std::string& vertex, const std::string& fragment) {
    const unsigned vs = compile(GL_VERTEX_SHADER, label, vertex);
    unsigned fs = 0;
    try {
        fs = compile(GL_FRAGMENT_SHADER, label, fragment);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    ShaderProgram p;
    p.m_program = glCreateProgram();
    glAttachShader(p.m_program, vs);
    glAttachShader(p.m_program, fs);
    glLinkProgram(p.m_program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p.m_program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[4096] = {0};
        glGetProgramInfoLog(p.m_program, sizeof log, nullptr, log);
        throw InvalidStateError("shader program " + label + " does not link: " + log);
    }
    return p;
}

ShaderProgram::~ShaderProgram() {
    if (m_program) glDeleteProgram(m_program);
}
ShaderProgram::ShaderProgram(ShaderProgram&& o) noexcept : m_program(o.m_program) { o.m_program = 0; }
ShaderProgram& ShaderProgram::operator=(ShaderProgram&& o) noexcept {
    std::swap(m_program, o.m_program);
    return *this;
}

void ShaderProgram::use() const { glUseProgram(m_program); }
int ShaderProgram::location(const char* name) const { return glGetUniformLocation(m_program, name); }
void ShaderProgram::set(const char* n, int v) const { glUniform1i(location(n), v); }
void ShaderProgram::set(const char* n, float v) const { glUniform1f(location(n), v); }
void ShaderProgram::set(const char* n, const glm::vec3& v) const { glUniform3fv(location(n), 1, glm::value_ptr(v)); }
void ShaderProgram::set(const char* n, const glm::vec4& v) const { glUniform4fv(location(n), 1, glm::value_ptr(v)); }
void ShaderProgram::set(const char* n, const glm::mat4& m) const { glUniformMatrix4fv(location(n), 1, GL_FALSE, glm::value_ptr(m)); }

// ---- geometry --------------------------------------------------------------------------------

GpuMesh::GpuMesh() {
    glGenVertexArrays(1, &m_vao);
    glGenBuffers(1, &m_vbo);
    glBindVertexArray(m_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, color)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, uv)));
    glBindVertexArray(0);
}

GpuMesh::~GpuMesh() {
    glDeleteBuffers(1, &m_vbo);
    glDeleteVertexArrays(1, &m_vao);
}

void GpuMesh::upload(const std::vector<Vertex>& v, Primitive primitive) {
    m_primitive = primitive;
    m_count = v.size();
    glBindBuffer(GL_ARRAY_BUFFER, m_vbo);
    const std::size_t bytes = v.size() * sizeof(Vertex);
    if (bytes > m_capacity) {
        // Grow geometrically so a shape tree that gains a few shapes per edit does not reallocate each time.
        m_capacity = std::max(bytes, m_capacity * 3 / 2);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m_capacity), nullptr, GL_DYNAMIC_DRAW);
    }
    if (bytes) glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v.data());
}

void GpuMesh::draw() const {
    if (!m_count) return;
    glBindVertexArray(m_vao);
    const GLenum mode = m_primitive == Primitive::Triangles ? GL_TRIANGLES : m_primitive == Primitive::Lines ? GL_LINES : GL_POINTS;
    glDrawArrays(mode, 0, static_cast<GLsizei>(m_count));
    glBindVertexArray(0);
}

Texture2D::Texture2D() { glGenTextures(1, &m_texture); }
Texture2D::~Texture2D() { glDeleteTextures(1, &m_texture); }

void Texture2D::upload(const ImageRgb8& image) {
    glBindTexture(GL_TEXTURE_2D, m_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE, image.data.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glGenerateMipmap(GL_TEXTURE_2D);
    m_width = image.width;
    m_height = image.height;
}

void Texture2D::bind(int unit) const {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    glBindTexture(GL_TEXTURE_2D, m_texture);
}

RenderTarget::RenderTarget(int w, int h) : m_width(w), m_height(h) { create(); }
RenderTarget::~RenderTarget() { destroy(); }

void RenderTarget::create() {
    glGenFramebuffers(1, &m_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glGenRenderbuffers(1, &m_color);
    glBindRenderbuffer(GL_RENDERBUFFER, m_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, m_width, m_height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_color);
    glGenRenderbuffers(1, &m_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, m_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, m_width, m_height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, m_depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        destroy();
        throw InvalidStateError("offscreen framebuffer " + std::to_string(m_width) + "x" + std::to_string(m_height) + " is incomplete");
    }
}

void RenderTarget::destroy() {
    if (m_fbo) glDeleteFramebuffers(1, &m_fbo);
    if (m_color) glDeleteRenderbuffers(1, &m_color);
    if (m_depth) glDeleteRenderbuffers(1, &m_depth);
    m_fbo = m_color = m_depth = 0;
}

void RenderTarget::resize(int w, int h) {
    if (w == m_width && h == m_height) return;
    destroy();
    m_width = w;
    m_height = h;
    create();
}

void RenderTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glViewport(0, 0, m_width, m_height);
}

void RenderTarget::bindDefault(int w, int h) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
}

ImageRgb8 RenderTarget::readPixels() const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
    ImageRgb8 img = readFramebuffer(0, 0, m_width, m_height, m_height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    return img;
}

ImageRgb8 readFramebuffer(int x, int y, int w, int h, int fbHeight) {
    ImageRgb8 img(w, h);
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, fbHeight - y - h, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    for (int row = 0; row < h; ++row)
        for (int col = 0; col < w; ++col) {
            const std::uint8_t* s = &rgba[4 * (static_cast<std::size_t>(h - 1 - row) * w + col)];
            std::uint8_t* d = img.at(col, row);
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
        }
    return img;
}

// ---- views and cameras ----------------------------------------------------------------------

void beginView(const ViewRect& r, int fbHeight, const glm::vec4& c) {
    glViewport(r.x, fbHeight - r.y - r.height, r.width, r.height);
    glEnable(GL_SCISSOR_TEST);
    glScissor(r.x, fbHeight - r.y - r.height, r.width, r.height);
    glClearColor(c.r, c.g, c.b, c.a);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void endView() { glDisable(GL_SCISSOR_TEST); }

Vec2 Camera2D::toScreen(Vec2 p, const ViewRect& v) const {
    return {(p.x - centerX) * zoom + v.x + v.width * 0.5, (p.y - centerY) * zoom + v.y + v.height * 0.5};
}

Vec2 Camera2D::toImage(Vec2 s, const ViewRect& v) const {
    return {(s.x - v.x - v.width * 0.5) / zoom + centerX, (s.y - v.y - v.height * 0.5) / zoom + centerY};
}

void Camera2D::zoomAt(Vec2 screen, double factor, const ViewRect& v) {
    const Vec2 before = toImage(screen, v);
    zoom = std::clamp(zoom * factor, 1e-3, 1e3);
    const Vec2 after = toImage(screen, v);
    centerX += before.x - after.x;
    centerY += before.y - after.y;
}

void Camera2D::fit(double w, double h, const ViewRect& v, double margin) {
    centerX = w * 0.5;
    centerY = h * 0.5;
    if (w > 0 && h > 0 && v.width > 0 && v.height > 0) zoom = margin * std::min(v.width / w, v.height / h);
}

glm::mat4 Camera2D::matrix(const ViewRect& v) const {
    const double halfW = v.width * 0.5 / zoom;
    const double halfH = v.height * 0.5 / zoom;
    // y down on screen: top (centerY - halfH) maps to clip +1.
    return glm::ortho(float(centerX - halfW), float(centerX + halfW), float(centerY + halfH), float(centerY - halfH), -1000.0f, 1000.0f);
}

glm::vec3 OrbitCamera::eye() const {
    const glm::vec3 dir{std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)};
    return target + distance * dir;
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
    return glm::perspective(glm::radians(fovYDegrees), std::max(aspect, 1e-3f), std::max(distance * 0.01f, 1e-3f), distance * 100.0f);
}

void OrbitCamera::orbit(float dy, float dp) {
    yaw += dy;
    pitch = std::clamp(pitch + dp, -1.5f, 1.5f);
}

void OrbitCamera::dolly(float f) { distance = std::clamp(distance * f, 1e-2f, 1e5f); }

void GpuCache::evictUntouched() {
    for (auto it = m_slots.begin(); it != m_slots.end();) {
        if (!it->second.touched)
            it = m_slots.erase(it);
        else {
            it->second.touched = false;
            ++it;
        }
    }
}

// ---- 2-D helpers -----------------------------------------------------------------------------

void appendRect(std::vector<Vertex>& out, const Rect& r, const glm::vec4& c) {
    const glm::vec3 a(r.x, r.y, 0), b(r.right(), r.y, 0), d(r.right(), r.bottom(), 0), e(r.x, r.bottom(), 0);
    for (const glm::vec3& p : {a, b, d, a, d, e}) out.push_back({p, c, {0, 0}});
}

void appendLine(std::vector<Vertex>& out, Vec2 a, Vec2 b, double width, const glm::vec4& c) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len = std::hypot(dx, dy);
    if (len <= 0) return;
    const double nx = -dy / len * width * 0.5, ny = dx / len * width * 0.5;
    const glm::vec3 p0(a.x + nx, a.y + ny, 0), p1(b.x + nx, b.y + ny, 0), p2(b.x - nx, b.y - ny, 0), p3(a.x - nx, a.y - ny, 0);
    for (const glm::vec3& p : {p0, p1, p2, p0, p2, p3}) out.push_back({p, c, {0, 0}});
}

void appendOutline(std::vector<Vertex>& out, const Rect& r, double w, const glm::vec4& c) {
    const double h = w * 0.5;
    appendLine(out, {r.x, r.y + h}, {r.right(), r.y + h}, w, c);
    appendLine(out, {r.x, r.bottom() - h}, {r.right(), r.bottom() - h}, w, c);
    appendLine(out, {r.x + h, r.y}, {r.x + h, r.bottom()}, w, c);
    appendLine(out, {r.right() - h, r.y}, {r.right() - h, r.bottom()}, w, c);
}

}  // namespace fenestra::render
