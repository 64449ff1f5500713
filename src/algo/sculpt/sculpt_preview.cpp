#include "algo/sculpt/sculpt_preview.h"

#include "algo/sculpt/polygon_triangulation.h"
#include "model/error.h"

#include <cmath>

namespace fenestra::sculpt {
namespace {

glm::dvec3 newellOf(const std::vector<glm::dvec3>& pts) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const glm::dvec3& a = pts[i];
        const glm::dvec3& b = pts[(i + 1) % pts.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

bool insidePolygon(const std::vector<glm::dvec2>& poly, const glm::dvec2& p) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const glm::dvec2 &a = poly[i], &b = poly[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

}  // namespace

SculptPreview::SculptPreview(Mesh coarse, std::vector<PlacedElement> elements) : m_elements(std::move(elements)) {
    if (coarse.faces.empty()) throw InvalidArgumentError("sculpt preview: the coarse mesh has no faces");
    for (const auto& f : coarse.faces)
        for (auto v : f)
            if (v >= coarse.vertices.size() || f.size() < 3) throw InvalidArgumentError("sculpt preview: the coarse mesh has an invalid face");
    std::vector<std::vector<SculptBox>> boxes(m_elements.size());
    for (std::size_t e = 0; e < m_elements.size(); ++e) boxes[e] = buildSculptBoxes(m_elements[e], static_cast<int>(e));

    // Coarse face planes, for finding the face each first-code box starts on.
    const std::size_t nf = coarse.faces.size();
    std::vector<glm::dvec3> normal(nf);
    std::vector<std::vector<glm::dvec2>> face2d(nf);
    for (std::size_t f = 0; f < nf; ++f) {
        std::vector<glm::dvec3> pts;
        for (auto v : coarse.faces[f]) pts.push_back(coarse.vertices[v]);
        const glm::dvec3 n = newellOf(pts);
        normal[f] = glm::length(n) > 0.0 ? glm::normalize(n) : glm::dvec3(0.0);
        if (glm::length(n) > 0.0) face2d[f] = projectToPlane(pts, normal[f]);
    }
    std::vector<std::vector<const SculptBox*>> holes(nf);
    int lastFace = -1;  // elements of one wall come in runs: try the previous face first
    for (const auto& list : boxes)
        for (const SculptBox& b : list) {
            if (b.code != 0) continue;
            glm::dvec3 c(0.0);
            for (const auto& p : b.base) c += p;
            c /= static_cast<double>(b.base.size());
            const glm::dvec3 bn = glm::normalize(newellOf(b.base));
            const auto fits = [&](std::size_t f) {
                if (std::abs(std::abs(glm::dot(normal[f], bn)) - 1.0) > 1e-6) return false;
                if (std::abs(glm::dot(normal[f], c - coarse.vertices[coarse.faces[f][0]])) > 1e-3) return false;
                return insidePolygon(face2d[f], projectToPlane({c}, normal[f])[0]);
            };
            int found = -1;
            if (lastFace >= 0 && fits(static_cast<std::size_t>(lastFace))) found = lastFace;
            for (std::size_t f = 0; f < nf && found < 0; ++f)
                if (fits(f)) found = static_cast<int>(f);
            if (found >= 0) holes[static_cast<std::size_t>(found)].push_back(&b);
            lastFace = found;
        }

    m_mesh.origin = coarse.origin;
    m_mesh.vertices = coarse.vertices;
    for (std::size_t f = 0; f < nf; ++f) {
        if (holes[f].empty()) {
            m_mesh.faces.push_back(coarse.faces[f]);
            continue;
        }
        std::vector<std::vector<glm::dvec2>> rings{face2d[f]};
        std::vector<std::uint32_t> ids(coarse.faces[f].begin(), coarse.faces[f].end());
        const auto firstNew = static_cast<std::uint32_t>(m_mesh.vertices.size());
        std::vector<glm::dvec3> added;
        for (const SculptBox* b : holes[f]) {
            rings.push_back(projectToPlane(b->base, normal[f]));
            for (const auto& p : b->base) {
                ids.push_back(firstNew + static_cast<std::uint32_t>(added.size()));
                added.push_back(p);
            }
        }
        std::vector<std::array<std::uint32_t, 3>> tris;
        if (!triangulatePolygon(rings, tris)) {
            m_mesh.faces.push_back(coarse.faces[f]);  // holes touch or overlap: keep the face whole
            continue;
        }
        m_mesh.vertices.insert(m_mesh.vertices.end(), added.begin(), added.end());
        for (const auto& t : tris) m_mesh.faces.push_back({ids[t[0]], ids[t[1]], ids[t[2]]});
    }

    // Box faces: their vertices are rewritten in place when a depth changes.
    m_firstVertex.resize(m_elements.size());
    m_vertexCount.resize(m_elements.size());
    for (std::size_t e = 0; e < m_elements.size(); ++e) {
        auto base = static_cast<std::uint32_t>(m_mesh.vertices.size());
        m_firstVertex[e] = base;
        for (const SculptBox& b : boxes[e]) {
            const auto n = static_cast<std::uint32_t>(b.base.size());
            const bool inward = b.op == SculptOp::Difference;
            std::vector<std::uint32_t> cap;
            for (std::uint32_t i = 0; i < n; ++i) cap.push_back(base + n + (inward ? n - 1 - i : i));
            m_mesh.faces.push_back(std::move(cap));
            for (std::uint32_t i = 0; i < n; ++i) {
                const std::uint32_t a = base + i, c = base + (i + 1) % n;
                if (inward) m_mesh.faces.push_back({a, a + n, c + n, c});
                else m_mesh.faces.push_back({a, c, c + n, a + n});
            }
            base += 2 * n;
        }
        m_vertexCount[e] = base - m_firstVertex[e];
        m_mesh.vertices.resize(base);
        writeBoxes(e, boxes[e]);
    }
}

void SculptPreview::writeBoxes(std::size_t element, const std::vector<SculptBox>& boxes) {
    std::uint32_t v = m_firstVertex[element];
    for (const SculptBox& b : boxes) {
        for (const auto& p : b.base) m_mesh.vertices[v++] = p;
        for (const auto& p : b.base) m_mesh.vertices[v++] = p + b.extrusion;
    }
}

void SculptPreview::setDepthScale(std::size_t element, double depthScale) {
    if (element >= m_elements.size())
        throw InvalidArgumentError("sculpt preview: element " + std::to_string(element) + " out of range (" + std::to_string(m_elements.size()) + " elements)");
    PlacedElement changed = m_elements[element];
    changed.depthScale = depthScale;
    const auto boxes = buildSculptBoxes(changed, static_cast<int>(element));
    std::uint32_t count = 0;
    for (const auto& b : boxes) count += static_cast<std::uint32_t>(2 * b.base.size());
    if (count != m_vertexCount[element])
        throw InvalidArgumentError("sculpt preview: element " + std::to_string(element) + " changed its box structure with the depth");
    m_elements[element].depthScale = depthScale;
    writeBoxes(element, boxes);
}

void SculptPreview::setDepthScale(double depthScale) {
    // Validate all first, so a failure leaves the preview unchanged.
    std::vector<std::vector<SculptBox>> all(m_elements.size());
    for (std::size_t e = 0; e < m_elements.size(); ++e) {
        PlacedElement changed = m_elements[e];
        changed.depthScale = depthScale;
        all[e] = buildSculptBoxes(changed, static_cast<int>(e));
        std::uint32_t count = 0;
        for (const auto& b : all[e]) count += static_cast<std::uint32_t>(2 * b.base.size());
        if (count != m_vertexCount[e])
            throw InvalidArgumentError("sculpt preview: element " + std::to_string(e) + " changed its box structure with the depth");
    }
    for (std::size_t e = 0; e < m_elements.size(); ++e) {
        m_elements[e].depthScale = depthScale;
        writeBoxes(e, all[e]);
    }
}

}  // namespace fenestra::sculpt
