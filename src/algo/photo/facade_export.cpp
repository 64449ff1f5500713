#include "algo/photo/facade_export.h"

#include "io/image_io.h"
#include "io/textured_glb.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace fenestra {
namespace {

struct Leaf {
    Rect r;
    double depth;
};

// Maps façade units (x right, y down, depth) to the 3-D frame documented in the header.
struct Frame {
    const Facade& f;
    glm::dvec3 operator()(double x, double y, double depth) const {
        const double m = f.metresPerUnit;
        if (f.wallFrame) {
            const WallFrame& w = *f.wallFrame;
            return w.origin + (x * m) * w.u + (w.heightMetres - y * m) * w.v + (depth * m) * w.normal;
        }
        return {x * m, (f.imageHeight - y) * m, depth * m};
    }
};

class ObjWriter {
public:
    explicit ObjWriter(std::ostringstream& out) : m_out(out) { m_out << std::setprecision(9); }

    // A quad with corners given counter-clockwise as seen from the side it faces.
    void quad(const glm::dvec3 (&p)[4], const double (&uv)[4][2]) {
        for (int i = 0; i < 4; ++i) m_out << "v " << p[i].x << ' ' << p[i].y << ' ' << p[i].z << '\n';
        for (int i = 0; i < 4; ++i) m_out << "vt " << uv[i][0] << ' ' << uv[i][1] << '\n';
        m_out << "f";
        for (int i = 0; i < 4; ++i) m_out << ' ' << m_vertices + i + 1 << '/' << m_vertices + i + 1;
        m_out << '\n';
        m_vertices += 4;
        ++m_faces;
    }
    std::size_t vertices() const { return static_cast<std::size_t>(m_vertices); }
    std::size_t faces() const { return m_faces; }

private:
    std::ostringstream& m_out;
    long m_vertices = 0;
    std::size_t m_faces = 0;
};

// Parts of the segment [a0, a1) along one side of a leaf where the neighbour across that side
// is lower than the leaf (so a wall is visible), with the neighbour's depth.
struct WallPiece {
    double a0, a1, lowDepth;
};

std::vector<WallPiece> exposedPieces(const std::vector<Leaf>& leaves, std::size_t self, int side, double base) {
    // side: 0 left (x = r.x), 1 right, 2 top (y = r.y), 3 bottom.
    const Leaf& L = leaves[self];
    const bool vertical = side < 2;
    const double line = side == 0 ? L.r.x : side == 1 ? L.r.right() : side == 2 ? L.r.y : L.r.bottom();
    const double a0 = vertical ? L.r.y : L.r.x;
    const double a1 = vertical ? L.r.bottom() : L.r.right();
    const double eps = 1e-6 * std::max({1.0, std::abs(line), a1});
    // Neighbours touching this side, as intervals along it.
    std::vector<WallPiece> covered;
    for (std::size_t j = 0; j < leaves.size(); ++j) {
        if (j == self) continue;
        const Rect& o = leaves[j].r;
        const double otherLine = side == 0 ? o.right() : side == 1 ? o.x : side == 2 ? o.bottom() : o.y;
        if (std::abs(otherLine - line) > eps) continue;
        const double b0 = std::max(a0, vertical ? o.y : o.x);
        const double b1 = std::min(a1, vertical ? o.bottom() : o.right());
        if (b1 - b0 > eps) covered.push_back({b0, b1, leaves[j].depth});
    }
    std::sort(covered.begin(), covered.end(), [](const WallPiece& p, const WallPiece& q) { return p.a0 < q.a0; });
    // Gaps (the façade border) drop to the base depth.
    std::vector<WallPiece> all;
    double cursor = a0;
    for (const WallPiece& c : covered) {
        if (c.a0 - cursor > eps) all.push_back({cursor, c.a0, base});
        all.push_back(c);
        cursor = std::max(cursor, c.a1);
    }
    if (a1 - cursor > eps) all.push_back({cursor, a1, base});
    std::vector<WallPiece> out;
    for (const WallPiece& p : all)
        if (p.lowDepth < L.depth - 1e-12) out.push_back(p);
    return out;
}

std::string mtlName(std::size_t facade) { return "facade" + std::to_string(facade); }

}  // namespace

std::vector<TexturedQuad> extrudeFacade(const Document& doc, std::size_t fi, std::size_t* leafCount) {
    if (fi >= doc.facades().size()) throw InvalidArgumentError("no façade " + std::to_string(fi) + " to extrude");
    const Facade& f = doc.facades()[fi];
    const Frame frame{f};
    std::vector<Leaf> leaves;
    double base = 0.0;
    for (NodeId id : doc.tree().leaves(f.root)) {
        leaves.push_back({doc.tree().shape(id).rect, doc.tree().effectiveDepth(id)});
        base = std::min(base, leaves.back().depth);
    }
    if (leafCount) *leafCount = leaves.size();
    std::vector<TexturedQuad> quads;
    auto emit = [&](const glm::dvec3 (&p)[4], const double (&t)[4][2]) {
        TexturedQuad q;
        for (int i = 0; i < 4; ++i) {
            q.p[i] = p[i];
            q.uv[i][0] = t[i][0];
            q.uv[i][1] = t[i][1];
        }
        quads.push_back(q);
    };
    const double W = f.imageWidth;
    const double H = f.imageHeight;
    auto uv = [&](double x, double y) { return std::array<double, 2>{x / W, 1.0 - y / H}; };
    for (std::size_t i = 0; i < leaves.size(); ++i) {
        const Rect& r = leaves[i].r;
        const double d = leaves[i].depth;
        // Front face: corners bottom-left, bottom-right, top-right, top-left (counter-clockwise from +z).
        const glm::dvec3 p[4] = {frame(r.x, r.bottom(), d), frame(r.right(), r.bottom(), d), frame(r.right(), r.y, d), frame(r.x, r.y, d)};
        const auto t0 = uv(r.x, r.bottom()), t1 = uv(r.right(), r.bottom()), t2 = uv(r.right(), r.y), t3 = uv(r.x, r.y);
        const double t[4][2] = {{t0[0], t0[1]}, {t1[0], t1[1]}, {t2[0], t2[1]}, {t3[0], t3[1]}};
        emit(p, t);
        // Side walls wherever the neighbour (or the border) is lower, facing outwards.
        for (int side = 0; side < 4; ++side) {
            for (const WallPiece& piece : exposedPieces(leaves, i, side, base)) {
                glm::dvec3 q[4];
                std::array<double, 2> e0, e1;
                if (side < 2) {
                    const double x = side == 0 ? r.x : r.right();
                    // Along y: piece.a0 (upper) .. piece.a1 (lower) in image rows.
                    const double yTop = piece.a0, yBot = piece.a1;
                    if (side == 0) {  // faces -x
                        q[0] = frame(x, yBot, piece.lowDepth); q[1] = frame(x, yBot, d); q[2] = frame(x, yTop, d); q[3] = frame(x, yTop, piece.lowDepth);
                    } else {          // faces +x
                        q[0] = frame(x, yBot, d); q[1] = frame(x, yBot, piece.lowDepth); q[2] = frame(x, yTop, piece.lowDepth); q[3] = frame(x, yTop, d);
                    }
                    e0 = uv(x, yBot);
                    e1 = uv(x, yTop);
                } else {
                    const double y = side == 2 ? r.y : r.bottom();
                    const double xl = piece.a0, xr = piece.a1;
                    if (side == 2) {  // top, faces +y
                        q[0] = frame(xl, y, d); q[1] = frame(xr, y, d); q[2] = frame(xr, y, piece.lowDepth); q[3] = frame(xl, y, piece.lowDepth);
                    } else {          // bottom, faces -y
                        q[0] = frame(xl, y, piece.lowDepth); q[1] = frame(xr, y, piece.lowDepth); q[2] = frame(xr, y, d); q[3] = frame(xl, y, d);
                    }
                    e0 = uv(xl, y);
                    e1 = uv(xr, y);
                }
                // Walls take the texture of the edge they stand on (stretched across the depth).
                const double tw[4][2] = {{e0[0], e0[1]}, {e1[0], e1[1]}, {e1[0], e1[1]}, {e0[0], e0[1]}};
                emit(q, tw);
            }
        }
    }
    return quads;
}

ObjExportStats exportObj(const Document& doc, const std::string& objPath) {
    if (doc.facades().empty()) throw InvalidStateError("nothing to export: the document has no façade");
    namespace fs = std::filesystem;
    const fs::path obj(objPath);
    const fs::path mtl = fs::path(objPath).replace_extension(".mtl");
    std::ostringstream o;
    std::ostringstream m;
    o << "# Fenestra 2.5-D façade export: metres, y up, z towards the viewer\n";
    o << "mtllib " << mtl.filename().string() << '\n';
    ObjWriter w(o);
    ObjExportStats stats;
    for (std::size_t fi = 0; fi < doc.facades().size(); ++fi) {
        const Facade& f = doc.facades()[fi];
        std::size_t leafCount = 0;
        const std::vector<TexturedQuad> quads = extrudeFacade(doc, fi, &leafCount);
        stats.leaves += leafCount;
        m << "newmtl " << mtlName(fi) << "\nKd 1 1 1\nKa 0 0 0\nillum 1\n";
        if (!f.imagePath.empty()) {
            std::error_code ec;
            const fs::path rel = fs::proximate(f.imagePath, fs::absolute(obj).parent_path(), ec);
            m << "map_Kd " << (ec ? f.imagePath : rel.generic_string()) << '\n';
        }
        o << "o " << (f.name.empty() ? mtlName(fi) : f.name) << "\nusemtl " << mtlName(fi) << '\n';
        for (const TexturedQuad& q : quads) w.quad(q.p, q.uv);
    }
    stats.faces = w.faces();
    stats.vertices = w.vertices();
    writeFileAtomically(mtl.string(), m.str());
    writeFileAtomically(obj.string(), o.str());
    return stats;
}

ObjExportStats exportGlb(const Document& doc, const std::string& glbPath) {
    if (doc.facades().empty()) throw InvalidStateError("nothing to export: the document has no façade");
    std::vector<TexturedGlbMesh> meshes;
    std::vector<bool> zUp;
    ObjExportStats stats;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (std::size_t fi = 0; fi < doc.facades().size(); ++fi) {
        const Facade& f = doc.facades()[fi];
        std::size_t leafCount = 0;
        const std::vector<TexturedQuad> quads = extrudeFacade(doc, fi, &leafCount);
        stats.leaves += leafCount;
        stats.faces += quads.size();
        TexturedGlbMesh m;
        m.name = f.name.empty() ? mtlName(fi) : f.name;
        m.extras = {{"facade", fi}, {"leaves", leafCount}};
        for (const TexturedQuad& q : quads) {
            const auto base = static_cast<std::uint32_t>(m.positions.size());
            for (int i = 0; i < 4; ++i) {
                m.positions.push_back(q.p[i]);
                m.texcoords.emplace_back(q.uv[i][0], 1.0 - q.uv[i][1]);  // OBJ's v up → glTF's v down
                if (f.wallFrame) lo = glm::min(lo, q.p[i]), hi = glm::max(hi, q.p[i]);
            }
            m.triangles.insert(m.triangles.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
        if (!f.imagePath.empty()) m.texture = loadImage(f.imagePath);
        meshes.push_back(std::move(m));
        zUp.push_back(f.wallFrame.has_value());
    }
    // LiDAR walls are in scan coordinates (z up, maybe far from 0): y up about a whole-metre centre.
    const glm::dvec3 offset = lo.x <= hi.x ? glm::round(0.5 * (lo + hi)) : glm::dvec3(0.0);
    for (std::size_t i = 0; i < meshes.size(); ++i)
        if (zUp[i])
            for (glm::dvec3& p : meshes[i].positions) {
                const glm::dvec3 l = p - offset;
                p = {l.x, l.z, -l.y};
            }
    for (const auto& m : meshes) stats.vertices += m.positions.size();
    writeTexturedGlb(meshes, glbPath, {{"fenestra_origin", {offset.x, offset.y, offset.z}}});
    return stats;
}

ObjExportStats exportFacadeModel(const Document& doc, const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".obj") return exportObj(doc, path);
    if (ext == ".glb") return exportGlb(doc, path);
    throw UnsupportedError(path, "cannot export the 2.5-D model as '" + ext + "' (writable: .obj with its .mtl, .glb)");
}

void exportLabelMap(const Document& doc, int facadeIndex, const std::string& pngPath) {
    if (facadeIndex < 0 || facadeIndex >= static_cast<int>(doc.facades().size()))
        throw InvalidArgumentError("no façade " + std::to_string(facadeIndex) + " to export labels of");
    const Facade& f = doc.facades()[static_cast<std::size_t>(facadeIndex)];
    ImageGray8 labels(f.imageWidth, f.imageHeight);
    for (NodeId id : doc.tree().leaves(f.root)) {
        const Rect& r = doc.tree().shape(id).rect;
        // Pixel (px, py) belongs to the leaf containing its centre (px + 0.5, py + 0.5).
        const int x0 = std::max(0, static_cast<int>(std::ceil(r.x - 0.5)));
        const int x1 = std::min(f.imageWidth, static_cast<int>(std::ceil(r.right() - 0.5)));
        const int y0 = std::max(0, static_cast<int>(std::ceil(r.y - 0.5)));
        const int y1 = std::min(f.imageHeight, static_cast<int>(std::ceil(r.bottom() - 0.5)));
        const auto value = static_cast<std::uint8_t>(labelIndex(doc.tree().effectiveSemantic(id)));
        for (int y = y0; y < y1; ++y) std::fill_n(labels.data.begin() + static_cast<long>(y) * f.imageWidth + x0, std::max(0, x1 - x0), value);
    }
    saveImage(pngPath, labels);
}

}  // namespace fenestra
