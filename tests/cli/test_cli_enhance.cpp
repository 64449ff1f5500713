// fenestra-cli enhance run as a process (FENESTRA_CLI) on the bundled sample scan
// (assets/scans: windows 1.4 × 1.8 m recessed 0.25 m, shop windows 2.6 × 2.4 m recessed 0.15 m):
// the report's schema, a closed and consistently oriented output mesh (checked here by parsing the
// OBJ, independently of the binary's own checkMesh), stage times printed, and exit codes with
// one-line messages for bad input.

#include "cli/cli_runner.h"
#include "common/obj_reader.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using fenestra::test::runCli;
using fenestra::test::TempDir;

namespace {

const std::string kSource = FENESTRA_SOURCE_DIR;
const std::string kScan = kSource + "/assets/scans/scan.ply";
const std::string kMesh = kSource + "/assets/scans/coarse.obj";

// Templates matching the sample's windows (the paper's Table 1 templates in assets/templates are
// sized for the paper's buildings, not for this synthetic one).
void writeRect(const std::string& path, double w, double h, const std::string& code) {
    std::ofstream(path) << "OFFC\n4 1 4\n0 0 0\n" << w << " 0 0\n" << w << " " << h << " 0\n0 " << h << " 0\n4 0 1 2 3 \"" << code << "\"\n";
}

using Obj = fenestra::test::ObjFile<std::array<double, 3>>;

// Closed and consistently oriented: every directed edge appears once and its reverse once.
std::pair<std::size_t, std::size_t> openAndMisoriented(const Obj& o) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const auto& f : o.faces)
        for (std::size_t i = 0; i < f.size(); ++i) ++directed[{f[i], f[(i + 1) % f.size()]}];
    std::size_t open = 0, mis = 0;
    for (const auto& [e, n] : directed) {
        if (n > 1) ++mis;
        if (!directed.count({e.second, e.first})) ++open;
    }
    return {open, mis};
}

}  // namespace

TEST(CliEnhance, SampleScanGivesAClosedDetailedMeshAndAReport) {
    TempDir d;
    writeRect(d.file("window.offc"), 1.4, 1.8, "{-(0.25/0)$}");
    writeRect(d.file("shop.offc"), 2.6, 2.4, "{-(0.15/0)$}");
    const auto r = runCli("enhance --scan " + kScan + " --mesh " + kMesh + " --templates " + d.file("window.offc") + "," + d.file("shop.offc") +
                          " --out " + d.file("detailed.obj") + " --json " + d.file("report.json"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (const char* s : {"map", "split", "fit", "sculpt", "total", "enhance: split"}) EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;

    std::ifstream in(d.file("report.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const char* s : {"map", "split", "fit", "sculpt", "check", "total"}) {
        ASSERT_TRUE(j["stages"].contains(s)) << s;
        EXPECT_GE(j["stages"][s].get<double>(), 0.0);
    }
    EXPECT_EQ(j["templates"], nlohmann::json::array({"window", "shop"}));
    ASSERT_EQ(j["walls"].size(), 1u);
    const auto& w = j["walls"][0];
    for (const char* k : {"origin", "u", "v", "normal", "width", "height"}) EXPECT_TRUE(w["frame"].contains(k)) << k;
    ASSERT_GE(w["placements"].size(), 10u) << "the sample's front wall has 28 windows, a quarter of them occluded";
    std::size_t windows = 0;
    for (const auto& p : w["placements"]) {
        for (const char* k : {"floor", "column", "template", "offset", "score", "replicated"}) EXPECT_TRUE(p.contains(k)) << k;
        EXPECT_EQ(p["offset"].size(), 2u);
        windows += p["template"] == "window";
    }
    EXPECT_GE(windows, w["placements"].size() / 2) << "most openings of the sample are 1.4 × 1.8 m windows";
    EXPECT_TRUE(j["mesh"]["ok"].get<bool>()) << j["mesh"].dump();
    EXPECT_EQ(j["mesh"]["self_intersections"], 0);
    EXPECT_EQ(j["elements"], w["placements"].size());

    // The paper's exact path (Nef polyhedra) gives the same solid.
    const auto ex = runCli("enhance --scan " + kScan + " --mesh " + kMesh + " --templates " + d.file("window.offc") + "," + d.file("shop.offc") +
                           " --exact --out " + d.file("exact.off") + " --json " + d.file("exact.json"));
    ASSERT_EQ(ex.exitCode, 0) << ex.output;
    std::ifstream exIn(d.file("exact.json"));
    const nlohmann::json je = nlohmann::json::parse(exIn);
    EXPECT_NE(je["sculpt"]["path"].get<std::string>().find("nef"), std::string::npos) << je["sculpt"].dump();
    EXPECT_NEAR(je["mesh"]["volume"].get<double>(), j["mesh"]["volume"].get<double>(), 1e-6 * j["mesh"]["volume"].get<double>());
    EXPECT_TRUE(je["mesh"]["ok"].get<bool>());

    const Obj obj = fenestra::test::readObj<std::array<double, 3>>(d.file("detailed.obj"));
    ASSERT_GT(obj.faces.size(), 6u) << "more than the coarse box";
    const auto [open, mis] = openAndMisoriented(obj);
    EXPECT_EQ(open, 0u) << "closed";
    EXPECT_EQ(mis, 0u) << "consistently oriented";
}

TEST(CliEnhance, BadTemplatesAndOutputsGiveExitCodesAndNamedMessages) {
    TempDir d;
    writeRect(d.file("window.offc"), 1.4, 1.8, "{-(0.25/0)$}");
    writeRect(d.file("broken.offc"), 1.4, 1.8, "{-(0.25/0)x}");
    const std::string base = "enhance --scan " + kScan + " --mesh " + kMesh + " --out " + d.file("o.obj") + " --templates ";

    auto missing = runCli(base + d.file("window.offc") + "," + d.file("nope.offc"));
    EXPECT_EQ(missing.exitCode, 3) << missing.output;  // IoError
    EXPECT_NE(missing.lastLine().find("nope.offc"), std::string::npos) << missing.output;

    auto broken = runCli(base + d.file("broken.offc"));
    EXPECT_EQ(broken.exitCode, 4) << broken.output;  // ParseError
    const std::string m = broken.lastLine();
    EXPECT_NE(m.find("broken.offc"), std::string::npos) << m;
    EXPECT_NE(m.find("line 7"), std::string::npos) << m;
    EXPECT_NE(m.find("column"), std::string::npos) << m;

    auto badOut = runCli("enhance --scan " + kScan + " --templates " + d.file("window.offc") + " --out " + d.file("o.stl"));
    EXPECT_EQ(badOut.exitCode, 2) << badOut.output;  // InvalidArgumentError
    EXPECT_NE(badOut.lastLine().find("o.stl"), std::string::npos) << badOut.output;

    auto noScan = runCli("enhance --scan " + d.file("none.ply") + " --templates " + d.file("window.offc") + " --out " + d.file("o.obj"));
    EXPECT_EQ(noScan.exitCode, 3) << noScan.output;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.obj")));
}

TEST(CliEnhance, RunScriptsCanLoadAndAssignTemplates) {
    // `fenestra-cli run` shares the template actions' file access installed by cmd_enhance.cpp.
    TempDir d;
    writeRect(d.file("window.offc"), 1.4, 1.8, "{-(0.25/0)$}");
    std::filesystem::copy_file(kSource + "/assets/facade_sample.png", d.file("facade.png"));
    std::ofstream(d.file("s.txt")) << "open-image facade.png\ntemplate-load window.offc\ntemplate-assign 0 template=window weight=1.5\nsave\n";
    const auto r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    std::ifstream in(d.file("p.fenestra"));
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["version"], 2);
    EXPECT_EQ(j["templates"][0]["name"], "window");
    EXPECT_EQ(j["facades"][0]["root"]["attributes"]["template"]["weight"], 1.5);
}
