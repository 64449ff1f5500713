// CityGML (libcitygml) and CityJSON: semantic labels, LoD choice, holes as keyhole faces, the real
// TUM LoD2 model when ../shared/data is present, and malformed files.

#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io_test_util.h"

#include <map>

using namespace fenestra;
using namespace fenestra::test;

namespace {

std::map<std::string, int> labelCounts(const Mesh& m) {
    std::map<std::string, int> c;
    for (const auto& l : m.faceLabels) ++c[l];
    return c;
}

double faceArea(const Mesh& m, std::size_t f) {
    glm::dvec3 n(0.0);
    const auto& idx = m.faces[f];
    for (std::size_t i = 0; i < idx.size(); ++i) n += glm::cross(m.vertices[idx[i]], m.vertices[idx[(i + 1) % idx.size()]]);
    return glm::length(n) / 2;
}

std::string ring(const std::vector<glm::dvec3>& pts) {
    std::string s = "<gml:LinearRing><gml:posList>";
    for (std::size_t i = 0; i <= pts.size(); ++i) {
        const auto& p = pts[i % pts.size()];
        s += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + " ";
    }
    return s + "</gml:posList></gml:LinearRing>";
}

std::string surface(const char* type, const std::vector<glm::dvec3>& outer, const std::vector<glm::dvec3>& hole = {}) {
    std::string s = std::string("<bldg:boundedBy><bldg:") + type + "><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember><gml:Polygon>"
                    "<gml:exterior>" + ring(outer) + "</gml:exterior>";
    if (!hole.empty()) s += "<gml:interior>" + ring(hole) + "</gml:interior>";
    return s + "</gml:Polygon></gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:" + type + "></bldg:boundedBy>";
}

/// A 10 x 6 x 8 m box at UTM-like coordinates with a 2 x 2 m courtyard hole in the roof.
std::string boxGml() {
    const double X = 690000, Y = 5336000, Z = 500;
    auto P = [&](double x, double y, double z) { return glm::dvec3(X + x, Y + y, Z + z); };
    std::string s = R"(<?xml version="1.0" encoding="UTF-8"?>
<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0" xmlns:bldg="http://www.opengis.net/citygml/building/2.0" xmlns:gml="http://www.opengis.net/gml">
<core:cityObjectMember><bldg:Building gml:id="B1">)";
    s += surface("GroundSurface", {P(0, 0, 0), P(0, 6, 0), P(10, 6, 0), P(10, 0, 0)});
    s += surface("RoofSurface", {P(0, 0, 8), P(10, 0, 8), P(10, 6, 8), P(0, 6, 8)}, {P(4, 2, 8), P(6, 2, 8), P(6, 4, 8), P(4, 4, 8)});
    s += surface("WallSurface", {P(0, 0, 0), P(10, 0, 0), P(10, 0, 8), P(0, 0, 8)});
    s += surface("WallSurface", {P(10, 0, 0), P(10, 6, 0), P(10, 6, 8), P(10, 0, 8)});
    s += surface("WallSurface", {P(10, 6, 0), P(0, 6, 0), P(0, 6, 8), P(10, 6, 8)});
    s += surface("WallSurface", {P(0, 6, 0), P(0, 0, 0), P(0, 0, 8), P(0, 6, 8)});
    s += "</bldg:Building></core:cityObjectMember></core:CityModel>\n";
    return s;
}

}  // namespace

TEST(CityGml, HandWrittenLod2BoxWithACourtyard) {
    TempDir dir;
    writeBytes(dir.file("box.gml"), boxGml());
    MeshFileInfo info;
    const Mesh m = readMesh(dir.file("box.gml"), &info);
    EXPECT_EQ(info.format, "CityGML 2.0 (LoD2)");
    ASSERT_EQ(m.faces.size(), 6u);
    const auto c = labelCounts(m);
    EXPECT_EQ(c.at("WallSurface"), 4);
    EXPECT_EQ(c.at("RoofSurface"), 1);
    EXPECT_EQ(c.at("GroundSurface"), 1);
    EXPECT_EQ(m.origin, glm::dvec3(690000, 5336000, 500));  // bbox minimum
    EXPECT_EQ(m.vertices.size(), 12u);                     // shared corners are one vertex
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        if (m.faceLabels[f] != "RoofSurface") continue;
        EXPECT_EQ(m.faces[f].size(), 10u);                 // 4 + 4 + the two bridge ends
        EXPECT_NEAR(faceArea(m, f), 60.0 - 4.0, 1e-6);     // the courtyard is a hole
    }
    // Orientation: walls face outwards (normal away from the box centre).
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        glm::dvec3 n(0.0), centre(0.0);
        const auto& idx = m.faces[f];
        for (std::size_t i = 0; i < idx.size(); ++i) n += glm::cross(m.vertices[idx[i]], m.vertices[idx[(i + 1) % idx.size()]]);
        for (auto v : idx) centre += m.vertices[v];
        centre /= static_cast<double>(idx.size());
        EXPECT_GT(glm::dot(n, centre - glm::dvec3(5, 3, 4)), 0.0) << m.faceLabels[f];
    }
}

TEST(CityGml, Lod1SolidWithoutSemanticsIsLabelledFromNormals) {
    TempDir dir;
    auto poly = [](const std::vector<glm::dvec3>& pts) {
        return "<gml:surfaceMember><gml:Polygon><gml:exterior>" + ring(pts) + "</gml:exterior></gml:Polygon></gml:surfaceMember>";
    };
    const std::vector<glm::dvec3> c = {{0, 0, 0}, {10, 0, 0}, {10, 6, 0}, {0, 6, 0}, {0, 0, 8}, {10, 0, 8}, {10, 6, 8}, {0, 6, 8}};
    std::string s = R"(<?xml version="1.0" encoding="UTF-8"?>
<core:CityModel xmlns:core="http://www.opengis.net/citygml/2.0" xmlns:bldg="http://www.opengis.net/citygml/building/2.0" xmlns:gml="http://www.opengis.net/gml">
<core:cityObjectMember><bldg:Building gml:id="B1"><bldg:lod1Solid><gml:Solid><gml:exterior><gml:CompositeSurface>)";
    s += poly({c[0], c[3], c[2], c[1]}) + poly({c[4], c[5], c[6], c[7]}) + poly({c[0], c[1], c[5], c[4]}) +
         poly({c[1], c[2], c[6], c[5]}) + poly({c[2], c[3], c[7], c[6]}) + poly({c[3], c[0], c[4], c[7]});
    s += "</gml:CompositeSurface></gml:exterior></gml:Solid></bldg:lod1Solid></bldg:Building></core:cityObjectMember></core:CityModel>\n";
    writeBytes(dir.file("lod1.gml"), s);
    MeshFileInfo info;
    const Mesh m = readMesh(dir.file("lod1.gml"), &info);
    EXPECT_EQ(info.format, "CityGML 2.0 (LoD1)");
    ASSERT_EQ(m.faces.size(), 6u);
    const auto counts = labelCounts(m);
    EXPECT_EQ(counts.at("WallSurface"), 4);
    EXPECT_EQ(counts.at("RoofSurface"), 1);
    EXPECT_EQ(counts.at("GroundSurface"), 1);
    EXPECT_FALSE(info.notes.empty());  // says the labels were inferred
}

TEST(CityGml, MalformedAndNotCityGml) {
    TempDir dir;
    std::string bad = boxGml();
    bad.resize(bad.size() / 2);
    writeBytes(dir.file("cut.gml"), bad);
    const std::string msg = messageOf<ParseError>([&] { readMesh(dir.file("cut.gml")); });
    EXPECT_NE(msg.find("cut.gml: byte " + std::to_string(bad.size()) + ": file ends before the closing CityModel tag"), std::string::npos)
        << msg;
    std::string broken = boxGml();
    broken.replace(broken.find("<gml:exterior>"), 14, "<gml:exterior");  // not well-formed XML
    writeBytes(dir.file("broken.gml"), broken);
    EXPECT_NE(messageOf<ParseError>([&] { readMesh(dir.file("broken.gml")); }).find("broken.gml: "), std::string::npos);
    writeBytes(dir.file("other.xml"), "<?xml version=\"1.0\"?><svg></svg>");
    EXPECT_NE(messageOf<ParseError>([&] { readMesh(dir.file("other.xml")); }).find("not a CityGML file"), std::string::npos);
}

// Well-formed XML whose structure libcitygml's parsers do not expect makes citygml::load throw,
// and libcitygml then leaks what it had built (60-140 kB; issue 15): an empty <bldg:boundedBy/>, a
// ring where a surface belongs. The reader must refuse each with the parser's message naming the
// element (under FENESTRA_SANITIZE, LeakSanitizer fails this test if any of it leaked here), and
// still read the intact file after them.
TEST(CityGml, StructureLibcitygmlAbandonsIsRefusedWithoutLeaking) {
    TempDir dir;
    const std::string box = boxGml();
    const std::string firstSurface = "<bldg:boundedBy>";
    ASSERT_NE(box.find(firstSurface), std::string::npos);
    struct Case {
        const char* file;
        std::string insert;
        const char* element;
    };
    const Case cases[] = {{"empty_bounded_by.gml", "<bldg:boundedBy/>", "<bldg:boundedby>"},
                          {"ring_for_surface.gml",
                           "<bldg:boundedBy><bldg:WallSurface><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember><gml:LinearRing/>"
                           "</gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:WallSurface></bldg:boundedBy>",
                           "<gml:linearring>"}};
    for (const Case& c : cases) {
        std::string s = box;
        s.insert(s.find(firstSurface), c.insert);
        writeBytes(dir.file(c.file), s);
        const std::string msg = messageOf<ParseError>([&] { readMesh(dir.file(c.file)); });
        EXPECT_EQ(msg.rfind(dir.file(c.file) + ": CityGML: ", 0), 0u) << msg;
        EXPECT_NE(msg.find(c.element), std::string::npos) << msg;
        EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
        EXPECT_NE(messageOf<ParseError>([&] { readCityModel(dir.file(c.file)); }).find(c.element), std::string::npos);
    }
    writeBytes(dir.file("box.gml"), box);
    EXPECT_EQ(readMesh(dir.file("box.gml")).faces.size(), 6u);
}

TEST(CityGml, TumMainBuildingLod2) {
    if (!haveSharedData("tum_lod2/DEBY_LOD2_4959457.gml")) GTEST_SKIP() << "no shared data";
    MeshFileInfo info;
    const Mesh m = readMesh(sharedData("tum_lod2/DEBY_LOD2_4959457.gml"), &info);
    EXPECT_EQ(info.format, "CityGML 2.0 (LoD2)");
    EXPECT_EQ(info.crs, "EPSG:25832");
    const auto c = labelCounts(m);
    EXPECT_EQ(c.at("WallSurface"), 63);
    EXPECT_EQ(c.at("RoofSurface"), 20);
    EXPECT_EQ(c.at("GroundSurface"), 1);
    EXPECT_EQ(m.faces.size(), 84u);
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
        lo = glm::min(lo, m.world(v));
        hi = glm::max(hi, m.world(v));
    }
    // EPSG:25832 around Munich; a building of some tens to a few hundred metres.
    EXPECT_GT(lo.x, 690000.0);
    EXPECT_LT(hi.x, 692000.0);
    EXPECT_GT(lo.y, 5335000.0);
    EXPECT_LT(hi.y, 5337000.0);
    EXPECT_GT(hi.x - lo.x, 30.0);
    EXPECT_LT(hi.x - lo.x, 400.0);
    EXPECT_GT(hi.z - lo.z, 10.0);
    EXPECT_LT(hi.z - lo.z, 80.0);
    EXPECT_LT(glm::length(m.vertices[0]), 1000.0);  // vertices are relative to the global shift
    // Every wall is (nearly) vertical.
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        if (m.faceLabels[f] != "WallSurface") continue;
        glm::dvec3 n(0.0);
        const auto& idx = m.faces[f];
        for (std::size_t i = 0; i < idx.size(); ++i) n += glm::cross(m.vertices[idx[i]], m.vertices[idx[(i + 1) % idx.size()]]);
        EXPECT_LT(std::abs(glm::normalize(n).z), 0.1) << f;
    }
    // Merging coplanar faces joins split walls but keeps every label's surfaces apart.
    const Mesh merged = mergeCoplanarFaces(m, 1.0, 0.01);
    EXPECT_LT(merged.faces.size(), m.faces.size());
    EXPECT_EQ(labelCounts(merged).at("RoofSurface"), 20);
    EXPECT_EQ(labelCounts(merged).at("GroundSurface"), 1);
    // Writing and reading back through OBJ keeps faces, labels and world coordinates.
    TempDir dir;
    writeMesh(dir.file("tum.obj"), m);
    const Mesh back = readMesh(dir.file("tum.obj"));
    EXPECT_EQ(back.faces, m.faces);
    EXPECT_EQ(back.faceLabels, m.faceLabels);
    EXPECT_LT(glm::length(back.world(17) - m.world(17)), 1e-6);
}

TEST(CityJson, TransformSemanticsLodAndHoles) {
    TempDir dir;
    // A unit box, Solid in LoD 2.2 with semantics, a LoD 1 copy that must be ignored, and a
    // MultiSurface object with a hole. Vertices are integers scaled by 0.001 and translated.
    const std::string json = R"({
  "type": "CityJSON", "version": "2.0",
  "transform": {"scale": [0.001, 0.001, 0.001], "translate": [690000.0, 5336000.0, 500.0]},
  "metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/25832"},
  "CityObjects": {
    "b1": {"type": "Building", "geometry": [
      {"type": "Solid", "lod": "1", "boundaries": [[[[0, 3, 2, 1]]]]},
      {"type": "Solid", "lod": "2.2",
       "boundaries": [[ [[0,3,2,1]], [[4,5,6,7]], [[0,1,5,4]], [[1,2,6,5]], [[2,3,7,6]], [[3,0,4,7]] ]],
       "semantics": {"surfaces": [{"type": "GroundSurface"}, {"type": "RoofSurface"}, {"type": "WallSurface"}],
                     "values": [[0, 1, 2, 2, 2, null]]}}]},
    "p1": {"type": "Building", "geometry": [
      {"type": "MultiSurface", "lod": 2, "boundaries": [ [[8, 9, 10, 11], [12, 13, 14, 15]] ]}]}
  },
  "vertices": [[0,0,0],[10000,0,0],[10000,6000,0],[0,6000,0],[0,0,8000],[10000,0,8000],[10000,6000,8000],[0,6000,8000],
               [20000,0,0],[30000,0,0],[30000,0,10000],[20000,0,10000],[24000,0,4000],[24000,0,6000],[26000,0,6000],[26000,0,4000]]
})";
    writeBytes(dir.file("a.city.json"), json);
    MeshFileInfo info;
    const Mesh m = readMesh(dir.file("a.city.json"), &info);
    EXPECT_EQ(info.format, "CityJSON 2.0 (LoD2.2)");
    EXPECT_EQ(info.crs, "EPSG:25832");
    ASSERT_EQ(m.faces.size(), 7u);
    const auto c = labelCounts(m);
    EXPECT_EQ(c.at("WallSurface"), 5);  // 3 by semantics, 1 null → from its normal, 1 from the MultiSurface
    EXPECT_EQ(c.at("RoofSurface"), 1);
    EXPECT_EQ(c.at("GroundSurface"), 1);
    glm::dvec3 lo(INFINITY);
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v) lo = glm::min(lo, m.world(v));
    EXPECT_NEAR(lo.x, 690000.0, 1e-9);
    EXPECT_NEAR(lo.z, 500.0, 1e-9);
    EXPECT_NEAR(faceArea(m, 6), 10.0 * 10.0 - 2.0 * 2.0, 1e-6);  // the hole is kept as a keyhole
    EXPECT_FALSE(info.notes.empty());
}

TEST(CityJson, MalformedFilesNameTheProblem) {
    TempDir dir;
    writeBytes(dir.file("a.json"), R"({"type": "CityJSON", "vertices": [[0,0,0]], "CityObjects": {)");
    std::string msg = messageOf<ParseError>([&] { readMesh(dir.file("a.json")); });
    EXPECT_NE(msg.find("a.json: byte "), std::string::npos) << msg;
    writeBytes(dir.file("b.json"), R"({"type": "CityJSON", "vertices": [[0,0,0],[1,0,0],[0,1,0]],
      "CityObjects": {"x": {"type": "Building", "geometry": [{"type": "MultiSurface", "lod": 1, "boundaries": [[[0, 1, 7]]]}]}}})");
    msg = messageOf<ParseError>([&] { readMesh(dir.file("b.json")); });
    EXPECT_NE(msg.find("b.json: CityObjects/x/geometry/0/boundaries[0]: vertex index 7 is out of range (3 vertices)"), std::string::npos)
        << msg;
    writeBytes(dir.file("c.json"), R"({"type": "FeatureCollection"})");
    EXPECT_NE(messageOf<ParseError>([&] { readMesh(dir.file("c.json")); }).find("not a CityJSON file"), std::string::npos);
}
