// fenestra-cli run and export, end to end on the bundled sample and on bad input.

#include "cli_runner.h"

#include "model/atomic_file.h"
#include "model/project_file.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace fenestra;
using namespace fenestra::test;
namespace fs = std::filesystem;

namespace {

const std::string kSample = std::string(FENESTRA_SOURCE_DIR) + "/assets/facade_sample.png";

}  // namespace

TEST(CliRun, ScriptBuildsAndSavesAProjectThatExports) {
    TempDir d;
    fs::copy_file(kSample, d.file("facade.png"));
    std::ofstream(d.file("s.txt")) << "open-image facade.png\nsplit 0 dir=h rel=0.5\nset 0/1 depth=-20 class=wall\n";
    const CliResult r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto summary = nlohmann::json::parse(r.lastLine());
    EXPECT_EQ(summary["shapes"], 3);
    EXPECT_EQ(summary["split_ops"], 1);
    EXPECT_TRUE(summary["saved"].get<bool>());
    const auto doc = loadProject(d.file("p.fenestra"));
    EXPECT_EQ(doc->tree().size(), 3u);

    const CliResult e = runCli("export " + d.file("p.fenestra") + " --obj " + d.file("m.obj") + " --labels " + d.file("l.png"));
    ASSERT_EQ(e.exitCode, 0) << e.output;
    EXPECT_TRUE(fs::exists(d.file("m.obj")));
    EXPECT_TRUE(fs::exists(d.file("m.mtl")));
    EXPECT_TRUE(fs::exists(d.file("l.png")));
}

TEST(CliRun, AFailingLineNamesTheScriptAndLineAndSavesNothing) {
    TempDir d;
    fs::copy_file(kSample, d.file("facade.png"));
    std::ofstream(d.file("s.txt")) << "open-image facade.png\n\nsplit 0 dir=h at=99999\n";
    const CliResult r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("s.txt: line 3 (split)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("outside the shape"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d.file("p.fenestra")));
}

TEST(CliRun, BadInputGivesOneLineAndTheDocumentedExitCode) {
    TempDir d;
    std::ofstream(d.file("s.txt")) << "open-image missing.png\n";
    CliResult r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt"));
    EXPECT_EQ(r.exitCode, 3) << r.output;
    EXPECT_NE(r.output.find("missing.png"), std::string::npos) << r.output;

    std::ofstream(d.file("future.fenestra")) << R"({"format": "fenestra-project", "version": 7, "facades": []})";
    r = runCli("export " + d.file("future.fenestra") + " --obj " + d.file("x.obj"));
    EXPECT_EQ(r.exitCode, 5) << r.output;
    EXPECT_NE(r.output.find("future.fenestra"), std::string::npos);

    std::ofstream(d.file("broken.fenestra")) << "{ \"format\": ";
    r = runCli("export " + d.file("broken.fenestra") + " --obj " + d.file("x.obj"));
    EXPECT_EQ(r.exitCode, 4) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
}

TEST(CliRun, TheBundledSampleSessionRuns) {
    TempDir d;
    const CliResult r = runCli("run " + d.file("sample.fenestra") + " " + std::string(FENESTRA_SOURCE_DIR) + "/assets/sample_session.txt --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto doc = loadProject(d.file("sample.fenestra"));
    EXPECT_GT(doc->tree().size(), 50u);
    bool hasSync = false;
    for (const auto& g : doc->groups()) hasSync |= g.sync;
    EXPECT_TRUE(hasSync);
}
