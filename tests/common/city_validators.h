#pragma once
// Independent validators of the city-model writers' output and a field-by-field description of a
// CityModel for round-trip comparisons (tests/io/test_city_model*.cpp, tests/cli).
//   CityJSON 2.0: ajv (npm, tests/oracles) against the official schemas in ../shared/data/schemas
//   CityGML 2.0:  xmllint --nonet --schema (Debian libxml2-utils) against the same folder's XSDs
//   glTF 2.0:     the Khronos glTF-Validator (npm) through tests/oracles/gltf_validate.js
// The schema files are shared data (not in the repository): without them the schema checks skip.

#include "common/oracles.h"
#include "model/city_model.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fenestra::test {

inline std::filesystem::path schemaDir() { return std::filesystem::path(FENESTRA_SHARED_DATA) / "schemas"; }

inline std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

/// ajv on a CityJSON file (the single-file 2.0.2 schema). `seqFeature`: validate against the
/// CityJSONFeature schema instead (one line of a CityJSONSeq, written to its own file). Through
/// tests/oracles/cityjson_validate.js: ajv-cli's own compiled validator for the schema, compiled
/// once per machine (`modules` is the oracles' node_modules, where the compiled code is kept).
inline OracleResult ajvCityJson(const std::filesystem::path& modules, const std::string& file, bool seqFeature = false) {
    const auto schema = schemaDir() / "cityjson-2.0" / (seqFeature ? "cityjsonfeature.min.schema.json" : "cityjson.min.schema.json");
    return runOracle("node " + shellQuote((modules.parent_path() / "cityjson_validate.js").string()) + " " + shellQuote(schema.string()) +
                     " " + shellQuote(file));
}

inline OracleResult xmllintCityGml(const std::string& file) {
    return runOracle("xmllint --noout --nonet --schema " + shellQuote((schemaDir() / "citygml-2.0" / "CityGML-2.0-all.xsd").string()) + " " +
                     shellQuote(file));
}

inline OracleResult gltfValidate(const std::string& file) {
    return runOracle("node " + shellQuote((std::filesystem::path(FENESTRA_SOURCE_DIR) / "tests" / "oracles" / "gltf_validate.js").string()) + " " +
                     shellQuote(file));
}

/// One line per object, geometry and face, sorted: ids, types, hierarchy, attributes, lod, type,
/// semantic class, the face's surface (type, id, the parent surface's type), ring sizes, holes and
/// the face centroid in centimetres (world). Two models that describe the same city give equal
/// lists whatever order a format writes things in. `surfaceIds`: include semantic surface ids
/// (CityJSON has no place for generated ones when the input had none).
inline std::vector<std::string> describe(const CityModel& m, bool surfaceIds = true) {
    std::vector<std::string> out;
    auto sorted = [](std::vector<std::string> v) {
        std::sort(v.begin(), v.end());
        std::string s;
        for (const auto& x : v) s += x + ",";
        return s;
    };
    for (const auto& o : m.objects) {
        out.push_back("OBJ " + o.id + " " + o.type + " parents=" + sorted(o.parents) + " children=" + sorted(o.children) +
                      " attributes=" + o.attributes.dump());
        for (const auto& g : o.geometries) {
            const std::string gid = o.id + " lod" + g.lod;
            out.push_back("GEO " + gid + " " + g.type + " faces=" + std::to_string(g.mesh.faces.size()));
            for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) {
                glm::dvec3 c(0.0);
                for (auto v : g.mesh.faces[f]) c += g.mesh.world(v);
                c /= static_cast<double>(g.mesh.faces[f].size());
                // Snapped to micrometres first: a centroid exactly on a half centimetre (common for
                // millimetre data) then rounds the same way whatever 1e-12 m noise a format adds.
                c = glm::round(c * 1e6) / 1e6;
                char buf[96];
                std::snprintf(buf, sizeof buf, "c=(%.0f,%.0f,%.0f)", std::round(c.x * 100), std::round(c.y * 100), std::round(c.z * 100));
                std::string surf = "-";
                if (!g.faceSurface.empty() && g.faceSurface[f] >= 0) {
                    const auto& s = g.surfaces[static_cast<std::size_t>(g.faceSurface[f])];
                    surf = s.type + "/" + (surfaceIds ? s.id : std::string()) + "/" +
                           (s.parent >= 0 ? g.surfaces[static_cast<std::size_t>(s.parent)].type : std::string("-")) + "/" + s.attributes.dump();
                }
                const std::size_t holes = g.faceHoles.empty() ? 0 : g.faceHoles[f].size();
                out.push_back("FACE " + gid + " " + (g.mesh.faceLabels.empty() ? std::string("-") : g.mesh.faceLabels[f]) + " " + surf +
                              " n=" + std::to_string(g.mesh.faces[f].size()) + " holes=" + std::to_string(holes) + " " + buf);
            }
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// EXPECT that two descriptions are equal, printing the first lines that differ.
inline void expectSameDescription(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    EXPECT_EQ(a.size(), b.size());
    std::vector<std::string> onlyA, onlyB;
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(onlyA));
    std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(onlyB));
    for (std::size_t i = 0; i < onlyA.size() && i < 5; ++i) ADD_FAILURE() << "only before: " << onlyA[i];
    for (std::size_t i = 0; i < onlyB.size() && i < 5; ++i) ADD_FAILURE() << "only after:  " << onlyB[i];
    EXPECT_TRUE(onlyA.empty() && onlyB.empty()) << onlyA.size() << " and " << onlyB.size() << " lines differ";
}

inline std::size_t countSurfaces(const CityModel& m, const std::string& type, double lod) {
    std::size_t n = 0;
    for (const auto& o : m.objects)
        for (const auto& g : o.geometries)
            if (g.lodValue() == lod)
                for (const auto& s : g.surfaces) n += s.type == type;
    return n;
}

inline std::size_t countObjects(const CityModel& m, const std::string& type) {
    std::size_t n = 0;
    for (const auto& o : m.objects) n += o.type == type;
    return n;
}

}  // namespace fenestra::test

/// Skips the test when the shared schema folder is absent (a fresh clone without ../shared/data).
#define FENESTRA_SCHEMAS_OR_SKIP()                                                                      \
    if (!std::filesystem::exists(::fenestra::test::schemaDir() / "cityjson-2.0" / "cityjson.min.schema.json")) \
    GTEST_SKIP() << "no schemas in " << ::fenestra::test::schemaDir()
