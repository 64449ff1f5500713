#include "io/mesh_io.h"

#include "io/citygml_io.h"
#include "io/file_format.h"
#include "io/formats.h"
#include "io/io_detail.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <tiny_obj_loader.h>

#include <filesystem>

namespace fenestra {

Mesh readMesh(const std::string& path, MeshFileInfo* info) {
    const std::string ext = lowerExtension(path);
    MeshFileInfo fresh;
    Mesh mesh;
    if (ext == "obj")
        mesh = io_detail::readObjMesh(path, fresh);
    else if (ext == "off")
        mesh = io_detail::readOffMesh(path, fresh);
    else if (ext == "ply")
        mesh = io_detail::readPlyMesh(path, fresh);
    else if (ext == "gml" || ext == "xml")
        mesh = cityGmlModule(path).readMesh(path, fresh);  // libcitygml is loaded only now
    else if (ext == "json" || ext == "city.json")
        mesh = io_detail::readCityJsonMesh(path, fresh);
    else
        throw UnsupportedError(path, "unknown mesh extension '" + ext + "' (readable: .obj .off .ply .gml .xml .json .city.json)");
    if (info) *info = std::move(fresh);
    return mesh;
}

void writeMesh(const std::string& path, const Mesh& mesh) {
    const std::string ext = lowerExtension(path);
    if (ext == "obj")
        io_detail::writeObjMesh(path, mesh);
    else if (ext == "off")
        io_detail::writeOffMesh(path, mesh);
    else if (ext == "ply")
        io_detail::writePlyMesh(path, mesh);
    else
        throw UnsupportedError(path, "cannot write meshes as '" + ext + "' (writable: .obj .off .ply)");
}

namespace io_detail {

void applyMeshOrigin(Mesh& mesh) {
    if (mesh.vertices.empty()) return;
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    for (const auto& v : mesh.vertices) lo = glm::min(lo, v);
    const glm::dvec3 world0 = mesh.origin;
    const glm::dvec3 o = chooseOrigin(lo + world0);
    if (o == world0) return;
    const glm::dvec3 d = world0 - o;
    for (auto& v : mesh.vertices) v += d;
    mesh.origin = o;
}

namespace {

/// tinyobjloader reads "v a b c" as zeros and reports bad indices without a line, so vertex and face
/// lines are checked here first, with line numbers. Also gives IoError for a missing file.
void validateObj(const std::string& path) {
    const MappedFile file(path);
    const char* p = file.data();
    const char* end = p + file.size();
    std::size_t line = 0, vertices = 0;
    while (p < end) {
        const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        if (!e) e = end;
        ++line;
        const char* q = p;
        p = e < end ? e + 1 : end;
        while (q < e && (*q == ' ' || *q == '\t')) ++q;
        if (e - q < 2 || !(q[1] == ' ' || q[1] == '\t') || (q[0] != 'v' && q[0] != 'f')) continue;
        const bool isVertex = q[0] == 'v';
        q += 2;
        std::size_t tokens = 0;
        while (true) {
            while (q < e && (*q == ' ' || *q == '\t' || *q == '\r')) ++q;
            if (q >= e) break;
            const char* t = q;
            while (q < e && *q != ' ' && *q != '\t' && *q != '\r') ++q;
            const std::string_view tok(t, static_cast<std::size_t>(q - t));
            if (tok[0] == '#') break;
            ++tokens;
            if (isVertex) {
                double v;
                if (tokens <= 3 && parseDouble(t, q, v) != q)
                    throw ParseError(path, lineWhere(line), quoteToken(tok) + " is not a number (in a vertex)");
            } else {
                long long idx = 0;
                const auto r = std::from_chars(t, q, idx);
                if (r.ec != std::errc() || (r.ptr != q && *r.ptr != '/') || idx == 0)
                    throw ParseError(path, lineWhere(line), quoteToken(tok) + " is not a vertex reference (in a face)");
                const long long resolved = idx > 0 ? idx : static_cast<long long>(vertices) + idx + 1;
                if (resolved < 1 || resolved > static_cast<long long>(vertices))
                    throw ParseError(path, lineWhere(line), "face refers to vertex " + std::to_string(idx) + ", but only " +
                                                                std::to_string(vertices) + " vertices are defined before it");
            }
        }
        if (isVertex) {
            if (tokens < 3) throw ParseError(path, lineWhere(line), "a vertex needs 3 coordinates, found " + std::to_string(tokens));
            ++vertices;
        }
    }
}

}  // namespace

Mesh readObjMesh(const std::string& path, MeshFileInfo& info) {
    validateObj(path);
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;
    config.vertex_color = false;
    config.mtl_search_path = std::filesystem::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        std::string err = reader.Error();
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        for (char& c : err)
            if (c == '\n') c = ';';
        throw ParseError(path, "", "OBJ: " + (err.empty() ? std::string("cannot parse") : err));
    }
    const auto& attrib = reader.GetAttrib();
    Mesh mesh;
    const std::size_t nv = attrib.vertices.size() / 3;
    mesh.vertices.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
        mesh.vertices[i] = glm::dvec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
        if (!isFinite(mesh.vertices[i])) throw ParseError(path, "", "vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
    }
    bool anyName = false;
    for (const auto& s : reader.GetShapes()) anyName |= !s.name.empty();
    std::size_t dropped = 0;
    for (const auto& s : reader.GetShapes()) {
        std::size_t k = 0;
        for (const auto fv : s.mesh.num_face_vertices) {
            std::vector<std::uint32_t> f;
            for (std::size_t j = 0; j < fv; ++j) {
                const int vi = s.mesh.indices[k + j].vertex_index;
                if (vi < 0 || static_cast<std::size_t>(vi) >= nv)
                    throw ParseError(path, "", "a face of '" + s.name + "' refers to vertex " + std::to_string(vi + 1) +
                                                   ", but there are only " + std::to_string(nv) + " vertices");
                f.push_back(static_cast<std::uint32_t>(vi));
            }
            k += fv;
            if (f.size() < 3) {
                ++dropped;
                continue;
            }
            mesh.faces.push_back(std::move(f));
            if (anyName) mesh.faceLabels.push_back(s.name);
        }
    }
    if (dropped) info.notes.push_back(std::to_string(dropped) + " faces with fewer than 3 vertices dropped");
    info.format = "OBJ";
    applyMeshOrigin(mesh);
    return mesh;
}

namespace {

/// Whitespace tokens of a text file with their line numbers, skipping '#' comments (OFF).
class TokenReader {
public:
    TokenReader(const std::string& path, std::string_view data) : m_path(path), m_data(data) {}
    bool next(std::string_view& tok) {
        while (m_pos < m_data.size()) {
            const char c = m_data[m_pos];
            if (c == '\n') {
                ++m_line;
                ++m_pos;
            } else if (c == ' ' || c == '\t' || c == '\r') {
                ++m_pos;
            } else if (c == '#') {
                while (m_pos < m_data.size() && m_data[m_pos] != '\n') ++m_pos;
            } else {
                break;
            }
        }
        if (m_pos >= m_data.size()) return false;
        m_tokenLine = m_line;
        const std::size_t s = m_pos;
        while (m_pos < m_data.size() && !std::isspace(static_cast<unsigned char>(m_data[m_pos])) && m_data[m_pos] != '#') ++m_pos;
        tok = m_data.substr(s, m_pos - s);
        return true;
    }
    double number(const std::string& what) {
        std::string_view t;
        if (!next(t)) throw ParseError(m_path, lineWhere(m_tokenLine), "file ends inside " + what);  // last line with content
        double v;
        if (parseDouble(t.data(), t.data() + t.size(), v) != t.data() + t.size())
            throw ParseError(m_path, lineWhere(m_line), quoteToken(t) + " is not a number (in " + what + ")");
        return v;
    }
    std::size_t count(const std::string& what) {
        const double v = number(what);
        if (!(v >= 0) || v != std::floor(v) || v > 4e9) throw ParseError(m_path, lineWhere(m_line), what + " must be a non-negative integer");
        return static_cast<std::size_t>(v);
    }
    /// Skips the rest of the current line (per-face colours in OFF).
    void skipLine() {
        while (m_pos < m_data.size() && m_data[m_pos] != '\n') ++m_pos;
    }
    std::size_t line() const { return m_line; }

private:
    const std::string& m_path;
    std::string_view m_data;
    std::size_t m_pos = 0;
    std::size_t m_line = 1;
    std::size_t m_tokenLine = 1;
};

}  // namespace

Mesh readOffMesh(const std::string& path, MeshFileInfo& info) {
    const MappedFile file(path);
    TokenReader t(path, file.view());
    std::string_view tok;
    if (!t.next(tok) || !(tok == "OFF" || tok == "COFF" || tok == "NOFF" || tok == "CNOFF"))
        throw ParseError(path, "line 1", "not an OFF file (it must start with OFF)");
    const bool vertexColors = tok.front() == 'C';
    const bool vertexNormals = tok.find('N') != std::string_view::npos;
    const std::size_t nv = t.count("the vertex count"), nf = t.count("the face count");
    t.count("the edge count");
    Mesh mesh;
    mesh.vertices.reserve(std::min(nv, file.size()));
    for (std::size_t i = 0; i < nv; ++i) {
        const std::string what = "vertex " + std::to_string(i) + " of " + std::to_string(nv);
        glm::dvec3 v;
        for (int k = 0; k < 3; ++k) v[k] = t.number(what);
        if (!isFinite(v)) throw ParseError(path, lineWhere(t.line()), what + " has a non-finite coordinate");
        if (vertexNormals)
            for (int k = 0; k < 3; ++k) t.number(what);
        if (vertexColors) t.skipLine();
        mesh.vertices.push_back(v);
    }
    mesh.faces.reserve(std::min(nf, file.size()));
    for (std::size_t i = 0; i < nf; ++i) {
        const std::string what = "face " + std::to_string(i) + " of " + std::to_string(nf);
        const std::size_t n = t.count(what);
        if (n < 3) throw ParseError(path, lineWhere(t.line()), what + " has fewer than 3 vertices");
        // Each index takes at least two bytes of the file: a count beyond that is corrupt, and
        // must not size an allocation (fuzz_off found a 1.3 GB one).
        if (n > file.size() / 2)
            throw ParseError(path, lineWhere(t.line()), what + " claims " + std::to_string(n) + " vertices, more than the file holds");
        std::vector<std::uint32_t> f(n);
        for (auto& idx : f) {
            const std::size_t v = t.count(what);
            if (v >= nv)
                throw ParseError(path, lineWhere(t.line()), what + " refers to vertex " + std::to_string(v) + ", but there are only " +
                                                                std::to_string(nv) + " vertices");
            idx = static_cast<std::uint32_t>(v);
        }
        t.skipLine();  // optional face colour
        mesh.faces.push_back(std::move(f));
    }
    info.format = "OFF";
    applyMeshOrigin(mesh);
    return mesh;
}

namespace {

void appendDouble(std::string& out, double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

}  // namespace

void writeObjMesh(const std::string& path, const Mesh& mesh) {
    std::string out = "# written by Fenestra\n";
    out.reserve(mesh.vertices.size() * 40 + mesh.faces.size() * 24);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const glm::dvec3 w = mesh.world(static_cast<std::uint32_t>(i));
        out += "v ";
        appendDouble(out, w.x);
        out += ' ';
        appendDouble(out, w.y);
        out += ' ';
        appendDouble(out, w.z);
        out += '\n';
    }
    const bool labels = mesh.faceLabels.size() == mesh.faces.size() && !mesh.faces.empty();
    std::string current;
    bool first = true;
    for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
        if (labels && (first || mesh.faceLabels[i] != current)) {
            current = mesh.faceLabels[i];
            std::string g = current.empty() ? std::string("unlabelled") : current;
            for (char& c : g)
                if (c == ' ' || c == '\t') c = '_';
            out += "g " + g + "\n";
            first = false;
        }
        out += 'f';
        for (auto v : mesh.faces[i]) {
            out += ' ';
            out += std::to_string(v + 1);
        }
        out += '\n';
    }
    writeFileAtomically(path, out);
}

void writeOffMesh(const std::string& path, const Mesh& mesh) {
    std::string out = "OFF\n# written by Fenestra\n";
    out += std::to_string(mesh.vertices.size()) + " " + std::to_string(mesh.faces.size()) + " 0\n";
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const glm::dvec3 w = mesh.world(static_cast<std::uint32_t>(i));
        appendDouble(out, w.x);
        out += ' ';
        appendDouble(out, w.y);
        out += ' ';
        appendDouble(out, w.z);
        out += '\n';
    }
    for (const auto& f : mesh.faces) {
        out += std::to_string(f.size());
        for (auto v : f) {
            out += ' ';
            out += std::to_string(v);
        }
        out += '\n';
    }
    writeFileAtomically(path, out);
}

}  // namespace io_detail
}  // namespace fenestra
