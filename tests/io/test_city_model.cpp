// City models built in the test (no shared data): every writer's output validated by an
// independent checker (ajv for CityJSON 2.0, xmllint for CityGML 2.0, the Khronos glTF-Validator),
// and read back field by field; CityJSONSeq; building selection; malformed files.

#include "common/city_test_model.h"
#include "common/city_validators.h"
#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io_test_util.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <map>

using namespace fenestra;
using namespace fenestra::test;

namespace {

nlohmann::json glbJson(const std::string& path) {
    const std::string b = readBytes(path);
    if (b.size() < 20 || b.compare(0, 4, "glTF") != 0) return {};
    std::uint32_t len = 0;
    std::memcpy(&len, b.data() + 12, 4);
    if (b.compare(16, 4, "JSON") != 0 || 20 + len > b.size()) return {};
    return nlohmann::json::parse(b.substr(20, len));
}

}  // namespace

TEST(CityModel, SmallModelHasTheOpeningsItWasBuiltWith) {
    const CityModel m = smallCityModel();
    ASSERT_EQ(m.objects.size(), 3u);
    EXPECT_EQ(m.buildingIds(), (std::vector<std::string>{"DEBW_B1", "DEBW_B2"}));
    EXPECT_EQ(countSurfaces(m, "Window", 3), 2u);
    EXPECT_EQ(countSurfaces(m, "Door", 3), 1u);
    const CityGeometry* g = m.find("DEBW_B1")->geometryAt(3);
    ASSERT_NE(g, nullptr);
    // Every opening's parent is the front wall (the one WallSurface facing -y at y = 0).
    for (const auto& s : g->surfaces) {
        if (!isOpeningClass(s.type)) continue;
        ASSERT_GE(s.parent, 0);
        EXPECT_EQ(g->surfaces[static_cast<std::size_t>(s.parent)].type, "WallSurface");
        int faces = 0;
        for (std::size_t f = 0; f < g->mesh.faces.size(); ++f) {
            if (g->faceSurface[f] != s.parent) continue;
            ++faces;
            for (auto v : g->mesh.faces[f]) EXPECT_NEAR(g->mesh.world(v).y, 5336000.0, 1e-9);
        }
        EXPECT_EQ(faces, 4 + 2 * 3);  // 4 strips + below/above each of the 3 openings (the door has a step)
    }
}

TEST(CityModel, CityJsonRoundTripKeepsEveryField) {
    TempDir dir;
    const CityModel m = smallCityModel();
    writeCityModel(m, dir.file("m.city.json"));
    const CityModel r = readCityModel(dir.file("m.city.json"));
    EXPECT_EQ(r.sourceFormat, "CityJSON 2.0");
    EXPECT_EQ(crsEpsgCode(r.crs), 25832);
    EXPECT_EQ(r.crs, "https://www.opengis.net/def/crs/EPSG/0/25832");
    EXPECT_EQ(r.metadata.value("title", ""), "Fenestra test block");
    ASSERT_TRUE(r.transform.has_value());
    EXPECT_EQ(r.transform->scale, glm::dvec3(0.001));
    EXPECT_EQ(r.transform->translate, glm::dvec3(690000, 5336000, 500));  // floor of the minimum
    expectSameDescription(describe(m, false), describe(r, false));
    // Written again from what was read: byte-identical (nothing drifts on repeated round trips).
    writeCityModel(r, dir.file("again.city.json"));
    EXPECT_EQ(readBytes(dir.file("m.city.json")), readBytes(dir.file("again.city.json")));
}

TEST(CityModel, CityJsonOutputIsSchemaValid) {
    FENESTRA_ORACLE_OR_SKIP(modules, "ajv-cli");
    FENESTRA_SCHEMAS_OR_SKIP();
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.city.json"));
    const auto r = ajvCityJson(modules.parent_path(), dir.file("m.city.json"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find(" valid"), std::string::npos) << r.output;
    // The validator does reject what the schema forbids: an unknown semantic class.
    std::string bad = readBytes(dir.file("m.city.json"));
    const auto at = bad.find("\"Window\"");
    ASSERT_NE(at, std::string::npos);
    bad.replace(at, 8, "\"Windoe\"");
    writeBytes(dir.file("bad.city.json"), bad);
    EXPECT_EQ(ajvCityJson(modules.parent_path(), dir.file("bad.city.json")).exitCode, 1);
}

TEST(CityModel, CityJsonWriterQuantisesAndSharesVertices) {
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.city.json"));
    const auto doc = nlohmann::json::parse(readBytes(dir.file("m.city.json")));
    EXPECT_EQ(doc["version"], "2.0");
    std::set<std::string> keys;
    for (const auto& v : doc["vertices"]) {
        ASSERT_TRUE(v[0].is_number_integer() && v[1].is_number_integer() && v[2].is_number_integer());
        EXPECT_TRUE(keys.insert(v.dump()).second) << "duplicate vertex " << v.dump();
    }
    // B1 LoD2 box 8 + annex 8 + B2 8 (no corners shared) + LoD3 extra corners of the openings:
    // 3 openings x 8 (wall-plane and pane corners) + 3 x 2 x 2 on ground/roof edges.
    EXPECT_EQ(doc["vertices"].size(), 8u + 8u + 8u + 24u + 12u);
    const auto& lod3 = doc["CityObjects"]["DEBW_B1"]["geometry"][1];
    EXPECT_EQ(lod3["lod"], "3");
    EXPECT_EQ(lod3["type"], "Solid");
    int windows = 0;
    for (const auto& s : lod3["semantics"]["surfaces"])
        if (s["type"] == "Window") {
            ++windows;
            ASSERT_TRUE(s.contains("parent"));
            EXPECT_EQ(lod3["semantics"]["surfaces"][s["parent"].get<std::size_t>()]["type"], "WallSurface");
        }
    EXPECT_EQ(windows, 2);
}

TEST(CityModel, CityJsonSeqRoundTripAndSchema) {
    TempDir dir;
    const CityModel m = smallCityModel();
    writeCityModel(m, dir.file("m.city.jsonl"));
    const std::string text = readBytes(dir.file("m.city.jsonl"));
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);  // header + one feature per building (B1 carries its part)
    const CityModel r = readCityModel(dir.file("m.city.jsonl"));
    EXPECT_EQ(r.sourceFormat, "CityJSONSeq 2.0");
    expectSameDescription(describe(m, false), describe(r, false));
    if (!std::filesystem::exists(oracleModules() / "ajv-cli") || !std::filesystem::exists(schemaDir())) GTEST_SKIP() << "no ajv or schemas";
    std::istringstream lines(text);
    std::string line;
    for (int i = 0; std::getline(lines, line); ++i) {
        const std::string f = dir.file("line" + std::to_string(i) + ".json");
        writeBytes(f, line);
        const auto v = ajvCityJson(oracleModules(), f, i > 0);
        EXPECT_EQ(v.exitCode, 0) << "line " << i + 1 << ": " << v.output;
    }
}

TEST(CityModel, CityGmlOutputIsSchemaValid) {
    FENESTRA_SCHEMAS_OR_SKIP();
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.gml"));
    const auto r = xmllintCityGml(dir.file("m.gml"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("validates"), std::string::npos) << r.output;
    const std::string xml = readBytes(dir.file("m.gml"));
    // Structure: one Building with one BuildingPart, LoD3 openings nested in the front wall.
    auto count = [&](const std::string& s) {
        std::size_t n = 0;
        for (auto p = xml.find(s); p != std::string::npos; p = xml.find(s, p + 1)) ++n;
        return n;
    };
    EXPECT_EQ(count("<bldg:Building "), 2u);
    EXPECT_EQ(count("<bldg:BuildingPart "), 1u);
    EXPECT_EQ(count("<bldg:lod3Solid>"), 1u);
    EXPECT_EQ(count("<bldg:lod2Solid>"), 3u);
    EXPECT_EQ(count("<bldg:opening><bldg:Window "), 2u);
    EXPECT_EQ(count("<bldg:opening><bldg:Door "), 1u);
    EXPECT_NE(xml.find("gml:id=\"DEBW_B1\""), std::string::npos);
    EXPECT_NE(xml.find("srsName=\"urn:ogc:def:crs:EPSG::25832\""), std::string::npos);
    EXPECT_NE(xml.find("<gen:stringAttribute name=\"name\"><gen:value>Haus &lt;1&gt; &amp; Co</gen:value>"), std::string::npos);
    EXPECT_NE(xml.find("<bldg:measuredHeight uom=\"m\">8.0</bldg:measuredHeight>"), std::string::npos);
    // xmllint does fail an invalid document (a misspelt element), so the check above can fail.
    std::string bad = xml;
    bad.replace(bad.find("<bldg:roofType>"), 15, "<bldg:roofTypo>");
    bad.replace(bad.find("</bldg:roofType>"), 16, "</bldg:roofTypo>");
    writeBytes(dir.file("bad.gml"), bad);
    EXPECT_NE(xmllintCityGml(dir.file("bad.gml")).exitCode, 0);
}

TEST(CityModel, GlbHasOneNodePerBuildingAndAMaterialPerClass) {
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.glb"));
    const auto j = glbJson(dir.file("m.glb"));
    ASSERT_TRUE(j.is_object());
    ASSERT_EQ(j["nodes"].size(), 2u);  // the BuildingPart is merged into its building
    EXPECT_EQ(j["nodes"][0]["name"], "DEBW_B1");
    EXPECT_EQ(j["nodes"][1]["name"], "DEBW_B2");
    EXPECT_EQ(j["nodes"][0]["extras"]["attributes"]["storeysAboveGround"], 2);
    std::set<std::string> materials;
    for (const auto& mat : j["materials"]) materials.insert(mat["name"].get<std::string>());
    EXPECT_EQ(materials, (std::set<std::string>{"Door", "GroundSurface", "RoofSurface", "WallSurface", "Window"}));
    // B1: LoD3 of the building (5 classes) + the annex at LoD2 merged into the same primitives.
    EXPECT_EQ(j["meshes"][0]["primitives"].size(), 5u);
    EXPECT_EQ(j["meshes"][1]["primitives"].size(), 3u);
    FENESTRA_ORACLE_OR_SKIP(validator, "gltf-validator");
    const auto r = gltfValidate(dir.file("m.glb"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("\"errors\":0"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"warnings\":0"), std::string::npos) << r.output;
}

TEST(CityModel, SelectionAndMeshOfOneBuilding) {
    const CityModel m = smallCityModel();
    EXPECT_EQ(m.selectBuildings({}), m.buildingIds());
    EXPECT_EQ(m.selectBuildings({"all"}), m.buildingIds());
    EXPECT_EQ(m.selectBuildings({"DEBW_B2"}), std::vector<std::string>{"DEBW_B2"});
    const std::string msg = messageOf<InvalidArgumentError>([&] { m.selectBuildings({"DEBW_B9"}); });
    EXPECT_NE(msg.find("no city object with id 'DEBW_B9' (buildings: DEBW_B1, DEBW_B2)"), std::string::npos) << msg;
    // B1's mesh: its LoD3 (highest) plus the annex's LoD2 box.
    const Mesh b1 = cityObjectMesh(m, "DEBW_B1");
    EXPECT_EQ(b1.faces.size(), m.find("DEBW_B1")->geometryAt(3)->mesh.faces.size() + 6u);
    EXPECT_EQ(b1.origin, glm::dvec3(690000, 5336000, 500));
    const Mesh lod2 = cityObjectMesh(m, "DEBW_B1", 2);
    EXPECT_EQ(lod2.faces.size(), 12u);
    const CityModel only = m.subset({"DEBW_B1"});
    EXPECT_EQ(only.objects.size(), 2u);
}

TEST(CityModel, ReadMeshOfAWrittenCityJsonStillGivesOneMesh) {
    // `--mesh` commands read a city model file with readMesh: every building, highest LoD.
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.city.json"));
    const Mesh all = readMesh(dir.file("m.city.json"));
    std::map<std::string, int> labels;
    for (const auto& l : all.faceLabels) ++labels[l];
    EXPECT_EQ(labels["Window"], 2);
    EXPECT_EQ(labels["Door"], 1);
    EXPECT_EQ(labels["RoofSurface"], 3);
}

TEST(CityModel, MalformedSeqAndModelErrorsNameTheProblem) {
    TempDir dir;
    writeBytes(dir.file("a.city.jsonl"), "{\"type\":\"CityJSON\",\"version\":\"2.0\",\"transform\":{\"scale\":[1,1,1],\"translate\":[0,0,0]},"
                                         "\"CityObjects\":{},\"vertices\":[]}\n{\"type\":\"CityJSONFeature\",\"CityObjects\":{}, \"vertices\":[[0,0]]}\n");
    std::string msg = messageOf<ParseError>([&] { readCityModel(dir.file("a.city.jsonl")); });
    EXPECT_NE(msg.find("a.city.jsonl: line 2: vertices[0] is not an array of 3 numbers"), std::string::npos) << msg;
    writeBytes(dir.file("b.city.jsonl"), "{\"type\":\"CityJSON\",\"version\":\"2.0\",\"CityObjects\":{},\"vertices\":[]}\n{\"type\":\"Feature\"}\n");
    msg = messageOf<ParseError>([&] { readCityModel(dir.file("b.city.jsonl")); });
    EXPECT_NE(msg.find("line 2: expected a \"type\": \"CityJSONFeature\" line"), std::string::npos) << msg;
    writeBytes(dir.file("c.city.json"), R"({"type":"CityJSON","version":"2.0","vertices":[[0,0,0],[1,0,0],[0,1,0]],
      "CityObjects":{"x":{"type":"Building","geometry":[{"type":"MultiSurface","lod":"2","boundaries":[[[0,1,2]]],
      "semantics":{"surfaces":[{"type":"RoofSurface"}],"values":[3]}}]}}})");
    msg = messageOf<ParseError>([&] { readCityModel(dir.file("c.city.json")); });
    EXPECT_NE(msg.find("semantic value 3 is out of range (1 surfaces)"), std::string::npos) << msg;
    // A writer refuses an inconsistent model instead of writing an invalid file.
    CityModel m = smallCityModel();
    m.objects[0].geometries[0].faceSurface.pop_back();
    msg = messageOf<InvalidArgumentError>([&] { writeCityModel(m, dir.file("d.city.json")); });
    EXPECT_NE(msg.find("faceSurface has"), std::string::npos) << msg;
    EXPECT_FALSE(std::filesystem::exists(dir.file("d.city.json")));
    msg = messageOf<UnsupportedError>([&] { writeCityModel(m, dir.file("d.ifc")); });
    EXPECT_NE(msg.find("cannot write a city model as 'ifc'"), std::string::npos) << msg;
}

TEST(CityModel, CityGmlRoundTripKeepsEveryField) {
    TempDir dir;
    const CityModel m = smallCityModel();
    writeCityModel(m, dir.file("m.gml"));
    const CityModel r = readCityModel(dir.file("m.gml"));
    EXPECT_EQ(r.sourceFormat, "CityGML 2.0");
    EXPECT_EQ(crsEpsgCode(r.crs), 25832);
    // Surface ids are generated by the writer (the model had none); everything else is equal —
    // except text with entity references, which libcitygml truncates to the part after the last
    // ones (a libcitygml limitation; the writer's escaping is checked in CityGmlOutputIsSchemaValid).
    CityModel expected = m;
    expected.objects[0].attributes.erase("name");
    CityModel got = r;
    got.objects[0].attributes.erase("name");
    expectSameDescription(describe(expected, false), describe(got, false));
    // A second round keeps the generated surface and polygon gml:ids too.
    writeCityModel(r, dir.file("again.gml"));
    const CityModel r2 = readCityModel(dir.file("again.gml"));
    expectSameDescription(describe(r), describe(r2));
    EXPECT_EQ(r.find("DEBW_B1")->geometryAt(3)->faceIds, r2.find("DEBW_B1")->geometryAt(3)->faceIds);
    EXPECT_EQ(countSurfaces(r2, "Window", 3), 2u);
    EXPECT_EQ(countSurfaces(r2, "Door", 3), 1u);
}

TEST(CityModel, CityGmlToCityJsonKeepsGmlIds) {
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.gml"));
    const CityModel g = readCityModel(dir.file("m.gml"));
    writeCityModel(g, dir.file("m.city.json"));
    const CityModel j = readCityModel(dir.file("m.city.json"));
    expectSameDescription(describe(g), describe(j));  // surface gml:ids survive as CityJSON surface "id"
    writeCityModel(j, dir.file("back.gml"));
    const std::string a = readBytes(dir.file("m.gml")), b = readBytes(dir.file("back.gml"));
    for (const char* id : {"gml:id=\"DEBW_B1\"", "gml:id=\"DEBW_B1_part\"", "gml:id=\"DEBW_B2\"", "gml:id=\"DEBW_B1_lod3_s2\""}) {
        EXPECT_NE(a.find(id), std::string::npos) << id;
        EXPECT_NE(b.find(id), std::string::npos) << id;
    }
}

TEST(CityModel, MalformedCityGmlIsRefusedWithItsLine) {
    TempDir dir;
    writeCityModel(smallCityModel(), dir.file("m.gml"));
    std::string xml = readBytes(dir.file("m.gml"));
    const auto at = xml.find("<gml:exterior>", xml.size() / 2);
    ASSERT_NE(at, std::string::npos);
    xml.replace(at, 14, "<gml:exterior");
    writeBytes(dir.file("broken.gml"), xml);
    const std::size_t line = static_cast<std::size_t>(std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + 1;
    const std::string msg = messageOf<ParseError>([&] { readCityModel(dir.file("broken.gml")); });
    EXPECT_NE(msg.find("broken.gml: line " + std::to_string(line) + ", column"), std::string::npos) << msg;
    EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
}
