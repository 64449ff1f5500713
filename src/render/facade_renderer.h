#pragma once
// Draws the 2-D façade view of the studio: each façade's photo, its shapes outlined and optionally
// filled (by group, cluster id, material or semantic class), split lines as handles, the
// selection, the members of the active sync-group and a preview line for a manual split.
//
// Façades are laid out side by side (façade i at x offset layoutOffset(doc, i), façade units) so one
// Camera2D shows them all. Geometry is cached per façade keyed by the document revision and the
// view state that changes it (selection, fill mode, zoom bucket), so an idle frame uploads nothing.
// Photos are uploaded once per path. Must be used with a current GL context (engine.h).

#include "algo/image_cache.h"
#include "model/session.h"
#include "render/engine.h"

#include <map>
#include <optional>

namespace fenestra::render {

enum class FillMode { None, Group, Cluster, Material, Class };
const char* toString(FillMode m);

/// A split line of the tree as drawn: line `index` of `node`, from `a` to `b` (façade units).
struct SplitLineRef {
    NodeId node = kNoNode;
    int index = -1;
    SplitDirection direction = SplitDirection::Horizontal;
    Vec2 a, b;
    bool valid() const { return node != kNoNode; }
};

struct FacadeViewState {
    FillMode fill = FillMode::None;
    float fillAlpha = 0.35f;
    bool showPhoto = true;
    SplitLineRef hoveredLine;                   // drawn highlighted
    std::optional<std::pair<Vec2, Vec2>> previewLine;  // manual-split preview (façade units)
    std::vector<std::pair<Vec2, Vec2>> previewLines;   // auto-split alternative being previewed (layout units)
    std::vector<Vec2> pendingPoints;            // polygon / rectify clicks in progress (façade units)
    bool closePending = false;                  // draw pendingPoints as a closed loop
};

/// Colour of a category value (group id, cluster id, material, class index): a fixed palette.
glm::vec4 categoryColor(std::uint64_t value, float alpha);

class FacadeRenderer {
public:
    explicit FacadeRenderer(std::shared_ptr<ImageCache> images);

    /// Draws into the current framebuffer region `view` (call beginView first). Missing photos are
    /// drawn as grey rectangles; the error is reported once through lastImageError().
    void draw(const Session& session, const Camera2D& camera, const ViewRect& view, const FacadeViewState& state);

    /// X offset of façade `index` in the shared layout (façade units).
    static double layoutOffset(const Document& doc, int index);
    /// Bounding size of all façades in the layout.
    static Vec2 layoutSize(const Document& doc);
    /// The façade index and façade-local point under a layout point, or -1.
    static int facadeAt(const Document& doc, Vec2 layoutPoint, Vec2* local);

    /// The split line nearest to the layout point within `tolerance` units, or an invalid ref.
    static SplitLineRef lineNear(const Document& doc, Vec2 layoutPoint, double tolerance);

    const std::string& lastImageError() const { return m_imageError; }
    std::size_t uploads() const { return m_cache.uploads(); }

private:
    void drawPhoto(const Facade& f, double offsetX);
    ShaderProgram m_shader;
    std::shared_ptr<ImageCache> m_images;
    GpuCache m_cache;
    std::map<std::string, std::unique_ptr<Texture2D>> m_textures;
    std::map<std::string, std::string> m_failed;
    std::string m_imageError;
    GpuMesh m_transient;  // hovered line, preview, pending points: rebuilt each frame (a few vertices)
    GpuMesh m_quad;
};

}  // namespace fenestra::render
