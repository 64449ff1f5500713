#include "algo/lidar/template_fitting.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>

namespace fenestra::lidar {

const char* toString(EdgeFitNorm n) {
    switch (n) {
        case EdgeFitNorm::Paper: return "paper";
        case EdgeFitNorm::PerPoint: return "per-point";
        case EdgeFitNorm::Perimeter: return "perimeter";
    }
    return "?";
}

const char* toString(TemplateChoice c) {
    switch (c) {
        case TemplateChoice::PerCell: return "per-cell";
        case TemplateChoice::ColumnGroups: return "column-groups";
        case TemplateChoice::SizeGroups: return "size-groups";
    }
    return "?";
}

namespace {

struct Segment {
    glm::dvec2 a, b;
};

// The edges fitted against points: those of the hole faces (every face when there is none, as
// holeBounds falls back to bounds). An edge shared by two hole faces (a pane split in two) counts once.
std::vector<Segment> holeEdges(const CodedPlanarMesh& mesh) {
    bool anyHole = false;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) anyHole = anyHole || mesh.isHoleFace(f);
    std::set<std::pair<int, int>> seen;
    std::vector<Segment> out;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        if (anyHole && !mesh.isHoleFace(f)) continue;
        const auto& vs = mesh.faces[f].vertices;
        for (std::size_t i = 0; i < vs.size(); ++i) {
            const int a = vs[i], b = vs[(i + 1) % vs.size()];
            if (!seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
            const Vec2 pa = mesh.vertices[static_cast<std::size_t>(a)], pb = mesh.vertices[static_cast<std::size_t>(b)];
            out.push_back({{pa.x, pa.y}, {pb.x, pb.y}});
        }
    }
    return out;
}

double pointSegmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

Box2 toBox(const CodedPlanarMesh::Bounds& b, glm::dvec2 at) { return {b.x0 + at.x, b.y0 + at.y, b.x1 + at.x, b.y1 + at.y}; }

double perimeter(const std::vector<Segment>& edges) {
    double s = 0.0;
    for (const Segment& e : edges) s += glm::length(e.b - e.a);
    return s;
}

// Everything about a template the search evaluates many times.
struct Prepared {
    std::vector<Segment> edges;     // hole edges, moved outward by the boundary offset
    CodedPlanarMesh::Bounds hole;   // hole box, grown by the boundary offset
    double perimeter = 0.0;
};

// Each edge moves by `delta` along its outward normal (faces are counter-clockwise, so the outward
// normal of a→b is (dy, −dx)). The corners are not re-joined: a gap of about delta at a convex
// corner loses nothing measurable, and edges shared by two hole faces are rare in templates.
std::vector<Segment> offsetEdges(std::vector<Segment> edges, double delta) {
    if (delta == 0.0) return edges;
    for (Segment& e : edges) {
        const glm::dvec2 d = e.b - e.a;
        const double len = glm::length(d);
        if (len <= 0.0) continue;
        const glm::dvec2 n{d.y / len, -d.x / len};
        e.a += delta * n;
        e.b += delta * n;
    }
    return edges;
}

double edgeFitSumPrepared(const Prepared& t, glm::dvec2 at, const std::vector<glm::dvec2>& points, double mu) {
    double s = 0.0;
    for (const glm::dvec2& p0 : points) {
        const glm::dvec2 p = p0 - at;  // template coordinates
        // Cheap reject: farther than µ from the hole box cannot be within µ of its edges (they lie in it).
        if (p.x < t.hole.x0 - mu || p.x > t.hole.x1 + mu || p.y < t.hole.y0 - mu || p.y > t.hole.y1 + mu) continue;
        for (const Segment& e : t.edges) {
            const double d = pointSegmentDistance(p, e.a, e.b);
            if (d < mu) s += 1.0 - d / mu;
        }
    }
    return s;
}

FitScore scorePrepared(const Prepared& t, glm::dvec2 at, const std::vector<glm::dvec2>& points, const Box2& clusterBox, double spacing,
                       const FittingParams& p) {
    FitScore f;
    f.alignmentError = alignmentError(clusterBox, toBox(t.hole, at));
    const double sum = edgeFitSumPrepared(t, at, points, p.mu);
    switch (p.edgeFit) {
        case EdgeFitNorm::Paper: f.edgeFit = sum; break;
        case EdgeFitNorm::PerPoint: f.edgeFit = points.empty() ? 0.0 : sum / static_cast<double>(points.size()); break;
        case EdgeFitNorm::Perimeter: f.edgeFit = sum / std::max(1.0, t.perimeter / std::max(spacing, 1e-3)); break;
    }
    f.score = p.lambda * f.alignmentError - (1.0 - p.lambda) * f.edgeFit;
    return f;
}

void checkParams(const FittingParams& p) {
    if (!(p.lambda >= 0.0 && p.lambda <= 1.0)) throw InvalidArgumentError("template fitting: lambda must be in [0, 1]");
    if (!(p.mu > 0.0) || !std::isfinite(p.mu)) throw InvalidArgumentError("template fitting: mu must be > 0 metres");
    if (!(p.searchBox >= 0.0) || !std::isfinite(p.searchBox)) throw InvalidArgumentError("template fitting: searchBox must be >= 0 metres");
    if (!(p.searchStep > 0.0) || !std::isfinite(p.searchStep)) throw InvalidArgumentError("template fitting: searchStep must be > 0 metres");
    const double n = std::floor(p.searchBox / p.searchStep + 1e-9) + 1.0;
    if (n * n > 1e6) throw InvalidArgumentError("template fitting: more than 10^6 search positions (searchBox / searchStep too large)");
    if (!(p.boxQuantile >= 0.0 && p.boxQuantile < 0.5)) throw InvalidArgumentError("template fitting: boxQuantile must be in [0, 0.5)");
    if (!std::isfinite(p.boundaryOffset)) throw InvalidArgumentError("template fitting: boundaryOffset must be finite");
    if (!(p.clusterMargin >= 0.0)) throw InvalidArgumentError("template fitting: clusterMargin must be >= 0 metres");
    if (!(p.groupSizeTolerance >= 0.0) || !std::isfinite(p.groupSizeTolerance))
        throw InvalidArgumentError("template fitting: groupSizeTolerance must be >= 0 metres");
    if (!(p.groupColumnTolerance >= 0.0) || !std::isfinite(p.groupColumnTolerance))
        throw InvalidArgumentError("template fitting: groupColumnTolerance must be >= 0 metres");
}

double boundaryOffsetFor(const FittingParams& p, double spacing) { return p.boundaryOffset < 0.0 ? 0.5 * spacing : p.boundaryOffset; }

std::vector<Prepared> prepare(const std::vector<CodedPlanarMesh>& templates, double delta) {
    if (templates.empty()) throw InvalidArgumentError("template fitting: no templates");
    std::vector<Prepared> out;
    for (std::size_t i = 0; i < templates.size(); ++i) {
        validate(templates[i], "template " + std::to_string(i) + " (" + templates[i].name + ")");
        Prepared p;
        const std::vector<Segment> raw = holeEdges(templates[i]);
        p.perimeter = perimeter(raw);
        p.edges = offsetEdges(raw, delta);
        p.hole = templates[i].holeBounds();
        p.hole.x0 -= delta;
        p.hole.y0 -= delta;
        p.hole.x1 += delta;
        p.hole.y1 += delta;
        out.push_back(std::move(p));
    }
    return out;
}

ClusterFit fitPrepared(const std::vector<Prepared>& ts, const std::vector<glm::dvec2>& points, const Box2& box, double spacing,
                       const FittingParams& p) {
    ClusterFit r;
    const glm::dvec2 cc{0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1)};
    const int half = static_cast<int>(std::floor(0.5 * p.searchBox / p.searchStep + 1e-9));
    double bestScore = std::numeric_limits<double>::infinity();
    for (std::size_t m = 0; m < ts.size(); ++m) {
        const Prepared& t = ts[m];
        const glm::dvec2 origin0 = cc - glm::dvec2{0.5 * (t.hole.x0 + t.hole.x1), 0.5 * (t.hole.y0 + t.hole.y1)};
        FitScore best;
        best.score = std::numeric_limits<double>::infinity();
        glm::dvec2 bestAt = origin0;
        int bestRing = std::numeric_limits<int>::max();
        for (int iy = -half; iy <= half; ++iy)
            for (int ix = -half; ix <= half; ++ix) {
                const glm::dvec2 at = origin0 + p.searchStep * glm::dvec2{ix, iy};
                const FitScore f = scorePrepared(t, at, points, box, spacing, p);
                // Ties (a flat score, e.g. no points near any edge) go to the position nearest C_c.
                const int ring = std::max(std::abs(ix), std::abs(iy));
                if (f.score < best.score - 1e-12 || (std::abs(f.score - best.score) <= 1e-12 && ring < bestRing)) {
                    best = f;
                    bestAt = at;
                    bestRing = ring;
                }
            }
        r.at.push_back(bestAt);
        r.score.push_back(best);
        if (best.score < bestScore) {
            bestScore = best.score;
            r.best = static_cast<int>(m);
        }
    }
    return r;
}

int tileOf(const FloorRow& f, double x) {
    return static_cast<int>(std::upper_bound(f.columnLines.begin(), f.columnLines.end(), x) - f.columnLines.begin());
}

Box2 clusterBox(const std::vector<glm::dvec2>& pts, const Opening2D& o, double q) {
    if (q <= 0.0 || pts.size() < 8) return {o.x0, o.y0, o.x1, o.y1};
    std::vector<double> xs, ys;
    for (const glm::dvec2& p : pts) {
        xs.push_back(p.x);
        ys.push_back(p.y);
    }
    auto quantile = [](std::vector<double>& v, double f) {
        const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size() - 1) + 0.5));
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
        return v[i];
    };
    Box2 b{quantile(xs, q), quantile(ys, q), quantile(xs, 1.0 - q), quantile(ys, 1.0 - q)};
    if (!(b.x1 > b.x0 && b.y1 > b.y0)) return {o.x0, o.y0, o.x1, o.y1};
    return b;
}

}  // namespace

double alignmentError(const Box2& c, const Box2& t) {
    const double at = t.area();
    if (!(at > 0.0)) throw InvalidArgumentError("template fitting: the template's hole box has no area");
    const Box2 i{std::max(c.x0, t.x0), std::max(c.y0, t.y0), std::min(c.x1, t.x1), std::min(c.y1, t.y1)};
    const double sym = at + c.area() - 2.0 * i.area();
    return sym / at;
}

double edgeFitSum(const CodedPlanarMesh& mesh, glm::dvec2 at, const std::vector<glm::dvec2>& points, double mu) {
    Prepared t;
    t.edges = holeEdges(mesh);
    t.hole = mesh.holeBounds();
    return edgeFitSumPrepared(t, at, points, mu);
}

FitScore fitScore(const CodedPlanarMesh& mesh, glm::dvec2 at, const std::vector<glm::dvec2>& points, const Box2& clusterBox, double spacing,
                  const FittingParams& params) {
    checkParams(params);
    const std::vector<Prepared> t = prepare({mesh}, boundaryOffsetFor(params, spacing));
    return scorePrepared(t[0], at, points, clusterBox, spacing, params);
}

ClusterFit fitCluster(const std::vector<CodedPlanarMesh>& templates, const std::vector<glm::dvec2>& points, const Box2& clusterBox, double spacing,
                      const FittingParams& params) {
    checkParams(params);
    return fitPrepared(prepare(templates, boundaryOffsetFor(params, spacing)), points, clusterBox, spacing, params);
}

std::vector<glm::dvec2> clusterPoints(const FacadeGrid& grid, const Opening2D& o, double margin) {
    std::vector<glm::dvec2> out;
    for (const glm::dvec2& p : grid.boundary)
        if (p.x >= o.x0 - margin && p.x <= o.x1 + margin && p.y >= o.y0 - margin && p.y <= o.y1 + margin) out.push_back(p);
    return out;
}

std::vector<TemplatePlacement> fitTemplates(const FacadeGrid& grid, const std::vector<CodedPlanarMesh>& templates, const FittingParams& params) {
    checkParams(params);
    const double spacing = grid.spacing > 0.0 ? grid.spacing : 0.05;
    const std::vector<Prepared> ts = prepare(templates, boundaryOffsetFor(params, spacing));

    struct Pending {
        int floor, column;
        const Opening2D* opening;
    };
    std::vector<TemplatePlacement> out;
    std::vector<Pending> replicated;
    // The confident floor's fits by column, for the replicated openings.
    std::vector<std::pair<int, std::pair<TemplatePlacement, Opening2D>>> confident;

    // One fitted cell: its cluster box and every template's best placement and score.
    struct Cell {
        int floor = 0, column = 0;
        const Opening2D* opening = nullptr;
        Box2 box;
        ClusterFit fit;
        int chosen = -1, group = -1;
    };
    auto fitCell = [&](int fi, int column, const Opening2D& o) {
        std::vector<glm::dvec2> pts = clusterPoints(grid, o, params.clusterMargin);
        // An opening down to the wall's bottom edge (facade_split extends a door's box to it): its bottom
        // edge is the wall's, where no wall point can outline it. Without it the cluster's centroid and
        // box sat 0.2-0.3 m up and the door template was placed that high.
        if (o.y0 <= 0.0 && pts.size() >= 8)
            for (double x = o.x0; x <= o.x1; x += spacing) pts.push_back({x, 0.0});
        const Box2 box = clusterBox(pts, o, params.boxQuantile);
        Cell c;
        c.floor = fi;
        c.column = column;
        c.opening = &o;
        c.box = box;
        c.fit = fitPrepared(ts, pts, box, spacing, params);
        c.chosen = c.fit.best;
        return c;
    };
    auto placementOf = [](const Cell& c) {
        TemplatePlacement tp;
        tp.floor = c.floor;
        tp.column = c.column;
        tp.templateIndex = c.chosen;
        const auto m = static_cast<std::size_t>(c.chosen);
        tp.x = c.fit.at[m].x;
        tp.y = c.fit.at[m].y;
        tp.score = c.fit.score[m].score;
        tp.alignmentError = c.fit.score[m].alignmentError;
        tp.edgeFit = c.fit.score[m].edgeFit;
        tp.group = c.group;
        return tp;
    };

    std::vector<Cell> cells;
    for (int fi = 0; fi < static_cast<int>(grid.floors.size()); ++fi) {
        const FloorRow& f = grid.floors[static_cast<std::size_t>(fi)];
        for (const Opening2D& o : f.openings) {
            const int column = tileOf(f, 0.5 * (o.x0 + o.x1));
            if (o.replicated) {
                replicated.push_back({fi, column, &o});
                continue;
            }
            cells.push_back(fitCell(fi, column, o));
        }
    }

    if (params.choice != TemplateChoice::PerCell && !cells.empty()) {
        // Groups of equal elements: single-linkage components of "boxes of about the same size (and,
        // for ColumnGroups, in the same column)". The box, not the per-cell winner, decides, so a cell
        // whose noise picked a ×1.1 variant still joins its column's group. Union-find over all pairs
        // (a wall has tens of cells).
        std::vector<int> parent(cells.size());
        for (std::size_t i = 0; i < cells.size(); ++i) parent[i] = static_cast<int>(i);
        auto root = [&](int i) {
            while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)];
            return i;
        };
        const double st = params.groupSizeTolerance, ct = params.groupColumnTolerance;
        for (std::size_t i = 0; i < cells.size(); ++i)
            for (std::size_t j = i + 1; j < cells.size(); ++j) {
                const Box2 &a = cells[i].box, &b = cells[j].box;
                if (std::abs((a.x1 - a.x0) - (b.x1 - b.x0)) > st || std::abs((a.y1 - a.y0) - (b.y1 - b.y0)) > st) continue;
                if (params.choice == TemplateChoice::ColumnGroups && std::abs(0.5 * (a.x0 + a.x1) - 0.5 * (b.x0 + b.x1)) > ct) continue;
                // A door to the ground (its box from the wall's bottom edge) is no equal of an element on a
                // sill, however alike the boxes (gabled-shops: part-hidden shop windows took the door template).
                if ((cells[i].opening->y0 <= 0.0) != (cells[j].opening->y0 <= 0.0)) continue;
                parent[static_cast<std::size_t>(root(static_cast<int>(i)))] = root(static_cast<int>(j));
            }
        std::vector<int> groupOfRoot(cells.size(), -1);
        int groups = 0;
        for (std::size_t i = 0; i < cells.size(); ++i) {
            int& g = groupOfRoot[static_cast<std::size_t>(root(static_cast<int>(i)))];
            if (g < 0) g = groups++;
            cells[i].group = g;
        }
        // Per group, the template with the lowest sum of its per-cell best scores.
        std::vector<std::vector<double>> sum(static_cast<std::size_t>(groups), std::vector<double>(ts.size(), 0.0));
        for (const Cell& c : cells)
            for (std::size_t m = 0; m < ts.size(); ++m) sum[static_cast<std::size_t>(c.group)][m] += c.fit.score[m].score;
        std::vector<int> chosen(static_cast<std::size_t>(groups), 0);
        for (std::size_t g = 0; g < sum.size(); ++g)
            chosen[g] = static_cast<int>(std::min_element(sum[g].begin(), sum[g].end()) - sum[g].begin());
        for (Cell& c : cells) c.chosen = chosen[static_cast<std::size_t>(c.group)];
    }

    for (const Cell& c : cells) {
        const TemplatePlacement tp = placementOf(c);
        // A cluster no template explains (a tree trunk's shadow, a door without a door template) is
        // no element: nothing is placed, and nothing is copied from it.
        if (params.maxAlignmentError >= 0 && tp.alignmentError > params.maxAlignmentError) continue;
        confident.push_back({c.floor * 100000 + c.column, {tp, *c.opening}});
        out.push_back(tp);
    }
    for (const Pending& r : replicated) {
        // The source: the floor the split copied the opening from (its region's confident floor when
        // it did not say), same column.
        const FloorRow& rf = grid.floors[static_cast<std::size_t>(r.floor)];
        int source = r.opening->sourceFloor;
        if (source < 0) source = rf.region >= 0 && static_cast<std::size_t>(rf.region) < grid.regions.size() ? grid.regions[static_cast<std::size_t>(rf.region)].confidentFloor : grid.confidentFloor;
        if (source < 0) source = grid.confidentFloor;
        const int sourceColumn = source >= 0 ? tileOf(grid.floors[static_cast<std::size_t>(source)], 0.5 * (r.opening->x0 + r.opening->x1)) : r.column;
        auto it = std::find_if(confident.begin(), confident.end(), [&](const auto& c) { return c.first == source * 100000 + sourceColumn; });
        if (it == confident.end() && source == r.floor) {
            // Implied along its own row: the nearest fitted element of the same floor, translated.
            double best = std::numeric_limits<double>::max();
            const double cx = 0.5 * (r.opening->x0 + r.opening->x1);
            for (auto c = confident.begin(); c != confident.end(); ++c) {
                if (c->first / 100000 != source) continue;
                const double d = std::abs(0.5 * (c->second.second.x0 + c->second.second.x1) - cx);
                if (d < best) {
                    best = d;
                    it = c;
                }
            }
        }
        TemplatePlacement tp;
        if (it == confident.end()) {
            tp = placementOf(fitCell(r.floor, r.column, *r.opening));  // nothing to copy: fit what the split replicated (per cell)
        } else {
            tp = it->second.first;
            const Opening2D& co = it->second.second;
            tp.floor = r.floor;
            tp.column = r.column;
            tp.group = -1;
            tp.x += 0.5 * (r.opening->x0 + r.opening->x1) - 0.5 * (co.x0 + co.x1);
            tp.y += 0.5 * (r.opening->y0 + r.opening->y1) - 0.5 * (co.y0 + co.y1);
        }
        tp.replicated = true;
        out.push_back(tp);
    }
    std::sort(out.begin(), out.end(), [](const TemplatePlacement& a, const TemplatePlacement& b) {
        return a.floor != b.floor ? a.floor < b.floor : a.column != b.column ? a.column < b.column : a.x < b.x;
    });
    return out;
}

std::vector<int> matchPlacementsToBoxes(const std::vector<TemplatePlacement>& placements, const std::vector<CodedPlanarMesh>& templates,
                                        const std::vector<Box2>& boxes, double tolerance) {
    std::vector<int> out;
    std::vector<char> taken(boxes.size(), 0);
    for (std::size_t k = 0; k < placements.size(); ++k) {
        const TemplatePlacement& tp = placements[k];
        if (tp.templateIndex < 0 || static_cast<std::size_t>(tp.templateIndex) >= templates.size())
            throw InvalidArgumentError("matchPlacementsToBoxes: placement " + std::to_string(k) + " refers to a missing template");
        const auto hb = templates[static_cast<std::size_t>(tp.templateIndex)].holeBounds();
        const double x0 = tp.x + hb.x0, y0 = tp.y + hb.y0, x1 = tp.x + hb.x1, y1 = tp.y + hb.y1;
        int best = -1;
        double bestD = std::numeric_limits<double>::max();
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            const Box2& b = boxes[i];
            const double d = std::max({std::abs(x0 - b.x0), std::abs(y0 - b.y0), std::abs(x1 - b.x1), std::abs(y1 - b.y1)});
            if (!taken[i] && d < bestD) {
                bestD = d;
                best = static_cast<int>(i);
            }
        }
        if (best >= 0 && bestD <= tolerance) taken[static_cast<std::size_t>(best)] = 1;
        else best = -1;
        out.push_back(best);
    }
    return out;
}

double distanceToHoleOutline(const CodedPlanarMesh& mesh, glm::dvec2 at, glm::dvec2 p) {
    double d = std::numeric_limits<double>::infinity();
    for (const Segment& e : holeEdges(mesh)) d = std::min(d, pointSegmentDistance(p - at, e.a, e.b));
    return d;
}

double averageFittingRmse(const std::vector<TemplatePlacement>& placements, const std::vector<CodedPlanarMesh>& templates,
                          const std::vector<std::vector<glm::dvec2>>& clusters) {
    if (clusters.size() != placements.size()) throw InvalidArgumentError("averageFittingRmse: one cluster per placement expected");
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < placements.size(); ++i) {
        const TemplatePlacement& tp = placements[i];
        if (clusters[i].empty()) continue;
        if (tp.templateIndex < 0 || static_cast<std::size_t>(tp.templateIndex) >= templates.size())
            throw InvalidArgumentError("averageFittingRmse: placement " + std::to_string(i) + " refers to a missing template");
        const std::vector<Segment> edges = holeEdges(templates[static_cast<std::size_t>(tp.templateIndex)]);
        double s2 = 0.0;
        for (const glm::dvec2& s : clusters[i]) {
            double d = std::numeric_limits<double>::infinity();
            for (const Segment& e : edges) d = std::min(d, pointSegmentDistance(s - glm::dvec2{tp.x, tp.y}, e.a, e.b));
            s2 += d * d;
        }
        sum += std::sqrt(s2 / static_cast<double>(clusters[i].size()));
        ++n;
    }
    return n ? sum / n : 0.0;
}

}  // namespace fenestra::lidar
