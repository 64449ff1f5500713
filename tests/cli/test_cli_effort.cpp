// fenestra-cli effort (Musialski et al. 2012, Section 5.1) on the procedural façade, whose label
// map make-sample --labels writes from the generator's own window rectangles: every mode must
// match all 24 windows, with fewer operations the more coherence tools it may use.

#include "cli_runner.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using fenestra::test::runCli;
using fenestra::test::TempDir;

namespace {

class CliEffort : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_dir = new TempDir();
        const auto r = runCli("make-sample " + s_dir->file("f.png") + " --labels " + s_dir->file("labels.png"));
        ASSERT_EQ(r.exitCode, 0) << r.output;
    }
    static void TearDownTestSuite() {
        delete s_dir;
        s_dir = nullptr;
    }
    static nlohmann::json effort(const std::string& mode) {
        const auto r = runCli("effort " + s_dir->file("f.png") + " --truth " + s_dir->file("labels.png") + " --mode " + mode + " --json");
        EXPECT_EQ(r.exitCode, 0) << r.output;
        return nlohmann::json::parse(r.lastLine());
    }
    static TempDir* s_dir;
};

TempDir* CliEffort::s_dir = nullptr;

}  // namespace

TEST_F(CliEffort, EveryModeMatchesAllWindowsAndCoherenceSavesOperations) {
    const nlohmann::json manual = effort("manual");
    const nlohmann::json cbManual = effort("cb-manual");
    const nlohmann::json cbInteractive = effort("cb-interactive");
    for (const auto* j : {&manual, &cbManual, &cbInteractive}) {
        for (const char* key : {"mode", "split_ops", "selection_ops", "attribute_ops", "shapes", "windows", "windows_matched", "window_iou", "done", "ms"})
            EXPECT_TRUE(j->contains(key)) << key << " missing in " << j->dump();
        EXPECT_EQ((*j)["windows"], 24) << j->dump();
        EXPECT_EQ((*j)["windows_matched"], 24) << j->dump();
        EXPECT_TRUE((*j)["done"].get<bool>()) << j->dump();
        EXPECT_GE((*j)["window_iou"].get<double>(), 0.8) << j->dump();
    }
    // By hand every line lands on a window edge; the automatic split's lines are near them.
    EXPECT_GT(manual["window_iou"].get<double>(), 0.99);
    EXPECT_GT(cbManual["window_iou"].get<double>(), 0.99);
    EXPECT_EQ(manual["mode"], "manual");
    EXPECT_EQ(cbInteractive["mode"], "cb-interactive");
    auto ops = [](const nlohmann::json& j) { return j["split_ops"].get<int>() + j["selection_ops"].get<int>(); };
    // Manual: 2 cuts per floor + 2 per window; no selection.
    EXPECT_EQ(manual["split_ops"], 4 * 2 + 24 * 2) << manual.dump();
    EXPECT_EQ(manual["selection_ops"], 0) << manual.dump();
    // cb-manual: the 8 floor cuts, 4 selection clicks + the sync-group, one floor's 12 window sides.
    EXPECT_EQ(cbManual["split_ops"], 8 + 12) << cbManual.dump();
    EXPECT_EQ(cbManual["selection_ops"], 4 + 1) << cbManual.dump();
    // cb-interactive: the floors by one automatic split (accepted; nothing to select, the façade
    // is already selected), the window floors by one cluster click, made a sync-group, one member
    // clicked and its meta-image split automatically — every floor's columns at once, none to
    // correct. What is left are the floor lines the automatic split puts 5-10 px off the window
    // frames (8 move-line). Measured 2026-12-25: 10 split-ops + 3 selection-ops = 13, 4.3x fewer
    // than manual (15 before the expert used sync-groups; docs/modeling_effort.md). An automatic
    // split or an expert that gets worse fails here.
    EXPECT_EQ(cbInteractive["selection_ops"], 3) << cbInteractive.dump();
    EXPECT_LE(cbInteractive["split_ops"].get<int>(), 10) << cbInteractive.dump();
    EXPECT_LE(ops(cbInteractive), 13) << cbInteractive.dump();
    EXPECT_GE(double(ops(manual)) / ops(cbInteractive), 4.3) << cbInteractive.dump();
    EXPECT_LT(ops(cbInteractive), ops(cbManual)) << cbInteractive.dump();
    EXPECT_LT(ops(cbManual), ops(manual));
}

TEST_F(CliEffort, BadTruthFilesAreClearErrors) {
    const std::string img = s_dir->file("f.png");
    // Missing: I/O error naming the file.
    auto r = runCli("effort " + img + " --truth " + s_dir->file("nope.png") + " --mode manual");
    EXPECT_EQ(r.exitCode, 3) << r.output;
    EXPECT_NE(r.output.find("nope.png"), std::string::npos) << r.output;
    // The photo itself is an RGB PNG: colours, not class ids.
    r = runCli("effort " + img + " --truth " + img + " --mode manual");
    EXPECT_EQ(r.exitCode, 4) << r.output;
    EXPECT_NE(r.output.find("not a label map"), std::string::npos) << r.output;
    // Not an image at all.
    std::ofstream(s_dir->file("text.png")) << "window window window\n";
    r = runCli("effort " + img + " --truth " + s_dir->file("text.png") + " --mode manual");
    EXPECT_EQ(r.exitCode, 4) << r.output;
    EXPECT_NE(r.output.find("text.png"), std::string::npos) << r.output;
    // A label map of another size.
    ASSERT_EQ(runCli("make-sample " + s_dir->file("small.png") + " --width 512 --height 384 --floors 2 --columns 3 --labels " + s_dir->file("small_labels.png")).exitCode, 0);
    r = runCli("effort " + img + " --truth " + s_dir->file("small_labels.png") + " --mode manual");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("512x384"), std::string::npos) << r.output;
    // An unknown mode.
    r = runCli("effort " + img + " --truth " + s_dir->file("labels.png") + " --mode cga");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("cb-interactive"), std::string::npos) << r.output;
}
