// Scan layers survive a project save and load: the file is named, the point edits are kept.

#include "io/scan_layer_io.h"

#include "common/temp_dir.h"
#include "io/point_cloud_io.h"
#include "model/commands/point_commands.h"
#include "model/project_file.h"
#include "model/undo_stack.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace fenestra;
using fenestra::test::TempDir;

namespace {

PointCloud line(std::size_t n) {
    PointCloud c;
    for (std::size_t i = 0; i < n; ++i) c.positions.push_back({float(i), 0.0f, 0.0f});
    return c;
}

// A layer read from `path` with every point in the default state, already added to `doc`'s ids.
ScanLayer layerFromFile(Document& doc, const std::string& path) {
    ScanLayer layer;
    layer.id = doc.scans().allocateId();
    layer.name = "scan.ply";
    layer.sourcePath = path;
    layer.cloud = std::make_shared<const PointCloud>(readPointCloud(path));
    layer.ensureStates();
    return layer;
}

}  // namespace

TEST(ScanLayerIo, PointEditsSurviveSaveAndLoad) {
    TempDir d;
    writePointCloud(d.file("scan.ply"), line(100));
    Document doc;
    ScanLayer layer = layerFromFile(doc, d.file("scan.ply"));
    for (int i = 10; i < 20; ++i) layer.pointStates[i] = kPointDeleted;
    for (int i = 15; i < 30; ++i) layer.pointStates[i] |= kPointHidden;
    layer.pointStates[50] = kPointSelected;  // view state: not kept
    layer.visible = false;
    doc.scans().add(layer);
    saveProject(doc, d.file("p.fenestra"));

    auto loaded = loadProject(d.file("p.fenestra"));
    ASSERT_EQ(loaded->scans().pending().size(), 1u);
    EXPECT_TRUE(loaded->scans().empty());
    EXPECT_EQ(loaded->scans().pending()[0].deletedRanges, (std::vector<std::uint32_t>{10, 20}));
    EXPECT_EQ(loaded->scans().pending()[0].hiddenRanges, (std::vector<std::uint32_t>{15, 30}));
    EXPECT_TRUE(resolveScanLayers(*loaded).empty());
    ASSERT_EQ(loaded->scans().size(), 1u);
    const ScanLayer& back = loaded->scans().all()[0];
    EXPECT_FALSE(back.visible);
    EXPECT_EQ(back.sourcePath, d.file("scan.ply"));
    for (std::size_t i = 0; i < 100; ++i) {
        const std::uint8_t expected = static_cast<std::uint8_t>(layer.pointStates[i] & (kPointDeleted | kPointHidden));
        EXPECT_EQ(back.state(i), expected) << i;
    }
}

TEST(ScanLayerIo, AMissingScanIsReportedAndSavedBackUnchanged) {
    TempDir d;
    writePointCloud(d.file("scan.ply"), line(10));
    Document doc;
    ScanLayer layer = layerFromFile(doc, d.file("scan.ply"));
    layer.pointStates[3] = kPointDeleted;
    doc.scans().add(layer);
    saveProject(doc, d.file("p.fenestra"));
    std::filesystem::rename(d.file("scan.ply"), d.file("moved.ply"));

    auto loaded = loadProject(d.file("p.fenestra"));
    const auto problems = resolveScanLayers(*loaded);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find("scan.ply"), std::string::npos) << problems[0];
    saveProject(*loaded, d.file("q.fenestra"));  // e.g. fenestra-cli run, which never loads scans
    auto again = loadProject(d.file("q.fenestra"));
    ASSERT_EQ(again->scans().pending().size(), 1u);
    EXPECT_EQ(again->scans().pending()[0].deletedRanges, (std::vector<std::uint32_t>{3, 4}));
}

TEST(ScanLayerIo, AScanThatShrankIsRefusedWithAMessage) {
    TempDir d;
    writePointCloud(d.file("scan.ply"), line(50));
    Document doc;
    ScanLayer layer = layerFromFile(doc, d.file("scan.ply"));
    layer.pointStates[40] = kPointDeleted;
    doc.scans().add(layer);
    saveProject(doc, d.file("p.fenestra"));
    writePointCloud(d.file("scan.ply"), line(20));
    auto loaded = loadProject(d.file("p.fenestra"));
    const auto problems = resolveScanLayers(*loaded);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].find("changed since the project was saved"), std::string::npos) << problems[0];
    EXPECT_TRUE(loaded->scans().empty());
}

TEST(ScanLayerIo, ExportLeavesOutDeletedPointsAndKeepsHiddenOnes) {
    TempDir d;
    ScanLayer layer;
    layer.id = 1;
    PointCloud c = line(10);
    c.intensity.assign(10, 0.5f);
    c.scalars.push_back({"class", std::vector<float>(10, 2.0f)});
    layer.cloud = std::make_shared<const PointCloud>(c);
    layer.ensureStates();
    layer.pointStates[2] = kPointDeleted;
    layer.pointStates[3] = kPointHidden;
    const PointCloud kept = pointsWithoutDeleted(layer);
    ASSERT_EQ(kept.size(), 9u);
    EXPECT_EQ(kept.positions[2].x, 3.0f);  // point 2 is gone, the hidden point 3 stays
    EXPECT_EQ(kept.intensity.size(), 9u);
    ASSERT_EQ(kept.scalars.size(), 1u);
    EXPECT_EQ(kept.scalars[0].values.size(), 9u);
    writePointCloud(d.file("kept.ply"), kept);
    EXPECT_EQ(readPointCloud(d.file("kept.ply")).size(), 9u);
}
