// fenestra-cli autosplit run as a process (FENESTRA_CLI): the schema of the --json last line, a
// procedural façade's known window rows and columns (make-sample --truth) within 3 px at the
// default (grid mode, k chosen automatically), and the exit codes of bad input.

#include "cli/cli_runner.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

using fenestra::test::runCli;

namespace {

nlohmann::json lastJson(const fenestra::test::CliResult& r) { return nlohmann::json::parse(r.lastLine()); }

std::string readText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A 640×480 procedural façade (3 floors × 4 windows, noise) and its truth.
struct Sample {
    fenestra::test::TempDir dir;
    std::string png, truth;
    Sample() : png(dir.file("facade.png")), truth(dir.file("truth.json")) {
        const auto r = runCli("make-sample " + png + " --width 640 --height 480 --floors 3 --columns 4 --noise 6 --seed 3 --truth " + truth);
        EXPECT_EQ(r.exitCode, 0) << r.output;
    }
};

void expectWithin(const nlohmann::json& found, const nlohmann::json& truth, int tol) {
    ASSERT_EQ(found.size(), truth.size()) << found.dump() << " vs " << truth.dump();
    for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_LE(std::abs(found[i].get<int>() - truth[i].get<int>()), tol) << "line " << i;
}

}  // namespace

TEST(CliAutoSplit, JsonLastLineHasTheDocumentedSchema) {
    Sample s;
    const auto r = runCli("autosplit " + s.png + " --dir h --rect 0,0,640,240 --rect 0,240,640,240 --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = lastJson(r);
    for (const char* key : {"image", "dir", "k", "lambda", "mode", "splits", "labels", "regions", "alternatives", "ms"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["mode"], "grid");
    EXPECT_EQ(j["dir"], "h");
    EXPECT_GE(j["k"].get<int>(), 1);
    ASSERT_EQ(j["regions"].size(), 2u);
    ASSERT_EQ(j["labels"].size(), 2u);
    std::size_t lines = 0;
    for (std::size_t i = 0; i < 2; ++i) {
        const nlohmann::json& reg = j["regions"][i];
        ASSERT_EQ(reg["rect"].size(), 4u);
        EXPECT_EQ(reg["rect"][1].get<int>(), 240 * static_cast<int>(i));
        EXPECT_EQ(reg["labels"].size(), reg["splits"].size() + 1);
        EXPECT_EQ(reg["labels"], j["labels"][i]);
        for (const auto& v : reg["splits"]) {  // strictly inside the region
            EXPECT_GT(v.get<int>(), 240 * static_cast<int>(i));
            EXPECT_LT(v.get<int>(), 240 * static_cast<int>(i + 1));
        }
        lines += reg["splits"].size();
    }
    ASSERT_EQ(j["splits"].size(), lines);
    for (std::size_t i = 1; i < j["splits"].size(); ++i) EXPECT_LT(j["splits"][i - 1].get<int>(), j["splits"][i].get<int>());
    ASSERT_GE(j["alternatives"].size(), 2u) << "the grid mode ranks several alternatives";
    EXPECT_EQ(j["alternatives"][0]["splits"], j["splits"]);
    for (std::size_t i = 0; i < j["alternatives"].size(); ++i) {
        const nlohmann::json& a = j["alternatives"][i];
        EXPECT_TRUE(a["k"].is_number_integer() && a["score"].is_number() && a["description"].is_string() && a["splits"].is_array());
        if (i > 0) EXPECT_LE(j["alternatives"][i - 1]["score"].get<double>(), a["score"].get<double>()) << "ranked best first";
    }
    for (const char* key : {"lowpass", "distances", "clustering", "dp", "total"}) EXPECT_TRUE(j["ms"][key].is_number()) << key;
    EXPECT_GT(j["ms"]["total"].get<double>(), 0.0);
}

// The window edges moved inward by the frame width: where the glass begins (the strongest edge).
nlohmann::json glassEdges(const nlohmann::json& outer, int frame) {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < outer.size(); ++i) out.push_back(outer[i].get<int>() + (i % 2 == 0 ? frame : -frame));
    return out;
}

TEST(CliAutoSplit, DefaultFindsTheProceduralFacadesRowsAndColumnsWithin3px) {
    Sample s;
    const nlohmann::json truth = nlohmann::json::parse(readText(s.truth));
    ASSERT_EQ(truth["rowEdges"].size(), 6u);     // top and bottom of 3 window rows
    ASSERT_EQ(truth["columnEdges"].size(), 8u);  // left and right of 4 window columns
    const int frame = truth["params"]["frameWidth"].get<int>();
    ASSERT_GT(frame, 3);  // so the two edges of a window frame are told apart below
    // The default (grid) snaps each line to the strongest edge nearby: on these façades the
    // frame/glass edge, one frame width inside the window rectangle (docs/autosplit.md).
    const auto h = runCli("autosplit " + s.png + " --dir h --json");
    ASSERT_EQ(h.exitCode, 0) << h.output;
    EXPECT_EQ(lastJson(h)["k"], 2) << "wall and window rows: k = 2 chosen";
    expectWithin(lastJson(h)["splits"], glassEdges(truth["rowEdges"], frame), 3);
    const auto v = runCli("autosplit " + s.png + " --dir v --json");
    ASSERT_EQ(v.exitCode, 0) << v.output;
    expectWithin(lastJson(v)["splits"], glassEdges(truth["columnEdges"], frame), 3);
    // The paper's mode stays selectable and finds the window rectangles' outer edges at its k = 2.
    const auto paper = runCli("autosplit " + s.png + " --dir h --mode paper --k 2 --json");
    ASSERT_EQ(paper.exitCode, 0) << paper.output;
    EXPECT_EQ(lastJson(paper)["mode"], "paper");
    EXPECT_EQ(lastJson(paper)["k"], 2);
    expectWithin(lastJson(paper)["splits"], truth["rowEdges"], 3);
}

TEST(CliAutoSplit, BadInputGivesAClearErrorAndExitCode) {
    Sample s;
    // (arguments, exit code, a word the message must contain)
    const struct {
        std::string args;
        int code;
        std::string says;
    } cases[] = {
        {s.dir.file("nope.png") + " --dir h --json", 3, "nope.png"},  // IoError names the file
        {s.png + " --dir h --rect 1,2,three,4", 2, "--rect"},
        {s.png + " --dir h --rect 600,0,100,100", 2, "not inside"},
        {s.png + " --dir h --k 0", 2, "--k 0"},
        {s.png + " --dir h --mode fancy", 2, "fancy"},
    };
    for (const auto& c : cases) {
        const auto r = runCli("autosplit " + c.args);
        EXPECT_EQ(r.exitCode, c.code) << c.args << ": " << r.output;
        EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << ": " << r.output;
    }
}
