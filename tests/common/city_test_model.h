#pragma once
// A small city model built in code (no shared data needed), shared by the io and algo tests:
// LoD3 box buildings whose front wall (y = 0, facing -y) has recessed openings, the way the
// sculpting booleans make them: the wall is cut into strips around each opening, four reveal
// faces (WallSurface) lead to a pane (Window/Door) `depth` metres behind the wall plane. The solid
// is closed, 2-manifold, outward-oriented and has no T-junctions (strip edges carry the
// openings' corner vertices), so it is an ISO 19107 solid as val3dity checks it.

#include "model/city_model.h"

#include <algorithm>
#include <map>
#include <tuple>

namespace fenestra::test {

struct TestOpening {
    double x0, x1, z0, z1;  // metres on the front wall; z0 > 0 (a door stands on a 0.15 m step)
    bool door = false;
};

class MeshBuilder {
public:
    explicit MeshBuilder(glm::dvec3 origin) { m_mesh.origin = origin; }
    /// Adds the polygon, reversed when its normal points against `outward`.
    void face(std::vector<glm::dvec3> pts, const glm::dvec3& outward, const std::string& label) {
        glm::dvec3 n(0.0);
        for (std::size_t i = 0; i < pts.size(); ++i) n += glm::cross(pts[i], pts[(i + 1) % pts.size()]);
        if (glm::dot(n, outward) < 0) std::reverse(pts.begin(), pts.end());
        std::vector<std::uint32_t> f;
        for (const auto& p : pts) f.push_back(vertex(p));
        m_mesh.faces.push_back(f);
        m_mesh.faceLabels.push_back(label);
    }
    Mesh take() { return std::move(m_mesh); }

private:
    std::uint32_t vertex(const glm::dvec3& p) {
        const auto key = std::make_tuple(std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6));
        const auto [it, fresh] = m_index.emplace(key, static_cast<std::uint32_t>(m_mesh.vertices.size()));
        if (fresh) m_mesh.vertices.push_back(p);
        return it->second;
    }
    Mesh m_mesh;
    std::map<std::tuple<long long, long long, long long>, std::uint32_t> m_index;
};

/// W x D x H box at `origin` (local coordinates from 0), openings on the front wall with
/// disjoint, separated x ranges. Labels: WallSurface, RoofSurface, GroundSurface, Window, Door.
inline Mesh lod3Box(glm::dvec3 origin, double W, double D, double H, std::vector<TestOpening> ops, double depth = 0.2) {
    std::sort(ops.begin(), ops.end(), [](const TestOpening& a, const TestOpening& b) { return a.x0 < b.x0; });
    MeshBuilder b(origin);
    using P = glm::dvec3;
    const P out(0, -1, 0);
    std::vector<double> xs = {0.0};
    for (const auto& o : ops) xs.push_back(o.x0), xs.push_back(o.x1);
    xs.push_back(W);
    // Front wall strips between openings, with the openings' corner heights on their side edges.
    double a = 0.0;
    const TestOpening* prev = nullptr;
    for (std::size_t i = 0; i <= ops.size(); ++i) {
        const double bx = i < ops.size() ? ops[i].x0 : W;
        std::vector<P> s = {P(a, 0, 0), P(bx, 0, 0)};
        if (i < ops.size()) s.push_back(P(bx, 0, ops[i].z0)), s.push_back(P(bx, 0, ops[i].z1));
        s.push_back(P(bx, 0, H));
        s.push_back(P(a, 0, H));
        if (prev) s.push_back(P(a, 0, prev->z1)), s.push_back(P(a, 0, prev->z0));
        b.face(s, out, "WallSurface");
        if (i < ops.size()) {
            const auto& o = ops[i];
            b.face({P(o.x0, 0, 0), P(o.x1, 0, 0), P(o.x1, 0, o.z0), P(o.x0, 0, o.z0)}, out, "WallSurface");
            b.face({P(o.x0, 0, o.z1), P(o.x1, 0, o.z1), P(o.x1, 0, H), P(o.x0, 0, H)}, out, "WallSurface");
            b.face({P(o.x0, 0, o.z0), P(o.x1, 0, o.z0), P(o.x1, depth, o.z0), P(o.x0, depth, o.z0)}, P(0, 0, 1), "WallSurface");
            b.face({P(o.x0, 0, o.z1), P(o.x1, 0, o.z1), P(o.x1, depth, o.z1), P(o.x0, depth, o.z1)}, P(0, 0, -1), "WallSurface");
            b.face({P(o.x0, 0, o.z0), P(o.x0, depth, o.z0), P(o.x0, depth, o.z1), P(o.x0, 0, o.z1)}, P(1, 0, 0), "WallSurface");
            b.face({P(o.x1, 0, o.z0), P(o.x1, depth, o.z0), P(o.x1, depth, o.z1), P(o.x1, 0, o.z1)}, P(-1, 0, 0), "WallSurface");
            b.face({P(o.x0, depth, o.z0), P(o.x1, depth, o.z0), P(o.x1, depth, o.z1), P(o.x0, depth, o.z1)}, out, o.door ? "Door" : "Window");
            a = o.x1;
            prev = &ops[i];
        }
    }
    std::vector<P> ground, roof;
    for (double x : xs) ground.push_back(P(x, 0, 0)), roof.push_back(P(x, 0, H));
    ground.push_back(P(W, D, 0)), ground.push_back(P(0, D, 0));
    roof.push_back(P(W, D, H)), roof.push_back(P(0, D, H));
    // Duplicate x breakpoints (none: openings are separated) would repeat a vertex.
    b.face(ground, P(0, 0, -1), "GroundSurface");
    b.face(roof, P(0, 0, 1), "RoofSurface");
    b.face({P(W, 0, 0), P(W, D, 0), P(W, D, H), P(W, 0, H)}, P(1, 0, 0), "WallSurface");
    b.face({P(0, 0, 0), P(0, D, 0), P(0, D, H), P(0, 0, H)}, P(-1, 0, 0), "WallSurface");
    b.face({P(0, D, 0), P(W, D, 0), P(W, D, H), P(0, D, H)}, P(0, 1, 0), "WallSurface");
    return b.take();
}

/// The LoD2 box of the same building (6 faces).
inline Mesh lod2Box(glm::dvec3 origin, double W, double D, double H) { return lod3Box(origin, W, D, H, {}); }

inline CityGeometry solidOf(Mesh m, const std::string& lod) {
    CityGeometry g;
    g.type = "Solid";
    g.lod = lod;
    g.mesh = std::move(m);
    assignSemanticSurfaces(g);
    return g;
}

/// Two buildings in EPSG:25832 (UTM, so the writers' transforms and global shift are exercised):
/// "DEBW_B1" (10 x 6 x 8 m, LoD2 solid + LoD3 solid with 2 windows and 1 door, a BuildingPart
/// "DEBW_B1_part" annex 4 x 3 x 3 m at LoD2) and "DEBW_B2" (LoD2 only, 30 m east), with typed
/// attributes of every JSON kind a writer has to keep.
inline CityModel smallCityModel() {
    const glm::dvec3 o1(690000.0, 5336000.0, 500.0), o2(690030.0, 5336000.0, 500.0), oPart(690010.0, 5336001.0, 500.0);
    CityModel m;
    m.crs = "EPSG:25832";
    m.metadata = {{"title", "Fenestra test block"}, {"identifier", "fenestra-test-1"}};
    CityObject b1;
    b1.id = "DEBW_B1";
    b1.type = "Building";
    b1.attributes = {{"measuredHeight", 8.0}, {"storeysAboveGround", 2}, {"roofType", "1000"}, {"name", "Haus <1> & Co"}, {"yearOfConstruction", 1987}};
    b1.children = {"DEBW_B1_part"};
    b1.geometries.push_back(solidOf(lod2Box(o1, 10, 6, 8), "2"));
    CityObject part;
    part.id = "DEBW_B1_part";
    part.type = "BuildingPart";
    part.parents = {"DEBW_B1"};
    part.attributes = {{"function", "garage"}};
    part.geometries.push_back(solidOf(lod2Box(oPart, 4, 3, 3), "2"));
    CityObject b2;
    b2.id = "DEBW_B2";
    b2.type = "Building";
    b2.attributes = {{"measuredHeight", 12.5}, {"ratio", 0.25}};
    b2.geometries.push_back(solidOf(lod2Box(o2, 8, 8, 12.5), "2"));
    m.objects = {b1, part, b2};
    setLod3Solid(m, "DEBW_B1",
                 lod3Box(o1, 10, 6, 8, {{1.0, 2.2, 3.0, 4.5, false}, {3.0, 4.2, 3.0, 4.5, false}, {6.0, 7.1, 0.15, 2.3, true}}));
    return m;
}

}  // namespace fenestra::test
