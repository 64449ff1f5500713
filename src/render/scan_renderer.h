#pragma once
// Draws the document's scan layers: point clouds (colour modes, point size, selection tint,
// hidden/deleted points dropped) and meshes (flat shaded, optional wireframe and transparency),
// all relative to ONE render origin (double) so layers with different global shifts are
// registered and nothing jitters in float.
//
// Upload policy: a layer's geometry is uploaded once, keyed by its layer id, in level-of-detail
// order (algo/scan_tools.h lodOrder: any prefix is a uniform subsample). Colours are re-uploaded
// only when the colour mode or scalar field changes, point states only when the layer's
// stateVersion changes; the geometry again only when the layer's cloud is replaced (a streamed
// COPC layer, app/copc_streaming.h). Nothing is uploaded per frame. A layer's rigid transform
// (ScanLayer::transform) is a per-layer model matrix, so registering a scan uploads nothing.
//
// Point budget: with `budget` > 0, draw() draws the first `budget` points of each cloud (split in
// proportion to cloud size) — the studio does this while the camera moves on a software
// rasteriser and draws everything when it rests. budget = 0 draws all points.
//
// Needs a current GL 3.3 context (render/engine.h). Throws InvalidStateError for shader errors.

#include "model/scan_layer.h"
#include "render/engine.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

namespace fenestra::render {

enum class PointColorMode { Rgb, Intensity, Height, Normal, Scalar };
const char* pointColorModeName(PointColorMode m);

struct ScanDrawSettings {
    PointColorMode colorMode = PointColorMode::Rgb;
    std::string scalarField;  // for Scalar: "segment", "class", … (empty: the cloud's first scalar)
    float pointSize = 2.0f;   // pixels (framebuffer)
    std::size_t budget = 0;   // points per frame over all clouds; 0 = all
    bool wireframe = false;
    float meshOpacity = 1.0f;  // < 1: blended, drawn after the points without depth writes
    glm::vec3 meshColor{0.80f, 0.78f, 0.72f};
    glm::vec4 selectColor{1.0f, 0.85f, 0.1f, 1.0f};
};

/// The colour of every point for a mode (RGB8, the cloud's own order). Missing attributes fall
/// back to Height. Height and Intensity use the 1st–99th percentile range; Scalar fields with
/// integer values (segments, classes) get a categorical palette, others the height ramp.
std::vector<glm::u8vec4> pointColors(const PointCloud& cloud, PointColorMode mode, const std::string& scalarField);

class ScanRenderer {
public:
    ScanRenderer();
    ~ScanRenderer();
    ScanRenderer(const ScanRenderer&) = delete;
    ScanRenderer& operator=(const ScanRenderer&) = delete;

    /// Uploads what changed (new layers, colours, states) and drops buffers of removed layers.
    void sync(const ScanLayers& layers, const ScanDrawSettings& settings);
    /// view/projection map (world − origin()) to clip space; beginView with depth first.
    void draw(const ScanLayers& layers, const glm::dmat4& view, const glm::dmat4& projection,
              const ScanDrawSettings& settings);

    /// True when the current GL context is a software rasteriser (Mesa llvmpipe/softpipe), where
    /// the studio limits the point budget.
    static bool softwareRasterizer();

    /// The common render origin: the first layer's global shift.
    glm::dvec3 origin() const { return m_origin; }
    bool hasOrigin() const { return m_hasOrigin; }
    std::size_t lastDrawnPoints() const { return m_lastDrawn; }
    std::size_t totalPoints() const;
    /// Geometry uploads so far (one per layer: tests check nothing is re-uploaded per frame).
    std::size_t geometryUploads() const { return m_geometryUploads; }
    double lastUploadSeconds() const { return m_lastUploadSeconds; }

private:
    struct CloudBuffers;
    struct MeshBuffers;
    ShaderProgram m_pointShader;
    ShaderProgram m_meshShader;
    std::map<ScanLayerId, std::unique_ptr<CloudBuffers>> m_clouds;
    std::map<ScanLayerId, std::unique_ptr<MeshBuffers>> m_meshes;
    glm::dvec3 m_origin{0.0};
    bool m_hasOrigin = false;
    std::size_t m_lastDrawn = 0;
    std::size_t m_geometryUploads = 0;
    double m_lastUploadSeconds = 0.0;
};

}  // namespace fenestra::render
