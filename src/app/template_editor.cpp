#include "app/template_editor.h"

#include "model/error.h"

#include <cmath>
#include <numbers>
#include <regex>

namespace fenestra {
namespace {

bool finite(double v) { return std::isfinite(v); }

}  // namespace

int errorColumn(const std::string& message) {
    static const std::regex re("column ([0-9]+)");
    std::smatch m;
    if (std::regex_search(message, m, re)) return std::stoi(m[1].str());
    return 0;
}

TemplateDraft::TemplateDraft(const CodedPlanarMesh& mesh, std::string libraryName) : m_mesh(mesh), m_libraryName(std::move(libraryName)) {
    for (const CodedFace& f : m_mesh.faces) {
        m_codeText.push_back(formatFaceCodes(f.codes));
        m_status.push_back({});
    }
}

FaceCodeStatus TemplateDraft::parse(std::size_t face) {
    FaceCodeStatus st;
    try {
        m_mesh.faces.at(face).codes = parseFaceCodes(m_codeText.at(face), "codes");
    } catch (const Error& e) {
        st.ok = false;
        st.message = e.what();
        st.column = errorColumn(st.message);
    }
    m_status.at(face) = st;
    return st;
}

FaceCodeStatus TemplateDraft::setCodeText(std::size_t face, const std::string& text) {
    m_codeText.at(face) = text;
    return parse(face);
}

void TemplateDraft::setVertex(std::size_t i, Vec2 p) {
    if (i >= m_mesh.vertices.size()) throw InvalidArgumentError("template editor: no vertex " + std::to_string(i));
    if (!finite(p.x) || !finite(p.y)) throw InvalidArgumentError("template editor: vertex " + std::to_string(i) + " must be finite");
    m_mesh.vertices[i] = p;
}

void TemplateDraft::addRectangle(double x, double y, double w, double h, const std::string& codes) {
    if (!finite(x) || !finite(y) || !finite(w) || !finite(h) || !(w > 0) || !(h > 0))
        throw InvalidArgumentError("template editor: a rectangle needs a finite position and a positive width and height");
    const int base = static_cast<int>(m_mesh.vertices.size());
    m_mesh.vertices.insert(m_mesh.vertices.end(), {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}});
    m_mesh.faces.push_back({{base, base + 1, base + 2, base + 3}, {}});
    m_codeText.push_back(codes);
    m_status.push_back({});
    parse(m_mesh.faces.size() - 1);
}

void TemplateDraft::addArch(double x, double y, double w, double h, int segments, const std::string& codes) {
    if (!finite(x) || !finite(y) || !finite(w) || !finite(h) || !(w > 0) || !(h > 0))
        throw InvalidArgumentError("template editor: an arch needs a finite position and a positive width and height");
    if (segments < 2 || segments > 256) throw InvalidArgumentError("template editor: an arch needs 2 to 256 segments on its half circle");
    const int base = static_cast<int>(m_mesh.vertices.size());
    const double r = w / 2, cx = x + r, cy = y + h;
    // Counter-clockwise: bottom edge left to right, up the right side, over the arc from angle 0
    // to π (the arc's first point is the top-right corner, its last the top-left), down the left.
    m_mesh.vertices.push_back({x, y});
    m_mesh.vertices.push_back({x + w, y});
    for (int i = 0; i <= segments; ++i) {
        const double a = std::numbers::pi * double(i) / double(segments);
        Vec2 p{cx + r * std::cos(a), cy + r * std::sin(a)};
        if (i == 0) p = {x + w, cy};  // exact corners: no 1e-16 drift from cos/sin
        if (i == segments) p = {x, cy};
        m_mesh.vertices.push_back(p);
    }
    CodedFace f;
    for (int i = base; i < static_cast<int>(m_mesh.vertices.size()); ++i) f.vertices.push_back(i);
    m_mesh.faces.push_back(f);
    m_codeText.push_back(codes);
    m_status.push_back({});
    parse(m_mesh.faces.size() - 1);
}

void TemplateDraft::removeFace(std::size_t i) {
    if (i >= m_mesh.faces.size()) throw InvalidArgumentError("template editor: no face " + std::to_string(i));
    m_mesh.faces.erase(m_mesh.faces.begin() + static_cast<std::ptrdiff_t>(i));
    m_codeText.erase(m_codeText.begin() + static_cast<std::ptrdiff_t>(i));
    m_status.erase(m_status.begin() + static_cast<std::ptrdiff_t>(i));
    // Compact the vertex list: keep the used ones in their order.
    std::vector<int> remap(m_mesh.vertices.size(), -1);
    for (const CodedFace& f : m_mesh.faces)
        for (int v : f.vertices)
            if (v >= 0 && v < static_cast<int>(remap.size())) remap[static_cast<std::size_t>(v)] = 0;
    std::vector<Vec2> kept;
    for (std::size_t v = 0; v < remap.size(); ++v)
        if (remap[v] == 0) {
            remap[v] = static_cast<int>(kept.size());
            kept.push_back(m_mesh.vertices[v]);
        }
    for (CodedFace& f : m_mesh.faces)
        for (int& v : f.vertices)
            if (v >= 0 && v < static_cast<int>(remap.size())) v = remap[static_cast<std::size_t>(v)];
    m_mesh.vertices = std::move(kept);
}

void TemplateDraft::scaleTo(double width, double height) {
    if (!finite(width) || !finite(height) || !(width > 0) || !(height > 0))
        throw InvalidArgumentError("template editor: width and height must be positive");
    const CodedPlanarMesh::Bounds b = m_mesh.bounds();
    if (!(b.width() > 0) || !(b.height() > 0)) throw InvalidArgumentError("template editor: the template has no area to scale");
    const double sx = width / b.width(), sy = height / b.height();
    for (Vec2& p : m_mesh.vertices) p = {(p.x - b.x0) * sx, (p.y - b.y0) * sy};
}

std::optional<std::string> TemplateDraft::problem() const {
    for (std::size_t i = 0; i < m_status.size(); ++i)
        if (!m_status[i].ok) return "face " + std::to_string(i) + ": " + m_status[i].message;
    try {
        validate(m_mesh, m_mesh.name.empty() ? "template" : m_mesh.name);
    } catch (const Error& e) {
        return std::string(e.what());
    }
    return std::nullopt;
}

CodedPlanarMesh TemplateDraft::result(const std::string& name) const {
    if (auto p = problem()) throw InvalidArgumentError(*p);
    CodedPlanarMesh m = m_mesh;
    if (!name.empty()) m.name = name;
    return m;
}

}  // namespace fenestra
