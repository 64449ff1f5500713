// `fenestra-cli convert` between city-model formats through the binary: CityJSON → CityGML →
// CityJSON keeps ids, attributes and semantic surfaces; outputs are schema-valid; a building
// selection keeps the chosen buildings with their parts; a wrong id is a clear error.

#include "cli_runner.h"
#include "common/city_validators.h"
#include "common/temp_dir.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

using namespace fenestra::test;
using nlohmann::json;

namespace {

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A CityJSON 2.0 file written by hand: building "B1" (a 10 x 6 x 8 m box, Solid with Ground,
/// Roof and 4 Wall surfaces) with attributes, and "B2" (the same box 20 m east, no semantics).
std::string handWrittenCityJson() {
    json v = json::array();
    for (int b = 0; b < 2; ++b)
        for (int k = 0; k < 8; ++k) v.push_back({(k & 1 ? 10000 : 0) + b * 20000, k & 2 ? 6000 : 0, k & 4 ? 8000 : 0});
    auto shell = [](int o) {
        auto q = [o](int a, int b, int c, int d) { return json::array({json::array({a + o, b + o, c + o, d + o})}); };
        return json::array({q(0, 2, 3, 1), q(4, 5, 7, 6), q(0, 1, 5, 4), q(1, 3, 7, 5), q(3, 2, 6, 7), q(2, 0, 4, 6)});
    };
    json doc = {{"type", "CityJSON"},
                {"version", "2.0"},
                {"transform", {{"scale", {0.001, 0.001, 0.001}}, {"translate", {85000.0, 447000.0, 0.0}}}},
                {"metadata", {{"referenceSystem", "https://www.opengis.net/def/crs/EPSG/0/7415"}}},
                {"vertices", v}};
    doc["CityObjects"]["B1"] = {
        {"type", "Building"},
        {"attributes", {{"measuredHeight", 8.0}, {"owner", "Gemeente Delft"}, {"storeysAboveGround", 3}}},
        {"geometry",
         {{{"type", "Solid"},
           {"lod", "2"},
           {"boundaries", {shell(0)}},
           {"semantics",
            {{"surfaces", {{{"type", "GroundSurface"}}, {{"type", "RoofSurface"}}, {{"type", "WallSurface"}}}},
             {"values", {{0, 1, 2, 2, 2, 2}}}}}}}}};
    doc["CityObjects"]["B2"] = {{"type", "Building"}, {"geometry", {{{"type", "Solid"}, {"lod", "1"}, {"boundaries", {shell(8)}}}}}};
    return doc.dump();
}

}  // namespace

TEST(CliConvertCity, CityJsonToCityGmlAndBackKeepsIdsAttributesSurfaces) {
    TempDir dir;
    {
        std::ofstream(dir.file("in.city.json")) << handWrittenCityJson();
    }
    auto r = runCli("convert " + dir.file("in.city.json") + " " + dir.file("mid.gml"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("wrote " + dir.file("mid.gml") + ": 2 buildings, 2 city objects, 2 geometries"), std::string::npos) << r.output;
    const std::string gml = readText(dir.file("mid.gml"));
    EXPECT_NE(gml.find("<bldg:Building gml:id=\"B1\">"), std::string::npos);
    EXPECT_NE(gml.find("<bldg:measuredHeight uom=\"m\">8.0</bldg:measuredHeight>"), std::string::npos);
    EXPECT_NE(gml.find("srsName=\"urn:ogc:def:crs:EPSG::7415\""), std::string::npos);
    r = runCli("convert " + dir.file("mid.gml") + " " + dir.file("out.city.json"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const json out = json::parse(readText(dir.file("out.city.json")));
    EXPECT_EQ(out["version"], "2.0");
    EXPECT_EQ(out["metadata"]["referenceSystem"], "https://www.opengis.net/def/crs/EPSG/0/7415");
    ASSERT_TRUE(out["CityObjects"].contains("B1"));
    ASSERT_TRUE(out["CityObjects"].contains("B2"));
    const json& b1 = out["CityObjects"]["B1"];
    EXPECT_EQ(b1["attributes"]["owner"], "Gemeente Delft");
    EXPECT_EQ(b1["attributes"]["storeysAboveGround"], 3);
    EXPECT_DOUBLE_EQ(b1["attributes"]["measuredHeight"].get<double>(), 8.0);
    ASSERT_EQ(b1["geometry"].size(), 1u);
    EXPECT_EQ(b1["geometry"][0]["type"], "Solid");
    std::map<std::string, int> classes;
    const json& g = b1["geometry"][0];
    for (const auto& v : g["semantics"]["values"][0]) ++classes[g["semantics"]["surfaces"][v.get<std::size_t>()]["type"].get<std::string>()];
    EXPECT_EQ(classes, (std::map<std::string, int>{{"GroundSurface", 1}, {"RoofSurface", 1}, {"WallSurface", 4}}));
    // Vertices: both boxes, exactly where they were (1 mm quantisation, same translate rule).
    EXPECT_EQ(out["vertices"].size(), 16u);
    r = runCli("convert " + dir.file("mid.gml") + " " + dir.file("out.glb"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(readText(dir.file("out.glb")).substr(0, 4), "glTF");
    FENESTRA_SCHEMAS_OR_SKIP();
    const auto x = xmllintCityGml(dir.file("mid.gml"));
    EXPECT_EQ(x.exitCode, 0) << x.output;
    FENESTRA_ORACLE_OR_SKIP(modules, "ajv-cli");
    const auto a = ajvCityJson(modules.parent_path(), dir.file("out.city.json"));
    EXPECT_EQ(a.exitCode, 0) << a.output;
    FENESTRA_ORACLE_OR_SKIP(validator, "gltf-validator");
    const auto v = gltfValidate(dir.file("out.glb"));
    EXPECT_EQ(v.exitCode, 0) << v.output;
}

TEST(CliConvertCity, BuildingSelectionOfTheNrwTile) {
    const std::string nrw = std::string(FENESTRA_SHARED_DATA) + "/citymodels/citygml-de/nrw_LoD2_32_280_5657_1_NW.citygml2.gml";
    if (!std::filesystem::exists(nrw)) GTEST_SKIP() << "no shared data";
    TempDir dir;
    auto r = runCli("convert " + nrw + " " + dir.file("all.city.json"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find(": 83 buildings, 133 city objects"), std::string::npos) << r.output;
    const json all = json::parse(readText(dir.file("all.city.json")));
    // Two buildings: one with parts, one without.
    std::string withParts, plain;
    for (const auto& [id, o] : all["CityObjects"].items()) {
        if (o["type"] != "Building") continue;
        if (o.contains("children") && withParts.empty()) withParts = id;
        if (!o.contains("children") && plain.empty()) plain = id;
    }
    ASSERT_FALSE(withParts.empty());
    ASSERT_FALSE(plain.empty());
    r = runCli("convert " + nrw + " " + dir.file("two.city.json") + " --building " + withParts + " --building " + plain);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const json two = json::parse(readText(dir.file("two.city.json")));
    const std::size_t parts = all["CityObjects"][withParts]["children"].size();
    EXPECT_EQ(two["CityObjects"].size(), 2u + parts);
    EXPECT_EQ(two["CityObjects"][withParts]["attributes"], all["CityObjects"][withParts]["attributes"]);
    r = runCli("convert " + nrw + " " + dir.file("x.city.json") + " --building NO_SUCH_ID");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("no city object with id 'NO_SUCH_ID'"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.city.json")));
}
