// Building specs: JSON round trip and clear errors that name the file and the field.

#include "algo/synth/building_spec.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>

using namespace fenestra;
using namespace fenestra::synth;

namespace {

std::string tempSpec(const std::string& name, const std::string& text) {
    const std::string path = (std::filesystem::temp_directory_path() / ("fenestra_synth_" + name + ".json")).string();
    writeFileAtomically(path, text);
    return path;
}

// The default building with one edit applied to its JSON.
std::string editedDefault(const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = nlohmann::json::parse(buildingSpecToJson(defaultBuilding()));
    edit(j);
    return j.dump();
}

template <class E>
std::string messageOf(const std::string& name, const std::string& text) {
    const std::string path = tempSpec(name, text);
    try {
        loadBuildingSpec(path);
    } catch (const E& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(path), std::string::npos) << m;
        return m;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type: " << e.what();
        return {};
    }
    ADD_FAILURE() << "no exception for " << name;
    return {};
}

}  // namespace

TEST(SynthSpec, DefaultBuildingRoundTripsThroughJson) {
    const std::string a = buildingSpecToJson(defaultBuilding());
    const BuildingSpec b = buildingSpecFromJson(a, "round trip");
    EXPECT_EQ(buildingSpecToJson(b), a);
    EXPECT_DOUBLE_EQ(b.height(), 4.0 + 4 * 3.2 + 0.6);
    const std::vector<WallSpec> walls = expandedWalls(b);
    EXPECT_EQ(walls[0].windows.size(), 24u + 5u);
    EXPECT_EQ(walls[0].doors.size(), 1u);
    EXPECT_EQ(walls[0].balconies.size(), 6u);
    EXPECT_EQ(walls[2].windows.size(), 30u);
    const std::string path = tempSpec("default", a);
    EXPECT_EQ(buildingSpecToJson(loadBuildingSpec(path)), a);
}

TEST(SynthSpec, MinimalSpecTakesDefaults) {
    const BuildingSpec s = buildingSpecFromJson(R"({"width": 10, "depth": 8, "floors": [3, 3]})", "minimal");
    EXPECT_DOUBLE_EQ(s.height(), 6.0);
    EXPECT_EQ(s.scanner.mode, ScannerMode::Mobile);
    EXPECT_TRUE(expandedWalls(s)[0].windows.empty());
}

TEST(SynthSpec, MissingFileIsAnIoError) {
    EXPECT_THROW(loadBuildingSpec("/nonexistent/fenestra/spec.json"), IoError);
}

TEST(SynthSpec, MalformedJsonIsAParseErrorWithTheByte) {
    const std::string m = messageOf<ParseError>("malformed", R"({"width": 10, "depth": )");
    EXPECT_NE(m.find("byte"), std::string::npos) << m;
}

TEST(SynthSpec, WrongTypesAndUnknownFieldsNameTheField) {
    EXPECT_NE(messageOf<ParseError>("type", editedDefault([](auto& j) { j["width"] = "wide"; })).find("field width"),
              std::string::npos);
    EXPECT_NE(messageOf<ParseError>("unknown", editedDefault([](auto& j) { j["widht"] = 3; })).find("widht"),
              std::string::npos);
    EXPECT_NE(messageOf<ParseError>("mode", editedDefault([](auto& j) { j["scanner"]["mode"] = "drone"; }))
                  .find("scanner.mode"),
              std::string::npos);
    EXPECT_NE(messageOf<ParseError>("shape", editedDefault([](auto& j) {
                  j["occluders"] = nlohmann::json::array({{{"shape", "cone"}, {"center", {0, -3, 0}}}});
              })).find("occluders[0].shape"),
              std::string::npos);
    EXPECT_NE(messageOf<ParseError>("nofloors", R"({"width": 10, "depth": 8})").find("floors"), std::string::npos);
    EXPECT_NE(messageOf<ParseError>("winfield", editedDefault([](auto& j) {
                  j["walls"]["front"]["windows"][0]["u"] = nlohmann::json::array();
              })).find("walls.front.windows[0].u"),
              std::string::npos);
}

TEST(SynthSpec, OutOfRangeValuesNameTheField) {
    EXPECT_NE(messageOf<InvalidArgumentError>("floor", editedDefault([](auto& j) { j["floors"][1] = -3.0; }))
                  .find("floors[1]"),
              std::string::npos);
    EXPECT_NE(messageOf<InvalidArgumentError>("outside", editedDefault([](auto& j) {
                  j["walls"]["front"]["windows"][0]["u"] = 23.5;
              })).find("walls.front.windows[0]"),
              std::string::npos);
    const std::string overlap = messageOf<InvalidArgumentError>("overlap", editedDefault([](auto& j) {
        j["walls"]["front"]["windows"][1] = j["walls"]["front"]["windows"][0];
    }));
    EXPECT_NE(overlap.find("overlaps"), std::string::npos) << overlap;
    EXPECT_NE(messageOf<InvalidArgumentError>("grid", editedDefault([](auto& j) {
                  j["walls"]["front"]["grid"]["windowWidth"] = 5.0;
              })).find("walls.front.grid"),
              std::string::npos);
    EXPECT_NE(messageOf<InvalidArgumentError>("depth", editedDefault([](auto& j) {
                  j["walls"]["front"]["doors"][0]["depth"] = 7.0;
              })).find("walls.front.doors[0].depth"),
              std::string::npos);
    EXPECT_NE(messageOf<InvalidArgumentError>("distance", editedDefault([](auto& j) { j["scanner"]["distance"] = 0; }))
                  .find("scanner.distance"),
              std::string::npos);
}
