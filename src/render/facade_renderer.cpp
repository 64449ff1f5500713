#include "render/facade_renderer.h"

#include "model/error.h"

#include <epoxy/gl.h>

#include <cmath>
#include <functional>

namespace fenestra::render {
namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
    // splitmix-style combine: the cache version only needs to change when any input changes.
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h;
}

const glm::vec4 kOutline{1.0f, 0.85f, 0.2f, 0.9f};
const glm::vec4 kLeafOutline{0.2f, 0.9f, 1.0f, 0.85f};
const glm::vec4 kSelected{1.0f, 0.25f, 0.6f, 1.0f};
const glm::vec4 kSyncMember{0.4f, 1.0f, 0.4f, 0.9f};
const glm::vec4 kHover{1.0f, 1.0f, 1.0f, 1.0f};
const glm::vec4 kPreview{1.0f, 0.3f, 0.2f, 0.95f};

}  // namespace

const char* toString(FillMode m) {
    switch (m) {
        case FillMode::None: return "none";
        case FillMode::Group: return "group";
        case FillMode::Cluster: return "cluster";
        case FillMode::Material: return "material";
        case FillMode::Class: return "class";
    }
    return "none";
}

glm::vec4 categoryColor(std::uint64_t v, float alpha) {
    static const glm::vec3 palette[] = {{0.90f, 0.10f, 0.29f}, {0.24f, 0.71f, 0.29f}, {1.00f, 0.88f, 0.10f}, {0.26f, 0.39f, 0.85f},
                                        {0.96f, 0.51f, 0.19f}, {0.57f, 0.12f, 0.71f}, {0.27f, 0.94f, 0.94f}, {0.94f, 0.20f, 0.90f},
                                        {0.74f, 0.96f, 0.05f}, {0.98f, 0.75f, 0.83f}, {0.00f, 0.50f, 0.50f}, {0.60f, 0.39f, 0.14f}};
    const glm::vec3 c = palette[v % (sizeof palette / sizeof palette[0])];
    return {c, alpha};
}

FacadeRenderer::FacadeRenderer(std::shared_ptr<ImageCache> images) : m_shader(ShaderProgram::fromEmbedded("basic")), m_images(std::move(images)) {}

double FacadeRenderer::layoutOffset(const Document& doc, int index) {
    double x = 0;
    for (int i = 0; i < index && i < static_cast<int>(doc.facades().size()); ++i) x += doc.facades()[static_cast<std::size_t>(i)].imageWidth * 1.05;
    return x;
}

Vec2 FacadeRenderer::layoutSize(const Document& doc) {
    Vec2 s{0, 0};
    for (std::size_t i = 0; i < doc.facades().size(); ++i) {
        s.x = layoutOffset(doc, static_cast<int>(i)) + doc.facades()[i].imageWidth;
        s.y = std::max<double>(s.y, doc.facades()[i].imageHeight);
    }
    return s;
}

int FacadeRenderer::facadeAt(const Document& doc, Vec2 p, Vec2* local) {
    for (std::size_t i = 0; i < doc.facades().size(); ++i) {
        const Facade& f = doc.facades()[i];
        const double ox = layoutOffset(doc, static_cast<int>(i));
        if (p.x >= ox && p.x < ox + f.imageWidth && p.y >= 0 && p.y < f.imageHeight) {
            if (local) *local = {p.x - ox, p.y};
            return static_cast<int>(i);
        }
    }
    return -1;
}

SplitLineRef FacadeRenderer::lineNear(const Document& doc, Vec2 p, double tol) {
    Vec2 local;
    const int fi = facadeAt(doc, p, &local);
    if (fi < 0) return {};
    const ShapeTree& t = doc.tree();
    const double ox = layoutOffset(doc, fi);
    SplitLineRef best;
    double bestDist = tol;
    // Walk down the shapes containing the point: their split lines are the candidates.
    NodeId n = doc.facades()[static_cast<std::size_t>(fi)].root;
    while (n != kNoNode) {
        const Shape& s = t.shape(n);
        if (s.isLeaf()) break;
        const std::vector<double> lines = t.splitPositions(n);
        for (std::size_t i = 0; i < lines.size(); ++i) {
            const bool h = s.splitDirection == SplitDirection::Horizontal;
            const double d = std::abs((h ? local.y : local.x) - lines[i]);
            if (d <= bestDist) {
                bestDist = d;
                best.node = n;
                best.index = static_cast<int>(i);
                best.direction = s.splitDirection;
                best.a = h ? Vec2{s.rect.x + ox, lines[i]} : Vec2{lines[i] + ox, s.rect.y};
                best.b = h ? Vec2{s.rect.right() + ox, lines[i]} : Vec2{lines[i] + ox, s.rect.bottom()};
            }
        }
        NodeId next = kNoNode;
        for (NodeId c : s.children)
            if (t.shape(c).rect.contains(local)) next = c;
        n = next;
    }
    return best;
}

void FacadeRenderer::drawPhoto(const Facade& f, double ox) {
    Texture2D* tex = nullptr;
    if (!f.imagePath.empty() && !m_failed.count(f.imagePath)) {
        auto it = m_textures.find(f.imagePath);
        if (it == m_textures.end()) {
            try {
                auto img = m_images->get(f.imagePath);
                auto t = std::make_unique<Texture2D>();
                t->upload(*img);
                it = m_textures.emplace(f.imagePath, std::move(t)).first;
            } catch (const std::exception& e) {
                m_failed[f.imagePath] = e.what();
                m_imageError = e.what();
            }
        }
        if (it != m_textures.end()) tex = it->second.get();
    }
    std::vector<Vertex> v;
    const Rect r{ox, 0, double(f.imageWidth), double(f.imageHeight)};
    appendRect(v, r, tex ? glm::vec4(1.0f) : glm::vec4(0.35f, 0.35f, 0.38f, 1.0f));
    // uv: image row 0 is the top, and textures are uploaded top row first, so v = y / H.
    const glm::vec2 uvs[6] = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 6; ++i) v[static_cast<std::size_t>(i)].uv = uvs[i];
    m_quad.upload(v, Primitive::Triangles);
    if (tex) tex->bind(0);
    m_shader.set("u_useTexture", tex ? 1 : 0);
    m_quad.draw();
    m_shader.set("u_useTexture", 0);
}

void FacadeRenderer::draw(const Session& session, const Camera2D& camera, const ViewRect& view, const FacadeViewState& state) {
    const Document& doc = session.document();
    const ShapeTree& tree = doc.tree();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    m_shader.use();
    m_shader.set("u_mvp", camera.matrix(view));
    m_shader.set("u_texture", 0);
    m_shader.set("u_tint", glm::vec4(1.0f));
    m_shader.set("u_useTexture", 0);

    // Line widths are in screen pixels, so geometry depends on the zoom; quantise it so smooth
    // zooming rebuilds a few times per doubling rather than every frame.
    const double zoomBucket = std::round(std::log2(camera.zoom) * 8.0);
    const double px = 1.0 / std::exp2(zoomBucket / 8.0);
    std::uint64_t viewKey = mix(doc.revision(), static_cast<std::uint64_t>(zoomBucket + 10000));
    viewKey = mix(viewKey, static_cast<std::uint64_t>(state.fill));
    viewKey = mix(viewKey, static_cast<std::uint64_t>(state.fillAlpha * 1000));
    viewKey = mix(viewKey, session.activeSyncGroup());
    for (NodeId n : session.selection()) viewKey = mix(viewKey, n);

    // Group membership for fills: the first group (by id) a leaf or one of its ancestors is in.
    std::unordered_map<NodeId, GroupId> groupOf;
    if (state.fill == FillMode::Group)
        for (const Group& g : doc.groups())
            for (NodeId m : g.members) groupOf.emplace(m, g.id);

    for (std::size_t fi = 0; fi < doc.facades().size(); ++fi) {
        const Facade& f = doc.facades()[fi];
        const double ox = layoutOffset(doc, static_cast<int>(fi));
        if (state.showPhoto) drawPhoto(f, ox);
        m_shader.use();
        GpuMesh& mesh = m_cache.get(fi, mix(viewKey, fi), Primitive::Triangles, [&](std::vector<Vertex>& v) {
            auto shifted = [&](Rect r) {
                r.x += ox;
                return r;
            };
            const std::vector<NodeId> all = tree.subtree(f.root);
            v.reserve(all.size() * 30);
            if (state.fill != FillMode::None) {
                for (NodeId id : tree.leaves(f.root)) {
                    std::optional<std::uint64_t> key;
                    switch (state.fill) {
                        case FillMode::Group:
                            for (NodeId a = id; a != kNoNode && !key; a = tree.shape(a).parent)
                                if (auto it = groupOf.find(a); it != groupOf.end()) key = it->second;
                            break;
                        case FillMode::Cluster:
                            for (NodeId a = id; a != kNoNode && !key; a = tree.shape(a).parent)
                                if (tree.shape(a).clusterId != kNoCluster) key = static_cast<std::uint64_t>(tree.shape(a).clusterId);
                            break;
                        case FillMode::Material:
                            if (auto m = tree.effectiveMaterial(id)) key = static_cast<std::uint64_t>(*m);
                            break;
                        case FillMode::Class:
                            if (auto c = tree.effectiveSemantic(id); c != SemanticClass::Unset) key = static_cast<std::uint64_t>(labelIndex(c));
                            break;
                        case FillMode::None: break;
                    }
                    if (key) appendRect(v, shifted(tree.shape(id).rect), categoryColor(*key, state.fillAlpha));
                }
            }
            // Split lines of inner shapes (the handles), then leaf outlines.
            for (NodeId id : all) {
                const Shape& s = tree.shape(id);
                if (s.isLeaf()) continue;
                const Rect r = shifted(s.rect);
                for (double pos : tree.splitPositions(id)) {
                    if (s.splitDirection == SplitDirection::Horizontal)
                        appendLine(v, {r.x, pos}, {r.right(), pos}, 2.0 * px, kOutline);
                    else
                        appendLine(v, {pos + ox, r.y}, {pos + ox, r.bottom()}, 2.0 * px, kOutline);
                }
            }
            appendOutline(v, shifted(tree.shape(f.root).rect), 2.0 * px, kOutline);
            if (session.activeSyncGroup() != kNoGroup)
                if (const Group* g = doc.findGroup(session.activeSyncGroup()))
                    for (NodeId m : g->members)
                        if (tree.contains(m) && tree.rootOf(m) == f.root) appendOutline(v, shifted(tree.shape(m).rect), 3.0 * px, kSyncMember);
            for (NodeId sel : session.selection()) {
                if (!tree.contains(sel) || tree.rootOf(sel) != f.root) continue;
                const Rect r = shifted(tree.shape(sel).rect);
                appendRect(v, r, glm::vec4(kSelected.r, kSelected.g, kSelected.b, 0.18f));
                appendOutline(v, r, 3.0 * px, kSelected);
            }
            (void)kLeafOutline;
        });
        mesh.draw();
    }
    m_cache.evictUntouched();

    std::vector<Vertex> t;
    const double spx = 1.0 / camera.zoom;
    if (state.hoveredLine.valid()) appendLine(t, state.hoveredLine.a, state.hoveredLine.b, 4.0 * spx, kHover);
    if (state.previewLine) appendLine(t, state.previewLine->first, state.previewLine->second, 2.0 * spx, kPreview);
    for (const auto& [a, b] : state.previewLines) appendLine(t, a, b, 2.0 * spx, kPreview);
    for (std::size_t i = 0; i < state.pendingPoints.size(); ++i) {
        const Vec2 p = state.pendingPoints[i];
        appendRect(t, {p.x - 4 * spx, p.y - 4 * spx, 8 * spx, 8 * spx}, kPreview);
        const bool last = i + 1 == state.pendingPoints.size();
        if (!last || (state.closePending && state.pendingPoints.size() > 2))
            appendLine(t, p, state.pendingPoints[last ? 0 : i + 1], 2.0 * spx, kPreview);
    }
    if (!t.empty()) {
        m_transient.upload(t, Primitive::Triangles);
        m_transient.draw();
    }
    glDisable(GL_BLEND);
}

}  // namespace fenestra::render
