#include "algo/lidar/enhance_pipeline.h"

#include "model/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fenestra::lidar {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kPi = 3.14159265358979323846;

glm::dvec3 newellNormal(const Mesh& m, std::size_t f) {
    glm::dvec3 n(0.0);
    const auto& face = m.faces[f];
    for (std::size_t i = 0; i < face.size(); ++i) {
        const glm::dvec3& a = m.vertices[face[i]];
        const glm::dvec3& b = m.vertices[face[(i + 1) % face.size()]];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

nlohmann::json vec(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

Mesh rectifyToWalls(const Mesh& coarse, const std::vector<WallFrame2D>& frames, std::vector<int>* faceOfWall) {
    Mesh m = coarse;
    if (faceOfWall) faceOfWall->clear();
    std::vector<char> used(m.faces.size(), 0);
    for (std::size_t w = 0; w < frames.size(); ++w) {
        const WallFrame2D& fr = frames[w];
        int best = -1;
        double bestScore = std::numeric_limits<double>::max();
        for (std::size_t f = 0; f < m.faces.size(); ++f) {
            if (used[f] || m.faces[f].size() < 3) continue;
            glm::dvec3 n = newellNormal(m, f);
            if (glm::length(n) == 0.0) continue;
            n = glm::normalize(n);
            if (std::abs(n.z) > std::sin(10.0 * kPi / 180.0)) continue;
            n.z = 0.0;
            n = glm::normalize(n);
            const double cosine = glm::dot(n, fr.normal);
            if (cosine < std::cos(10.0 * kPi / 180.0)) continue;
            glm::dvec3 c(0.0);
            for (std::uint32_t v : m.faces[f]) c += m.vertices[v];
            c /= static_cast<double>(m.faces[f].size());
            // The face must lie along the wall, not beside it: its centre within the wall's extent.
            const double along = glm::dot(c - fr.origin, fr.u);
            if (fr.width > 0.0 && (along < -0.5 || along > fr.width + 0.5)) continue;
            const double score = std::acos(std::clamp(cosine, -1.0, 1.0)) + std::abs(fr.depthOf(c));
            if (score < bestScore) {
                bestScore = score;
                best = static_cast<int>(f);
            }
        }
        if (best < 0)
            throw InvalidArgumentError("wall " + std::to_string(w) + ": no vertical face of the coarse model lies along it (normal within 10°)");
        used[static_cast<std::size_t>(best)] = 1;
        if (faceOfWall) faceOfWall->push_back(best);
        const auto& face = m.faces[static_cast<std::size_t>(best)];
        glm::dvec3 c(0.0);
        for (std::uint32_t v : face) c += m.vertices[v];
        c /= static_cast<double>(face.size());
        const double shift = -fr.depthOf(c);
        for (std::uint32_t v : face) m.vertices[v] += shift * fr.normal;
        double fTop = -std::numeric_limits<double>::max();
        for (std::uint32_t v : face) fTop = std::max(fTop, m.vertices[v].z);
        const double wallTop = (fr.origin + fr.height * fr.v).z;
        if (fr.height > 0.0 && wallTop > fTop + 0.05)
            for (auto& v : m.vertices)
                if (std::abs(v.z - fTop) < 1e-6) v.z = wallTop;
    }
    return m;
}

WallFrame2D facadeWallFrame(const Facade& f, const glm::dvec3& meshOrigin) {
    if (!f.wallFrame) throw InvalidArgumentError("façade " + f.name + " is not a LiDAR wall (it has no wall frame)");
    WallFrame2D fr;
    fr.origin = f.wallFrame->origin - meshOrigin;
    fr.u = f.wallFrame->u;
    fr.v = f.wallFrame->v;
    fr.normal = f.wallFrame->normal;
    fr.width = f.imageWidth * f.metresPerUnit;
    fr.height = f.wallFrame->heightMetres;
    return fr;
}

DocumentSculptInput sculptInputFromDocument(const Document& doc, const Mesh& coarse) {
    DocumentSculptInput in;
    std::vector<WallFrame2D> frames;
    std::vector<int> facadeOfFrame;
    for (std::size_t i = 0; i < doc.facades().size(); ++i)
        if (doc.facades()[i].wallFrame) {
            frames.push_back(facadeWallFrame(doc.facades()[i], coarse.origin));
            facadeOfFrame.push_back(static_cast<int>(i));
        }
    if (frames.empty()) throw InvalidArgumentError("the document has no LiDAR façade (run facade-split first)");
    in.rectified = rectifyToWalls(coarse, frames);
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const Facade& f = doc.facades()[static_cast<std::size_t>(facadeOfFrame[k])];
        const double m = f.metresPerUnit;
        for (NodeId id : doc.tree().subtree(f.root)) {
            const Shape& s = doc.tree().shape(id);
            if (!s.attributes.templateAssignment) continue;
            const TemplateAssignment& a = *s.attributes.templateAssignment;
            const TemplateEntry* e = doc.templates().find(a.name);
            if (!e) throw InvalidArgumentError("façade " + f.name + ", tile " + doc.pathOf(id) + ": template '" + a.name + "' is not in the library");
            DocumentElement d;
            d.facade = facadeOfFrame[k];
            d.shape = id;
            d.path = doc.pathOf(id);
            d.templateName = a.name;
            d.position = {(s.rect.x + a.offset.x) * m, f.wallFrame->heightMetres - (s.rect.y + a.offset.y) * m};
            d.depthScale = e->weight * a.weight;
            in.elements.push_back({e->mesh, frames[k], d.position, d.depthScale});
            in.where.push_back(std::move(d));
        }
    }
    for (const Facade& f : doc.facades())
        if (!f.wallFrame)
            for (NodeId id : doc.tree().subtree(f.root))
                if (doc.tree().shape(id).attributes.templateAssignment) ++in.skippedPhotoFacades;
    return in;
}

sculpt::SculptResult sculptDocumentInput(const DocumentSculptInput& input, const sculpt::SculptOptions& options) {
    std::vector<sculpt::SculptBox> boxes;
    for (std::size_t i = 0; i < input.elements.size(); ++i) {
        try {
            auto b = sculpt::buildSculptBoxes(input.elements[i], static_cast<int>(i));
            boxes.insert(boxes.end(), b.begin(), b.end());
        } catch (const InvalidArgumentError& e) {
            const DocumentElement& d = input.where[i];
            throw InvalidArgumentError("façade " + std::to_string(d.facade) + ", tile " + d.path + " (template " + d.templateName + "): " + e.what());
        }
    }
    return sculpt::sculpt(input.rectified, boxes, options);
}

std::vector<WallPlacement> fitWall(const FacadeGrid& grid, const std::vector<CodedPlanarMesh>& templates, const FittingParams& fitting,
                                   bool regularise, const RegularisationParams& regularisation) {
    std::vector<TemplatePlacement> ps = fitTemplates(grid, templates, fitting);
    if (regularise && !ps.empty()) ps = regulariseLayout(grid, templates, ps, regularisation).placements;
    std::vector<WallPlacement> out;
    for (const TemplatePlacement& p : ps) {
        WallPlacement w{p, templates[static_cast<std::size_t>(p.templateIndex)].name, false};
        const auto b = templates[static_cast<std::size_t>(p.templateIndex)].bounds();
        // The search box may push an element at the wall's edge over it by up to half the box; the
        // sculptor refuses templates outside the wall, so such an element is moved back inside.
        const double x = std::clamp(p.x, -b.x0, std::max(-b.x0, grid.width - b.x1));
        const double y = std::clamp(p.y, -b.y0, std::max(-b.y0, grid.height - b.y1));
        if (x != p.x || y != p.y) {
            w.placement.x = x;
            w.placement.y = y;
            w.clamped = true;
        }
        out.push_back(std::move(w));
    }
    return out;
}

EnhanceResult runEnhance(const PointCloud& cloud, const std::optional<Mesh>& mesh, const std::vector<CodedPlanarMesh>& templates,
                         const EnhanceParams& params, const EnhanceProgress& progress) {
    if (templates.empty()) throw InvalidArgumentError("enhance needs at least one template");
    for (const CodedPlanarMesh& t : templates) validate(t, "template " + t.name);
    auto stage = [&](const char* name) {
        if (progress) progress(name);
        return Clock::now();
    };
    EnhanceResult r;
    const auto t0 = Clock::now();

    // Map: the first two stages of runFacadeSplit, kept apart here so each stage reports its own time.
    auto t = stage("map");
    PlaneSegmentationParams seg = params.split.segmentation;
    seg.maxPlanes = std::max(seg.maxPlanes, params.split.mapping.walls + 2);
    const std::vector<PlaneSegment> segments = detectVerticalPlanes(cloud, seg);
    if (segments.empty()) throw InvalidArgumentError("no vertical wall plane found in the scan");
    r.split.ms["segmentation"] = 1e3 * secondsSince(t);
    const auto tm = Clock::now();
    Mesh model;
    if (mesh) {
        model = *mesh;
    } else {
        model = boxFromSegments(cloud, segments);
        r.split.meshFromScan = true;
    }
    r.split.mapping = mapSegments(cloud, model, segments, params.split.mapping);
    r.split.ms["mapping"] = 1e3 * secondsSince(tm);
    r.seconds["map"] = secondsSince(t);

    t = stage("split");
    double b = 0, h = 0, v = 0, c = 0;
    for (const MappedWall& w : r.split.mapping.walls) {
        WallResult wr;
        wr.wall = w;
        wr.grid = splitFacade(w.points, w.frame.width, w.frame.height, params.split.split);
        b += wr.grid.ms.boundary;
        h += wr.grid.ms.horizontal;
        v += wr.grid.ms.vertical;
        c += wr.grid.ms.confidence;
        r.split.walls.push_back(std::move(wr));
    }
    r.split.ms["boundary"] = b;
    r.split.ms["horizontal"] = h;
    r.split.ms["vertical"] = v;
    r.split.ms["confidence"] = c;
    r.seconds["split"] = secondsSince(t);
    r.split.ms["total"] = 1e3 * secondsSince(t0);

    t = stage("fit");
    for (const WallResult& wr : r.split.walls) r.placements.push_back(fitWall(wr.grid, templates, params.fitting, params.regularise, params.regularisation));
    r.seconds["fit"] = secondsSince(t);

    t = stage("sculpt");
    std::vector<sculpt::SculptBox> boxes;
    for (std::size_t w = 0; w < r.placements.size(); ++w)
        for (const WallPlacement& p : r.placements[w]) {
            sculpt::PlacedElement e{templates[static_cast<std::size_t>(p.placement.templateIndex)], r.split.walls[w].wall.frame,
                                    {p.placement.x, p.placement.y}, 1.0};
            try {
                auto bx = sculpt::buildSculptBoxes(e, static_cast<int>(r.elements.size()));
                boxes.insert(boxes.end(), bx.begin(), bx.end());
            } catch (const InvalidArgumentError& err) {
                throw InvalidArgumentError("wall " + std::to_string(w) + ", floor " + std::to_string(p.placement.floor) + ", column " +
                                           std::to_string(p.placement.column) + " (template " + p.templateName + "): " + err.what());
            }
            r.elements.push_back(std::move(e));
        }
    try {
        r.sculpted = sculpt::sculpt(r.split.mapping.rectified, boxes, params.sculpt);
    } catch (const InvalidArgumentError& err) {
        // Sparse wall points (airborne lidar) can put a wall's plane or top far from the model's, and
        // pushing the face / raising the top drags shared vertices until the solid folds through
        // itself. Say so, with how far each wall moved, rather than only what the booleans refused.
        if (!sculpt::checkMesh(r.split.mapping.rectified).solid() && sculpt::checkMesh(model).solid()) {
            std::string moved;
            for (std::size_t w = 0; w < r.split.mapping.walls.size(); ++w) {
                const MappedWall& mw = r.split.mapping.walls[w];
                char buf[160];
                std::snprintf(buf, sizeof buf, "%swall %zu pushed %+.2f m, top raised %.2f m", moved.empty() ? "" : "; ", w, mw.shift, mw.raised);
                moved += buf;
            }
            throw InvalidArgumentError("rectifying the model onto the scanned wall(s) (" + moved +
                                       ") leaves a solid that intersects itself, so it cannot be sculpted: " + err.what());
        }
        throw;
    }
    r.seconds["sculpt"] = secondsSince(t);

    t = stage("check");
    r.check = sculpt::checkMesh(r.sculpted.mesh);
    r.seconds["check"] = secondsSince(t);
    r.seconds["total"] = secondsSince(t0);
    if (progress) progress("done");
    return r;
}

nlohmann::json enhanceToJson(const EnhanceResult& r, const PointCloud& cloud, const std::vector<CodedPlanarMesh>& templates) {
    using nlohmann::json;
    json stages = json::object();
    for (const auto& [k, s] : r.seconds) stages[k] = s;
    json names = json::array();
    for (const CodedPlanarMesh& t : templates) names.push_back(t.name);
    json walls = json::array();
    for (std::size_t w = 0; w < r.split.walls.size(); ++w) {
        const WallFrame2D& f = r.split.walls[w].wall.frame;
        const FacadeGrid& g = r.split.walls[w].grid;
        json placements = json::array();
        for (const WallPlacement& p : r.placements[w])
            placements.push_back({{"floor", p.placement.floor},
                                  {"column", p.placement.column},
                                  {"template", p.templateName},
                                  {"offset", {p.placement.x, p.placement.y}},
                                  {"score", p.placement.score},
                                  {"alignment_error", p.placement.alignmentError},
                                  {"edge_fit", p.placement.edgeFit},
                                  {"replicated", p.placement.replicated},
                                  {"clamped", p.clamped}});
        walls.push_back({{"index", w},
                         {"frame",
                          {{"origin", vec(cloud.origin + f.origin)}, {"u", vec(f.u)}, {"v", vec(f.v)}, {"normal", vec(f.normal)}, {"width", f.width},
                           {"height", f.height}}},
                         {"points", r.split.walls[w].wall.points.size()},
                         {"floors", g.floors.size()},
                         {"columns", g.columnLines.size() + 1},
                         {"floor_lines", g.floorLines},
                         {"column_lines", g.columnLines},
                         {"placements", std::move(placements)}});
    }
    const sculpt::SculptStats& st = r.sculpted.stats;
    const sculpt::MeshCheck& mc = r.check;
    const sculpt::SemanticSummary sem = sculpt::summarizeSemantics(r.sculpted);
    return {{"stages", stages},
            {"points", cloud.size()},
            {"mesh_from_scan", r.split.meshFromScan},
            {"templates", names},
            {"walls", walls},
            {"elements", r.elements.size()},
            {"sculpt",
             {{"path", st.path}, {"fallback_reason", st.fallbackReason}, {"boxes", st.boxCount}, {"operations", st.operandCount}, {"ms", st.msTotal}}},
            {"mesh",
             {{"vertices", mc.vertices},
              {"faces", mc.faces},
              {"closed", mc.closed()},
              {"manifold", mc.manifold()},
              {"oriented", mc.oriented()},
              {"degenerate_faces", mc.degenerateFaces},
              {"self_intersections", mc.selfIntersections},
              {"non_planar_faces", mc.nonPlanarFaces},
              {"max_plane_distance", mc.maxPlaneDistance},
              {"duplicate_vertices", mc.duplicateVertices},
              {"volume", mc.volume},
              {"ok", mc.ok()},
              {"summary", mc.summary()}}},
            {"semantics", {{"windows", sem.windows}, {"doors", sem.doors}, {"area", sem.area}}}};
}

}  // namespace fenestra::lidar
