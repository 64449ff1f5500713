// Scan layers and point-state commands: hide / delete / select with undo and redo.
#include "model/commands/point_commands.h"
#include "model/error.h"
#include "model/session.h"

#include <gtest/gtest.h>

#include <memory>

namespace fenestra {
namespace {

ScanLayer makeCloudLayer(std::size_t n) {
    auto cloud = std::make_shared<PointCloud>();
    for (std::size_t i = 0; i < n; ++i) cloud->positions.emplace_back(float(i), 0.f, 0.f);
    ScanLayer l;
    l.name = "line.ply";
    l.cloud = cloud;
    return l;
}

TEST(PointCommands, AddLayerUndoRedo) {
    Session s;
    auto add = std::make_unique<AddScanLayer>(makeCloudLayer(10));
    AddScanLayer* raw = add.get();
    s.undoStack().push(std::move(add));
    const ScanLayerId id = raw->id();
    ASSERT_NE(id, kNoScanLayer);
    EXPECT_EQ(s.document().scans().get(id).pointCount(), 10u);
    s.undoStack().undo();
    EXPECT_EQ(s.document().scans().find(id), nullptr);
    s.undoStack().redo();
    EXPECT_EQ(s.document().scans().get(id).pointCount(), 10u);
}

TEST(PointCommands, HideDeleteUndoRedo) {
    Session s;
    auto add = std::make_unique<AddScanLayer>(makeCloudLayer(100));
    AddScanLayer* raw = add.get();
    s.undoStack().push(std::move(add));
    const ScanLayerId id = raw->id();
    const ScanLayers& scans = s.document().scans();

    s.undoStack().push(std::make_unique<SetPointStates>(id, std::vector<std::uint32_t>{3, 4, 5, 4}, PointStateChange{kPointHidden, 0}, "Hide"));
    EXPECT_EQ(scans.get(id).countWith(kPointHidden), 3u);
    EXPECT_FALSE(scans.get(id).pointVisible(4));
    EXPECT_TRUE(scans.get(id).pointVisible(6));

    // Select 0..9, delete the selection.
    std::vector<std::uint32_t> sel;
    for (std::uint32_t i = 0; i < 10; ++i) sel.push_back(i);
    s.undoStack().push(std::make_unique<SetPointStates>(id, sel, PointStateChange{kPointSelected, 0}, "Select"));
    auto del = SetPointStates::forAll(id, kPointSelected, {kPointDeleted, kPointSelected}, "Delete");
    s.undoStack().push(std::move(del));
    EXPECT_EQ(scans.get(id).countWith(kPointDeleted), 10u);
    EXPECT_EQ(scans.get(id).countWith(kPointSelected), 0u);
    EXPECT_EQ(scans.get(id).state(4), kPointHidden | kPointDeleted);

    s.undoStack().undo();  // delete
    EXPECT_EQ(scans.get(id).countWith(kPointDeleted), 0u);
    EXPECT_EQ(scans.get(id).countWith(kPointSelected), 10u);
    s.undoStack().undo();  // select
    s.undoStack().undo();  // hide
    EXPECT_EQ(scans.get(id).countWith(kPointHidden | kPointSelected | kPointDeleted), 0u);
    s.undoStack().redo();
    s.undoStack().redo();
    s.undoStack().redo();
    EXPECT_EQ(scans.get(id).countWith(kPointDeleted), 10u);
    EXPECT_EQ(scans.get(id).state(4), kPointHidden | kPointDeleted);
    EXPECT_EQ(scans.get(id).state(50), 0);

    // Show all: clears Hidden everywhere, deleted points stay deleted.
    s.undoStack().push(SetPointStates::forAll(id, 0, {0, kPointHidden}, "Show all"));
    EXPECT_EQ(scans.get(id).countWith(kPointHidden), 0u);
    EXPECT_EQ(scans.get(id).countWith(kPointDeleted), 10u);
}

TEST(PointCommands, NoChangeAndBadIndexLeaveNoStep) {
    Session s;
    auto add = std::make_unique<AddScanLayer>(makeCloudLayer(5));
    AddScanLayer* raw = add.get();
    s.undoStack().push(std::move(add));
    const ScanLayerId id = raw->id();
    const std::size_t steps = s.undoStack().size();
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetPointStates>(id, std::vector<std::uint32_t>{}, PointStateChange{kPointHidden, 0}, "Hide")),
                 InvalidStateError);
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetPointStates>(id, std::vector<std::uint32_t>{1, 7}, PointStateChange{kPointHidden, 0}, "Hide")),
                 InvalidArgumentError);
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetPointStates>(id + 5, std::vector<std::uint32_t>{1}, PointStateChange{kPointHidden, 0}, "Hide")),
                 InvalidArgumentError);
    EXPECT_EQ(s.undoStack().size(), steps);
    EXPECT_EQ(s.document().scans().get(id).countWith(0xff), 0u);
}

TEST(PointCommands, RemoveLayerRestoresPositionAndStates) {
    Session s;
    for (int k = 0; k < 3; ++k) s.undoStack().push(std::make_unique<AddScanLayer>(makeCloudLayer(4)));
    const ScanLayerId middle = s.document().scans().all()[1].id;
    s.undoStack().push(std::make_unique<SetPointStates>(middle, std::vector<std::uint32_t>{2}, PointStateChange{kPointHidden, 0}, "Hide"));
    s.undoStack().push(std::make_unique<RemoveScanLayer>(middle));
    EXPECT_EQ(s.document().scans().size(), 2u);
    s.undoStack().undo();
    ASSERT_EQ(s.document().scans().all()[1].id, middle);
    EXPECT_EQ(s.document().scans().all()[1].state(2), kPointHidden);
}

}  // namespace
}  // namespace fenestra
