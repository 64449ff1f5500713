#include "render/scan_renderer.h"

#include "algo/scan_tools.h"
#include "model/error.h"
#include "render/embree_picking.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace fenestra::render {

const char* pointColorModeName(PointColorMode m) {
    switch (m) {
        case PointColorMode::Rgb: return "RGB";
        case PointColorMode::Intensity: return "Intensity";
        case PointColorMode::Height: return "Height";
        case PointColorMode::Normal: return "Normal";
        case PointColorMode::Scalar: return "Scalar field";
    }
    return "?";
}

namespace {

// A perceptually ordered blue -> green -> yellow ramp (viridis-like, 5 stops).
glm::u8vec4 ramp(float t) {
    static const glm::vec3 stops[5] = {{0.27f, 0.00f, 0.33f}, {0.23f, 0.32f, 0.55f}, {0.13f, 0.57f, 0.55f},
                                       {0.37f, 0.79f, 0.38f}, {0.99f, 0.91f, 0.14f}};
    t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * 4.0f;
    const int i = std::min(3, static_cast<int>(t));
    const glm::vec3 c = glm::mix(stops[i], stops[i + 1], t - static_cast<float>(i));
    return glm::u8vec4(glm::u8vec3(c * 255.0f), 255);
}

glm::u8vec4 categorical(long v) {
    static const glm::u8vec3 palette[12] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                            {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                            {188, 189, 34},  {23, 190, 207}, {174, 199, 232}, {255, 187, 120}};
    const auto idx = static_cast<std::size_t>(((v % 12) + 12) % 12);
    return glm::u8vec4(palette[idx], 255);
}

// 1st and 99th percentile of finite values, from a strided sample (cheap on 5 M points).
std::pair<float, float> robustRange(const std::vector<float>& v) {
    std::vector<float> s;
    const std::size_t step = std::max<std::size_t>(1, v.size() / 100000);
    for (std::size_t i = 0; i < v.size(); i += step)
        if (std::isfinite(v[i])) s.push_back(v[i]);
    if (s.empty()) return {0.0f, 1.0f};
    std::sort(s.begin(), s.end());
    float lo = s[s.size() / 100], hi = s[s.size() * 99 / 100];
    if (!(hi > lo)) {
        lo = s.front();
        hi = s.back() > s.front() ? s.back() : s.front() + 1.0f;
    }
    return {lo, hi};
}

}  // namespace

std::vector<glm::u8vec4> pointColors(const PointCloud& cloud, PointColorMode mode, const std::string& scalarField) {
    const std::size_t n = cloud.size();
    std::vector<glm::u8vec4> out(n);
    if (mode == PointColorMode::Rgb && !cloud.hasColors()) mode = PointColorMode::Height;
    if (mode == PointColorMode::Intensity && !cloud.hasIntensity()) mode = PointColorMode::Height;
    if (mode == PointColorMode::Normal && !cloud.hasNormals()) mode = PointColorMode::Height;
    const ScalarField* field = nullptr;
    if (mode == PointColorMode::Scalar) {
        field = scalarField.empty() ? (cloud.scalars.empty() ? nullptr : &cloud.scalars.front()) : cloud.scalar(scalarField);
        if (!field || field->values.size() != n) mode = PointColorMode::Height;
    }
    switch (mode) {
        case PointColorMode::Rgb:
            for (std::size_t i = 0; i < n; ++i) out[i] = glm::u8vec4(cloud.colors[i], 255);
            break;
        case PointColorMode::Intensity: {
            const auto [lo, hi] = robustRange(cloud.intensity);
            for (std::size_t i = 0; i < n; ++i) {
                const float t = std::clamp((cloud.intensity[i] - lo) / (hi - lo), 0.0f, 1.0f);
                const auto g = static_cast<std::uint8_t>(t * 255.0f);
                out[i] = {g, g, g, 255};
            }
            break;
        }
        case PointColorMode::Normal:
            for (std::size_t i = 0; i < n; ++i)
                out[i] = glm::u8vec4(glm::u8vec3(glm::clamp(glm::abs(cloud.normals[i]), 0.0f, 1.0f) * 255.0f), 255);
            break;
        case PointColorMode::Scalar: {
            bool integral = true;
            for (std::size_t i = 0; i < n && integral; i += std::max<std::size_t>(1, n / 10000))
                integral = std::isfinite(field->values[i]) && field->values[i] == std::floor(field->values[i]);
            if (integral) {
                for (std::size_t i = 0; i < n; ++i)
                    out[i] = std::isfinite(field->values[i]) ? categorical(static_cast<long>(field->values[i]))
                                                             : glm::u8vec4(60, 60, 60, 255);
            } else {
                const auto [lo, hi] = robustRange(field->values);
                for (std::size_t i = 0; i < n; ++i) out[i] = ramp((field->values[i] - lo) / (hi - lo));
            }
            break;
        }
        case PointColorMode::Height: {
            std::vector<float> z(n);
            for (std::size_t i = 0; i < n; ++i) z[i] = cloud.positions[i].z;
            const auto [lo, hi] = robustRange(z);
            for (std::size_t i = 0; i < n; ++i) out[i] = ramp((z[i] - lo) / (hi - lo));
            break;
        }
    }
    return out;
}

struct ScanRenderer::CloudBuffers {
    GLuint vao = 0, positions = 0, colors = 0, states = 0;
    std::size_t count = 0;
    std::vector<std::uint32_t> order;  // draw slot -> cloud index (LOD order)
    PointColorMode colorMode = PointColorMode::Rgb;
    std::string scalarField;
    std::uint64_t stateVersion = ~0ull;
    // The geometry uploaded (a streamed layer replaces it). Weak, so the address is not reused while
    // the buffers exist and nothing is kept alive.
    std::weak_ptr<const PointCloud> source;
    ~CloudBuffers() {
        GLuint b[3] = {positions, colors, states};
        glDeleteBuffers(3, b);
        glDeleteVertexArrays(1, &vao);
    }
};

struct ScanRenderer::MeshBuffers {
    GpuMesh faces;
    GpuMesh edges;
};

ScanRenderer::ScanRenderer()
    : m_pointShader(ShaderProgram::fromEmbedded("scan_points")), m_meshShader(ShaderProgram::fromEmbedded("scan_mesh")) {}

ScanRenderer::~ScanRenderer() = default;

bool ScanRenderer::softwareRasterizer() {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string s = r ? r : "";
    return s.find("llvmpipe") != std::string::npos || s.find("softpipe") != std::string::npos ||
           s.find("SwiftShader") != std::string::npos;
}

std::size_t ScanRenderer::totalPoints() const {
    std::size_t n = 0;
    for (const auto& [id, c] : m_clouds) n += c->count;
    return n;
}

namespace {

void uploadColors(GLuint buffer, const PointCloud& cloud, const std::vector<std::uint32_t>& order, PointColorMode mode,
                  const std::string& field) {
    const std::vector<glm::u8vec4> colors = pointColors(cloud, mode, field);
    std::vector<glm::u8vec4> ordered(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) ordered[k] = colors[order[k]];
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ordered.size() * 4), ordered.data(), GL_STATIC_DRAW);
}

void uploadStates(GLuint buffer, const ScanLayer& layer, const std::vector<std::uint32_t>& order) {
    std::vector<std::uint8_t> ordered(order.size(), 0);
    if (!layer.pointStates.empty())
        for (std::size_t k = 0; k < order.size(); ++k) ordered[k] = layer.pointStates[order[k]];
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ordered.size()), ordered.data(), GL_DYNAMIC_DRAW);
}

}  // namespace

void ScanRenderer::sync(const ScanLayers& layers, const ScanDrawSettings& settings) {
    if (!m_hasOrigin && !layers.empty()) {
        m_origin = layers.all().front().origin();
        m_hasOrigin = true;
    }
    // Drop buffers of layers that are gone.
    for (auto it = m_clouds.begin(); it != m_clouds.end();)
        it = layers.find(it->first) ? std::next(it) : m_clouds.erase(it);
    for (auto it = m_meshes.begin(); it != m_meshes.end();)
        it = layers.find(it->first) ? std::next(it) : m_meshes.erase(it);
    if (layers.empty()) m_hasOrigin = false;

    for (const ScanLayer& layer : layers.all()) {
        if (layer.isCloud()) {
            auto& slot = m_clouds[layer.id];
            const PointCloud& cloud = *layer.cloud;
            if (slot && slot->source.lock() != layer.cloud) slot.reset();
            if (!slot) {
                const auto t0 = std::chrono::steady_clock::now();
                slot = std::make_unique<CloudBuffers>();
                CloudBuffers& b = *slot;
                b.source = layer.cloud;
                b.order = lodOrder(cloud);
                b.count = cloud.size();
                const glm::dvec3 shift = cloud.origin - m_origin;
                std::vector<glm::vec3> pos(b.count);
                for (std::size_t k = 0; k < b.count; ++k) pos[k] = glm::vec3(glm::dvec3(cloud.positions[b.order[k]]) + shift);
                glGenVertexArrays(1, &b.vao);
                GLuint bufs[3];
                glGenBuffers(3, bufs);
                b.positions = bufs[0];
                b.colors = bufs[1];
                b.states = bufs[2];
                glBindVertexArray(b.vao);
                glBindBuffer(GL_ARRAY_BUFFER, b.positions);
                glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pos.size() * sizeof(glm::vec3)), pos.data(), GL_STATIC_DRAW);
                glEnableVertexAttribArray(0);
                glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
                uploadColors(b.colors, cloud, b.order, settings.colorMode, settings.scalarField);
                glEnableVertexAttribArray(1);
                glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, 4, nullptr);
                uploadStates(b.states, layer, b.order);
                glEnableVertexAttribArray(2);
                glVertexAttribPointer(2, 1, GL_UNSIGNED_BYTE, GL_FALSE, 1, nullptr);
                glBindVertexArray(0);
                b.colorMode = settings.colorMode;
                b.scalarField = settings.scalarField;
                b.stateVersion = layer.stateVersion;
                ++m_geometryUploads;
                glFinish();  // so the measured upload time includes the driver's copy
                m_lastUploadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                continue;
            }
            CloudBuffers& b = *slot;
            if (b.colorMode != settings.colorMode || b.scalarField != settings.scalarField) {
                uploadColors(b.colors, cloud, b.order, settings.colorMode, settings.scalarField);
                b.colorMode = settings.colorMode;
                b.scalarField = settings.scalarField;
            }
            if (b.stateVersion != layer.stateVersion) {
                uploadStates(b.states, layer, b.order);
                b.stateVersion = layer.stateVersion;
            }
        } else if (layer.isMesh() && !m_meshes.count(layer.id)) {
            auto b = std::make_unique<MeshBuffers>();
            const Mesh& mesh = *layer.mesh;
            const glm::dvec3 shift = mesh.origin - m_origin;
            std::vector<Vertex> tris, lines;
            for (const auto& face : mesh.faces) {
                std::vector<glm::dvec3> poly;
                bool ok = face.size() >= 3;
                for (std::uint32_t v : face) {
                    if (v >= mesh.vertices.size()) {
                        ok = false;
                        break;
                    }
                    poly.push_back(mesh.vertices[v] + shift);
                }
                if (!ok) continue;
                glm::dvec3 nrm(0.0);
                for (std::size_t i = 0; i < poly.size(); ++i) nrm += glm::cross(poly[i], poly[(i + 1) % poly.size()]);
                const glm::vec3 n = glm::length(nrm) > 0 ? glm::vec3(glm::normalize(nrm)) : glm::vec3(0, 0, 1);
                for (std::uint32_t t : triangulatePolygon(poly)) tris.push_back({glm::vec3(poly[t]), glm::vec4(n, 0.0f), {}});
                for (std::size_t i = 0; i < poly.size(); ++i) {
                    lines.push_back({glm::vec3(poly[i]), glm::vec4(0.0f), {}});
                    lines.push_back({glm::vec3(poly[(i + 1) % poly.size()]), glm::vec4(0.0f), {}});
                }
            }
            b->faces.upload(tris, Primitive::Triangles);
            b->edges.upload(lines, Primitive::Lines);
            m_meshes[layer.id] = std::move(b);
            ++m_geometryUploads;
        }
    }
}

void ScanRenderer::draw(const ScanLayers& layers, const glm::dmat4& view, const glm::dmat4& projection,
                        const ScanDrawSettings& settings) {
    const glm::mat4 mvp(projection * view);
    // A registered layer (ScanLayer::transform, scan-icp / scan-nudge) is drawn through its model
    // matrix, so moving a scan never re-uploads its points; composed in double, then cast.
    const auto layerMvp = [&](const ScanLayer& layer) {
        return layer.hasTransform() ? glm::mat4(projection * view * transformAbout(layer.transform, m_origin)) : mvp;
    };
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    m_lastDrawn = 0;

    // Opaque meshes first, then points, then transparent meshes without depth writes.
    const auto drawMeshes = [&](bool transparentPass) {
        m_meshShader.use();
        m_meshShader.set("u_mvp", mvp);
        m_meshShader.set("u_lightDir", glm::vec3(0.4f, -0.7f, 0.6f));
        for (const ScanLayer& layer : layers.all()) {
            auto it = m_meshes.find(layer.id);
            if (it == m_meshes.end() || !layer.visible) continue;
            const bool transparent = settings.meshOpacity < 0.999f;
            if (transparent != transparentPass) continue;
            if (transparent) {
                glEnable(GL_BLEND);
                glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
                glDepthMask(GL_FALSE);
            }
            // Faces pushed back slightly so wireframe lines on them win the depth test.
            glEnable(GL_POLYGON_OFFSET_FILL);
            glPolygonOffset(1.0f, 1.0f);
            m_meshShader.set("u_mvp", layerMvp(layer));
            m_meshShader.set("u_lit", 1);
            m_meshShader.set("u_color", glm::vec4(settings.meshColor, settings.meshOpacity));
            it->second->faces.draw();
            glDisable(GL_POLYGON_OFFSET_FILL);
            if (settings.wireframe) {
                m_meshShader.set("u_lit", 0);
                m_meshShader.set("u_color", glm::vec4(0.1f, 0.1f, 0.12f, 1.0f));
                it->second->edges.draw();
            }
            glDepthMask(GL_TRUE);
            glDisable(GL_BLEND);
        }
    };
    drawMeshes(false);

    std::size_t total = 0;
    for (const ScanLayer& layer : layers.all())
        if (auto it = m_clouds.find(layer.id); it != m_clouds.end() && layer.visible) total += it->second->count;
    glEnable(GL_PROGRAM_POINT_SIZE);
    m_pointShader.use();
    m_pointShader.set("u_mvp", mvp);
    m_pointShader.set("u_pointSize", std::max(1.0f, settings.pointSize));
    m_pointShader.set("u_selectColor", settings.selectColor);
    for (const ScanLayer& layer : layers.all()) {
        auto it = m_clouds.find(layer.id);
        if (it == m_clouds.end() || !layer.visible) continue;
        const CloudBuffers& b = *it->second;
        std::size_t count = b.count;
        if (settings.budget > 0 && total > settings.budget)
            count = std::max<std::size_t>(1, static_cast<std::size_t>(double(b.count) * double(settings.budget) / double(total)));
        m_pointShader.set("u_mvp", layerMvp(layer));
        glBindVertexArray(b.vao);
        glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count));
        m_lastDrawn += count;
    }
    glBindVertexArray(0);
    drawMeshes(true);
}

}  // namespace fenestra::render
