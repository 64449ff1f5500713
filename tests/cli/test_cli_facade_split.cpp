// fenestra-cli facade-split run as a process (FENESTRA_CLI) on the bundled sample (assets/scans, what
// scripts/run.sh splits): the JSON schema of issue 5, the lines against the sample's truth.json within
// 5 cm, both plane segmentations, and bad input (exit code + one line naming the file or flag).

#include "cli_runner.h"

#include "model/atomic_file.h"
#include "model/project_file.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

using namespace fenestra;
using namespace fenestra::test;

namespace {

const std::string kDir = std::string(FENESTRA_SOURCE_DIR) + "/assets/scans";
const std::string kScan = kDir + "/scan.ply";
const std::string kMesh = kDir + "/coarse.obj";

bool isVec3(const nlohmann::json& j) { return j.is_array() && j.size() == 3 && j[0].is_number() && j[1].is_number() && j[2].is_number(); }
glm::dvec3 v3(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }
bool isNumberArray(const nlohmann::json& j) {
    if (!j.is_array()) return false;
    for (const auto& x : j)
        if (!x.is_number()) return false;
    return true;
}

int lineCount(const std::string& s) {
    std::string t = s;
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return t.empty() ? 0 : 1 + static_cast<int>(std::count(t.begin(), t.end(), '\n'));
}

double rmsd(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return a.empty() ? 0.0 : std::sqrt(s / static_cast<double>(a.size()));
}

void checkSchemaAndTruth(const nlohmann::json& j, const std::string& what) {
    ASSERT_TRUE(j.contains("walls") && j["walls"].is_array() && !j["walls"].empty()) << what;
    ASSERT_TRUE(j.contains("ms") && j["ms"].is_object()) << what;
    for (const char* stage : {"segmentation", "mapping", "boundary", "horizontal", "vertical", "confidence", "total"})
        EXPECT_TRUE(j["ms"].contains(stage) && j["ms"][stage].is_number()) << what << ": ms." << stage;
    const nlohmann::json& w = j["walls"][0];
    ASSERT_TRUE(w.contains("frame")) << what;
    for (const char* k : {"origin", "u", "v", "normal"}) ASSERT_TRUE(w["frame"].contains(k) && isVec3(w["frame"][k])) << what << ": frame." << k;
    ASSERT_TRUE(isNumberArray(w["floor_lines"])) << what;
    ASSERT_TRUE(isNumberArray(w["column_lines"])) << what;
    ASSERT_TRUE(w["floors"].is_array()) << what;
    EXPECT_EQ(w["floors"].size(), w["floor_lines"].size() + 1) << what;
    for (const auto& f : w["floors"]) {
        EXPECT_TRUE(f["bottom"].is_number() && f["top"].is_number() && f["confidence"].is_number()) << what;
        EXPECT_LT(f["bottom"].get<double>(), f["top"].get<double>()) << what;
        EXPECT_TRUE(isNumberArray(f["column_lines"])) << what;
        EXPECT_TRUE(f["replicated"].is_boolean()) << what;
        const std::string kind = f["kind"].get<std::string>();
        EXPECT_TRUE(kind == "ground" || kind == "regular" || kind == "top") << what << ": kind " << kind;
    }
    // u along the wall, v up, u × v = normal, all unit.
    const glm::dvec3 u = v3(w["frame"]["u"]), v = v3(w["frame"]["v"]), n = v3(w["frame"]["normal"]);
    EXPECT_NEAR(glm::length(glm::cross(u, v) - n), 0.0, 1e-9) << what;
    EXPECT_NEAR(v.z, 1.0, 1e-9) << what;

    // The lines against the truth: truth wall 0 expressed in our frame through world coordinates.
    const nlohmann::json truth = nlohmann::json::parse(readFile(kDir + "/truth.json"));
    const auto& tw = truth["walls"][0];
    const glm::dvec3 to = v3(tw["origin"]), tu = v3(tw["u"]), tv = v3(tw["v"]), o = v3(w["frame"]["origin"]);
    // Floor truth midway between the rows of openings (the sample's windows are not centred in their
    // floors, so its slab levels lie 0.2 m from the gaps' middles, where F(L_H) has its minima).
    std::vector<std::pair<double, double>> rows, merged;
    for (const char* kind : {"windows", "doors"})
        for (const auto& e : tw[kind]) rows.push_back({e["v"].get<double>(), e["v"].get<double>() + e["height"].get<double>()});
    std::sort(rows.begin(), rows.end());
    for (const auto& r : rows) {
        if (!merged.empty() && r.first <= merged.back().second) merged.back().second = std::max(merged.back().second, r.second);
        else merged.push_back(r);
    }
    std::vector<double> tf, tc;
    for (std::size_t k = 0; k + 1 < merged.size(); ++k) tf.push_back(glm::dot(to + 0.5 * (merged[k].second + merged[k + 1].first) * tv - o, v));
    for (double c : tw["columnLines"]) tc.push_back(glm::dot(to + c * tu - o, u));
    // The leaf tiles (issue 11), in the wall frame: one region here, so they cover the wall rectangle once,
    // and every window and the door of the truth has a tile of its own.
    ASSERT_TRUE(w["tiles"].is_array() && w["regions"].is_array()) << what;
    EXPECT_EQ(w["regions"].size(), 1u) << what;
    double area = 0;
    for (const auto& t : w["tiles"]) area += (t["u1"].get<double>() - t["u0"].get<double>()) * (t["v1"].get<double>() - t["v0"].get<double>());
    EXPECT_NEAR(area, w["width"].get<double>() * w["height"].get<double>(), 1e-6 * area) << what;
    std::vector<int> perTile(w["tiles"].size(), 0);
    int elements = 0;
    for (const char* kind : {"windows", "doors"})
        for (const auto& e : tw[kind]) {
            const glm::dvec3 c = to + (e["u"].get<double>() + 0.5 * e["width"].get<double>()) * tu + (e["v"].get<double>() + 0.5 * e["height"].get<double>()) * tv - o;
            const double cu = glm::dot(c, u), cv = glm::dot(c, v);
            int in = 0;
            for (std::size_t k = 0; k < w["tiles"].size(); ++k) {
                const auto& t = w["tiles"][k];
                if (cu >= t["u0"].get<double>() && cu < t["u1"].get<double>() && cv >= t["v0"].get<double>() && cv < t["v1"].get<double>()) {
                    ++perTile[k];
                    ++in;
                }
            }
            EXPECT_EQ(in, 1) << what << ": " << kind << " at u " << e["u"] << " v " << e["v"] << " in one tile";
            ++elements;
        }
    EXPECT_EQ(elements, 30) << what;
    EXPECT_EQ(*std::max_element(perTile.begin(), perTile.end()), 1) << what << ": no tile holds two elements";
    const auto ff = w["floor_lines"].get<std::vector<double>>(), fc = w["column_lines"].get<std::vector<double>>();
    ASSERT_EQ(ff.size(), tf.size()) << what << ": every floor line of the sample";
    ASSERT_EQ(fc.size(), tc.size()) << what << ": every column line of the sample";
    EXPECT_LT(rmsd(ff, tf), 0.05) << what;
    EXPECT_LT(rmsd(fc, tc), 0.05) << what;
}

}  // namespace

TEST(CliFacadeSplit, BundledSampleMatchesItsTruth) {
    TempDir d;
    for (const char* method : {"", "ransac", "region-growing"}) {
        const std::string what = *method ? method : "default";
        const std::string seg = *method ? std::string(" --segmentation ") + method : "";
        const CliResult r = runCli("facade-split --scan " + kScan + " --mesh " + kMesh + seg + " --json " + d.file("out.json"));
        ASSERT_EQ(r.exitCode, 0) << what << ": " << r.output;
        const nlohmann::json j = nlohmann::json::parse(readFile(d.file("out.json")));
        checkSchemaAndTruth(j, what);
        if (*method) {
            EXPECT_EQ(j["segmentation"], method);
        }
    }
}

TEST(CliFacadeSplit, GroundFloorFlagAndProject) {
    TempDir d;
    const CliResult r = runCli("facade-split --scan " + kScan + " --mesh " + kMesh + " --ground-floor --json " + d.file("o.json") + " --project " +
                               d.file("sub/p.fenestra"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(readFile(d.file("o.json")));
    ASSERT_FALSE(j["walls"].empty());
    EXPECT_EQ(j["walls"][0]["floors"][0]["kind"], "ground");
    EXPECT_FALSE(j["walls"][0]["floors"][0]["replicated"].get<bool>());
    // The project holds one façade per wall, on the wall's raster written beside it, and its floor
    // bands carry what the JSON says: as many bands as floors, one of them the ground floor.
    const auto doc = loadProject(d.file("sub/p.fenestra"));
    ASSERT_EQ(doc->facades().size(), j["walls"].size());
    const Facade& f = doc->facades()[0];
    EXPECT_EQ(std::filesystem::path(f.imagePath).filename(), "p_wall_0.png");
    // The PNG's IHDR (width, height big-endian at bytes 16-23), read here without Fenestra's decoder.
    const std::string png = readFile(f.imagePath);
    ASSERT_GE(png.size(), 24u);
    auto be32 = [&](std::size_t at) {
        return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
               (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
    };
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_EQ(be32(16), static_cast<std::uint32_t>(f.imageWidth));
    EXPECT_EQ(be32(20), static_cast<std::uint32_t>(f.imageHeight));
    int bands = 0, ground = 0;
    doc->tree().forEach([&](const Shape& s) {
        const auto kind = s.attributes.extra.find("kind");
        if (kind == s.attributes.extra.end() || kind->second == "outside" || doc->facadeIndexOf(s.id) != 0) return;
        ++bands;
        if (kind->second == "ground") {
            ++ground;
            EXPECT_EQ(s.attributes.extra.at("replicated"), "false");
        }
    });
    EXPECT_EQ(bands, static_cast<int>(j["walls"][0]["floors"].size()));
    EXPECT_EQ(ground, 1);
}

TEST(CliFacadeSplit, BadInputGivesOneLineAndTheExitCode) {
    TempDir d;
    const std::string out = " --json " + d.file("o.json");
    struct Case {
        std::string args;
        int exitCode;
        std::string mentions;
    };
    const std::vector<Case> cases{
        {"facade-split --scan " + d.file("missing.ply") + out, 3, "missing.ply"},                       // IoError
        {"facade-split --scan " + kScan + " --mesh " + d.file("nomesh.obj") + out, 3, "nomesh.obj"},   // IoError
        {"facade-split --scan " + kScan + " --walls 0" + out, 2, "--walls"},                             // InvalidArgumentError
        {"facade-split --scan " + kScan + " --walls two" + out, 2, "--walls"},
        {"facade-split --scan " + kScan + " --mesh " + kMesh + " --walls 9" + out, 2, "coarse.obj"},   // more walls than faces
        {"facade-split --scan " + kScan + " --h 0" + out, 2, "--h"},
        {"facade-split --scan " + kScan + " --w -1" + out, 2, "--w"},
        {"facade-split --scan " + kScan + " --segmentation hough" + out, 2, "--segmentation"},
    };
    for (const Case& c : cases) {
        const CliResult r = runCli(c.args);
        EXPECT_EQ(r.exitCode, c.exitCode) << c.args << "\n" << r.output;
        EXPECT_EQ(lineCount(r.output), 1) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.mentions), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(std::filesystem::exists(d.file("o.json"))) << c.args;
    }
}
