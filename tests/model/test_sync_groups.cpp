// Sync-group rules of Musialski et al. 2012, Section 4.2 and Fig. 4.

#include "model_fixtures.h"

#include "model/error.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

using namespace fenestra;
using namespace fenestra::test;

namespace {

// Three windows of different widths side by side: 0..200, 200..500, 500..1000 (a floor of tiles).
struct Windows {
    Session s = sessionWithFacade();
    std::vector<NodeId> tiles;
    GroupId sync = kNoGroup;
    Windows() {
        splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.2, 0.5}, "Split");
        tiles = s.document().tree().shape(root(s)).children;
        sync = createSyncGroup(s.undoStack(), "windows", tiles);
    }
    const ShapeTree& tree() const { return s.document().tree(); }
};

}  // namespace

TEST(SyncGroup, OnlyDistinctLeavesCanBeGrouped) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Vertical, 500);
    const NodeId a = child(s, root(s), 0);
    const NodeId b = child(s, root(s), 1);
    EXPECT_THROW(createSyncGroup(s.undoStack(), "x", {root(s), a}), InvalidArgumentError);  // root is not a leaf (overlap)
    EXPECT_THROW(createSyncGroup(s.undoStack(), "x", {a, a}), InvalidArgumentError);
    EXPECT_THROW(createSyncGroup(s.undoStack(), "x", {a}), InvalidArgumentError);
    EXPECT_THROW(createSyncGroup(s.undoStack(), "x", {}), InvalidArgumentError);
    EXPECT_TRUE(s.document().groups().empty());
    createSyncGroup(s.undoStack(), "x", {a, b});
    EXPECT_THROW(createSyncGroup(s.undoStack(), "x", {a, b}), InvalidArgumentError);  // name taken
}

TEST(SyncGroup, SyncSplitActsOnEveryMemberAtTheRelativePosition) {
    Windows w;
    // Click at 30% of the width of the middle window (x = 200 + 0.3 * 300 = 290).
    const std::size_t steps = w.s.undoStack().size();
    splitAt(w.s.undoStack(), w.tiles[1], SplitDirection::Vertical, 290, {w.sync});
    EXPECT_EQ(w.s.undoStack().size(), steps + 1);  // one step for all three
    EXPECT_DOUBLE_EQ(w.tree().splitPositions(w.tiles[0])[0], 60.0);
    EXPECT_DOUBLE_EQ(w.tree().splitPositions(w.tiles[1])[0], 290.0);
    EXPECT_DOUBLE_EQ(w.tree().splitPositions(w.tiles[2])[0], 650.0);
    // Deeper: a sync split of a child propagates to the corresponding children.
    splitAt(w.s.undoStack(), child(w.s, w.tiles[2], 1), SplitDirection::Horizontal, 200, {w.sync});
    for (NodeId t : w.tiles) EXPECT_EQ(w.tree().shape(child(w.s, t, 1)).children.size(), 2u);
    EXPECT_TRUE(w.s.document().findGroup(w.sync));
}

TEST(SyncGroup, SyncMoveAndRemoveKeepTheMembersInStep) {
    Windows w;
    splitAt(w.s.undoStack(), w.tiles[0], SplitDirection::Horizontal, 400, {w.sync});
    moveSplitLine(w.s.undoStack(), w.tiles[0], 0, 200, {w.sync});  // 25% of the height
    for (NodeId t : w.tiles) EXPECT_DOUBLE_EQ(w.tree().splitPositions(t)[0], 200.0);
    removeSplitLine(w.s.undoStack(), w.tiles[2], 0, {w.sync});
    for (NodeId t : w.tiles) EXPECT_TRUE(w.tree().shape(t).isLeaf());
    EXPECT_TRUE(w.s.document().findGroup(w.sync));
}

TEST(SyncGroup, IndividualEditKeepingTopologyKeepsTheGroup) {  // Fig. 4 (a), Fig. 6
    Windows w;
    splitAt(w.s.undoStack(), w.tiles[0], SplitDirection::Horizontal, 400, {w.sync});
    moveSplitLine(w.s.undoStack(), w.tiles[1], 0, 100);  // adjust one window individually
    EXPECT_TRUE(w.s.document().findGroup(w.sync));
    EXPECT_DOUBLE_EQ(w.tree().splitPositions(w.tiles[1])[0], 100.0);
    EXPECT_DOUBLE_EQ(w.tree().splitPositions(w.tiles[0])[0], 400.0);
}

TEST(SyncGroup, IndividualEditBreakingTopologyReleasesTheGroup) {  // Fig. 4 (b)
    Windows w;
    splitAt(w.s.undoStack(), w.tiles[0], SplitDirection::Horizontal, 400);  // only the first one
    EXPECT_FALSE(w.s.document().findGroup(w.sync));
    w.s.undoStack().undo();  // one step brings back the split-free tile AND the group
    EXPECT_TRUE(w.s.document().findGroup(w.sync));
    EXPECT_TRUE(w.tree().shape(w.tiles[0]).isLeaf());
}

TEST(SyncGroup, RemovingAMembersParentLineReleasesAGroupLeftTooSmall) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Vertical, 500);
    const auto tiles = s.document().tree().shape(root(s)).children;
    const GroupId g = createSyncGroup(s.undoStack(), "pair", tiles);
    removeSplitLine(s.undoStack(), root(s), 0);  // both members disappear
    EXPECT_FALSE(s.document().findGroup(g));
    s.undoStack().undo();
    EXPECT_TRUE(s.document().findGroup(g));
    EXPECT_EQ(s.document().group(g).members, tiles);
}

TEST(SyncGroup, PolygonsAreEditedInSync) {
    Windows w;
    const Polygon arch{{{0, 1}, {0, 0.3}, {0.5, 0}, {1, 0.3}, {1, 1}}};
    addPolygon(w.s.undoStack(), w.tiles[1], arch, {w.sync});
    for (NodeId t : w.tiles) ASSERT_EQ(w.tree().shape(t).polygons.size(), 1u);
    Polygon lower = arch;
    lower.points[2].y = 0.1;
    setPolygon(w.s.undoStack(), w.tiles[0], 0, lower, {w.sync});
    for (NodeId t : w.tiles) EXPECT_EQ(w.tree().shape(t).polygons[0], lower);
    removePolygon(w.s.undoStack(), w.tiles[2], 0, {w.sync});
    for (NodeId t : w.tiles) EXPECT_TRUE(w.tree().shape(t).polygons.empty());
}

TEST(SyncGroup, EditOutsideTheMembersIsIndividual) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 400);
    const NodeId top = child(s, root(s), 0);
    splitAt(s.undoStack(), top, SplitDirection::Vertical, 500);
    const GroupId g = createSyncGroup(s.undoStack(), "top", s.document().tree().shape(top).children);
    splitAt(s.undoStack(), child(s, root(s), 1), SplitDirection::Vertical, 300, {g});
    EXPECT_EQ(s.document().tree().shape(child(s, root(s), 1)).children.size(), 2u);
    EXPECT_TRUE(s.document().findGroup(g));
}
