#include "algo/sculpt/sculpt_boxes.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace fenestra::sculpt {
namespace {

constexpr double kParallel = 1.0 - 1e-9;  // |cos| above this: a face normal is along a direction
constexpr double kWallSlack = 1e-3;       // metres a template may stick out of its wall rectangle

std::string where(int element, int face, int code) {
    std::string s = "sculpt: element " + std::to_string(element);
    if (face >= 0) s += ", face " + std::to_string(face);
    if (code >= 0) s += ", code " + std::to_string(code);
    return s;
}

glm::dvec3 newellNormal(const std::vector<glm::dvec3>& poly) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec3& a = poly[i];
        const glm::dvec3& b = poly[(i + 1) % poly.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n * 0.5;  // length = area
}

void checkFrame(const lidar::WallFrame2D& f, int element) {
    const auto unit = [](const glm::dvec3& a) { return std::abs(glm::length(a) - 1.0) < 1e-6; };
    const bool finite = std::isfinite(f.origin.x) && std::isfinite(f.origin.y) && std::isfinite(f.origin.z);
    if (!finite || !unit(f.u) || !unit(f.v) || !unit(f.normal) || std::abs(glm::dot(f.u, f.v)) > 1e-6 ||
        std::abs(glm::dot(f.u, f.normal)) > 1e-6 || std::abs(glm::dot(f.v, f.normal)) > 1e-6)
        throw InvalidArgumentError(where(element, -1, -1) + ": the wall frame is not orthonormal (u, v, normal unit and perpendicular)");
}

}  // namespace

OpeningKind openingKind(const PlacedElement& element) {
    if (element.opening != OpeningKind::Auto) return element.opening;
    const double bottom = element.position.y + element.cpm.holeBounds().y0;
    return bottom <= kDoorSill ? OpeningKind::Door : OpeningKind::Window;
}

double SculptBox::volume() const { return glm::length(newellNormal(base)) * depth(); }

glm::dvec3 directionVector(SculptDirection direction, const lidar::WallFrame2D& frame) {
    switch (direction) {
    case SculptDirection::Into: return -frame.normal;
    case SculptDirection::OutOf: return frame.normal;
    case SculptDirection::Up: return frame.v;
    case SculptDirection::Down: return -frame.v;
    case SculptDirection::Left: return -frame.u;
    case SculptDirection::Right: return frame.u;
    }
    return frame.normal;
}

std::vector<PrismFace> prismFaces(const SculptBox& box) {
    std::vector<PrismFace> faces;
    const std::size_t n = box.base.size();
    faces.reserve(n + 2);
    const auto make = [](std::vector<glm::dvec3> poly) {
        PrismFace f;
        const glm::dvec3 nn = newellNormal(poly);
        f.area = glm::length(nn);
        f.normal = f.area > 0.0 ? nn / f.area : glm::dvec3(0.0);
        f.polygon = std::move(poly);
        return f;
    };
    faces.push_back(make(std::vector<glm::dvec3>(box.base.rbegin(), box.base.rend())));
    std::vector<glm::dvec3> top;
    top.reserve(n);
    for (const auto& p : box.base) top.push_back(p + box.extrusion);
    faces.push_back(make(std::move(top)));
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3& a = box.base[i];
        const glm::dvec3& b = box.base[(i + 1) % n];
        faces.push_back(make({a, b, b + box.extrusion, a + box.extrusion}));
    }
    return faces;
}

std::vector<glm::dvec3> shrinkPolygon(const std::vector<glm::dvec3>& polygon, const glm::dvec3& normal, double offset) {
    const std::size_t n = polygon.size();
    if (n < 3) throw InvalidArgumentError("sculpt: a polygon needs at least 3 vertices");
    if (!(offset >= 0.0) || !std::isfinite(offset)) throw InvalidArgumentError("sculpt: the offset must be a finite number >= 0");
    if (offset == 0.0) return polygon;
    const double area0 = glm::dot(newellNormal(polygon), normal);
    // Each edge line moves inwards by `offset`; a new vertex is the intersection of its two edges'
    // moved lines (a mitre), found in the polygon's plane.
    std::vector<glm::dvec3> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3& prev = polygon[(i + n - 1) % n];
        const glm::dvec3& cur = polygon[i];
        const glm::dvec3& next = polygon[(i + 1) % n];
        const glm::dvec3 d0 = glm::normalize(cur - prev);
        const glm::dvec3 d1 = glm::normalize(next - cur);
        const glm::dvec3 in0 = glm::cross(normal, d0);  // inward for a CCW polygon
        const glm::dvec3 in1 = glm::cross(normal, d1);
        const double s = glm::dot(glm::cross(d0, d1), normal);  // sin of the turn
        if (std::abs(s) < 1e-12) {
            out[i] = cur + offset * in1;  // collinear edges: move straight in
            continue;
        }
        // cur + offset*in0 + t*d0 = cur + offset*in1 + w*d1  →  t from the component along in1.
        const glm::dvec3 p0 = cur + offset * in0;
        const glm::dvec3 p1 = cur + offset * in1;
        const double t = glm::dot(p1 - p0, in1) / glm::dot(d0, in1);
        out[i] = p0 + t * d0;
    }
    const double area1 = glm::dot(newellNormal(out), normal);
    // An offset too large flips edges: they then point against the original ones.
    bool flipped = !(area1 > 1e-12 * std::max(1.0, area0));
    for (std::size_t i = 0; i < n && !flipped; ++i) {
        const glm::dvec3 e0 = polygon[(i + 1) % n] - polygon[i];
        const glm::dvec3 e1 = out[(i + 1) % n] - out[i];
        if (glm::dot(e0, e1) <= 0.0) flipped = true;
    }
    if (flipped) throw InvalidArgumentError("sculpt: offset " + std::to_string(offset) + " m collapses the face");
    return out;
}

std::vector<SculptBox> buildSculptBoxes(const PlacedElement& element, int elementIndex) {
    const CodedPlanarMesh& cpm = element.cpm;
    const lidar::WallFrame2D& frame = element.frame;
    checkFrame(frame, elementIndex);
    if (!(element.depthScale > 0.0) || !std::isfinite(element.depthScale))
        throw InvalidArgumentError(where(elementIndex, -1, -1) + ": the depth scale must be a positive number");
    if (!std::isfinite(element.position.x) || !std::isfinite(element.position.y))
        throw InvalidArgumentError(where(elementIndex, -1, -1) + ": the position is not finite");
    if (cpm.faces.empty()) throw InvalidArgumentError(where(elementIndex, -1, -1) + ": template '" + cpm.name + "' has no faces");
    for (const auto& q : cpm.vertices) {
        if (!std::isfinite(q.x) || !std::isfinite(q.y))
            throw InvalidArgumentError(where(elementIndex, -1, -1) + ": template '" + cpm.name + "' has a non-finite vertex");
        if (frame.width > 0.0 && frame.height > 0.0) {
            const double x = element.position.x + q.x, y = element.position.y + q.y;
            if (x < -kWallSlack || y < -kWallSlack || x > frame.width + kWallSlack || y > frame.height + kWallSlack)
                throw InvalidArgumentError(where(elementIndex, -1, -1) + ": template '" + cpm.name + "' lies off the wall (vertex at " +
                                           std::to_string(x) + ", " + std::to_string(y) + " m outside [0, " +
                                           std::to_string(frame.width) + "] x [0, " + std::to_string(frame.height) + "])");
        }
    }

    std::vector<SculptBox> boxes;
    const OpeningKind opening = openingKind(element);
    for (std::size_t fi = 0; fi < cpm.faces.size(); ++fi) {
        const CodedFace& face = cpm.faces[fi];
        const int f = static_cast<int>(fi);
        if (face.codes.empty()) continue;
        if (face.vertices.size() < 3) throw InvalidArgumentError(where(elementIndex, f, -1) + ": a face needs at least 3 vertices");
        std::vector<glm::dvec3> poly;
        poly.reserve(face.vertices.size());
        for (int vi : face.vertices) {
            if (vi < 0 || static_cast<std::size_t>(vi) >= cpm.vertices.size())
                throw InvalidArgumentError(where(elementIndex, f, -1) + ": vertex index " + std::to_string(vi) + " out of range");
            const Vec2& q = cpm.vertices[static_cast<std::size_t>(vi)];
            poly.push_back(frame.unproject(element.position.x + q.x, element.position.y + q.y));
        }
        // The template face is CCW in (x, y) = (u, v); u × v = normal, so it is CCW about +normal.
        if (!(glm::dot(newellNormal(poly), frame.normal) > 1e-12))
            throw InvalidArgumentError(where(elementIndex, f, -1) + ": the face has zero area or is clockwise");

        const SculptBox* prev = nullptr;
        for (std::size_t ci = 0; ci < face.codes.size(); ++ci) {
            const FaceCode& code = face.codes[ci];
            const int c = static_cast<int>(ci);
            const double depth = code.depth * element.depthScale;
            if (!(depth > 0.0) || !std::isfinite(depth))
                throw InvalidArgumentError(where(elementIndex, f, c) + ": the depth must be a positive number of metres (got " +
                                           std::to_string(depth) + ")");
            const glm::dvec3 dir = directionVector(code.direction, frame);
            SculptBox box;
            box.op = code.op;
            box.direction = code.direction;
            box.element = elementIndex;
            box.face = f;
            box.code = c;
            box.offset = code.offset;
            box.opening = opening;
            std::vector<glm::dvec3> start;
            if (!prev) {
                if (code.direction != SculptDirection::Into && code.direction != SculptDirection::OutOf)
                    throw InvalidArgumentError(where(elementIndex, f, c) + ": the first code of a face must go along '$' or '#'");
                start = poly;
            } else {
                const bool entering = code.op != prev->op;
                // `faces` must outlive `best`. faces[0], the start cap, is never a face of the model
                // (glued to the solid it grew from, or the opening of a cut), so not sculptable.
                const std::vector<PrismFace> faces = prismFaces(*prev);
                const auto pick = [&](bool enter) {
                    const PrismFace* best = nullptr;
                    for (std::size_t k = 1; k < faces.size(); ++k) {
                        const PrismFace& pf = faces[k];
                        const double cosine = glm::dot(pf.normal, dir);
                        const bool match = enter ? cosine < -kParallel : cosine > kParallel;
                        if (match && (!best || pf.area > best->area * (1.0 + 1e-12))) best = &pf;
                    }
                    return best;
                };
                const PrismFace* best = pick(entering);
                if (!best) best = pick(!entering);  // only one of the two exists: the paper takes it
                if (!best)
                    throw InvalidArgumentError(where(elementIndex, f, c) + ": the previous box has no sculptable face along '" +
                                               std::string(1, toSymbol(code.direction)) + "'");
                start = best->polygon;
            }
            // Orient the start polygon counter-clockwise about the extrusion direction.
            if (glm::dot(newellNormal(start), dir) < 0.0) std::reverse(start.begin(), start.end());
            try {
                box.base = shrinkPolygon(start, dir, code.offset);
            } catch (const InvalidArgumentError& e) {
                throw InvalidArgumentError(where(elementIndex, f, c) + ": " + e.what());
            }
            box.extrusion = dir * depth;
            boxes.push_back(std::move(box));
            prev = &boxes.back();
        }
    }
    return boxes;
}

std::vector<SculptBox> buildSculptBoxes(const std::vector<PlacedElement>& elements) {
    std::vector<SculptBox> all;
    for (std::size_t i = 0; i < elements.size(); ++i) {
        auto b = buildSculptBoxes(elements[i], static_cast<int>(i));
        all.insert(all.end(), std::make_move_iterator(b.begin()), std::make_move_iterator(b.end()));
    }
    return all;
}

Mesh boxMesh(const SculptBox& box, double margin) {
    Mesh m;
    const std::size_t n = box.base.size();
    const double depth = box.depth();
    const glm::dvec3 axis = depth > 0.0 ? box.extrusion / depth : glm::dvec3(0.0);
    const glm::dvec3 back = -axis * margin;
    m.vertices.reserve(2 * n);
    for (const auto& p : box.base) m.vertices.push_back(p + back);
    // The far cap computed exactly as prismFaces does, so that a later box starting on it (or
    // ending level with it) shares its coordinates bit for bit: no 1e-16 m steps and slivers.
    for (const auto& p : box.base) m.vertices.push_back(p + box.extrusion);
    std::vector<std::uint32_t> bottom, top;
    for (std::size_t i = 0; i < n; ++i) {
        bottom.push_back(static_cast<std::uint32_t>(n - 1 - i));
        top.push_back(static_cast<std::uint32_t>(n + i));
    }
    m.faces.push_back(std::move(bottom));
    m.faces.push_back(std::move(top));
    for (std::size_t i = 0; i < n; ++i) {
        const auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + 1) % n);
        m.faces.push_back({a, b, static_cast<std::uint32_t>(n + b), static_cast<std::uint32_t>(n + a)});
    }
    return m;
}

}  // namespace fenestra::sculpt
