// Selection modes of Musialski et al. 2012, Section 4.3, Fig. 7.

#include "model_fixtures.h"

#include "model/error.h"
#include "model/selection.h"

#include <gtest/gtest.h>

using namespace fenestra;
using namespace fenestra::test;

namespace {

// Two floors, each auto-split into wall | window | wall | window | wall (cluster labels 0 1 0 1 0).
struct TwoFloors {
    Session s = sessionWithFacade(1000, 800);
    std::vector<NodeId> floors;
    TwoFloors() {
        applyAutoSplit(s.undoStack(), {{root(s), SplitDirection::Horizontal, {100, 400, 500}, {0, 1, 0, 1}}}, 2, "Auto-split");
        const auto rows = s.document().tree().shape(root(s)).children;
        floors = {rows[1], rows[3]};
        std::vector<AutoSplitApplication> cols;
        for (NodeId f : floors) cols.push_back({f, SplitDirection::Vertical, {200, 400, 600, 800}, {0, 1, 0, 1, 0}});
        applyAutoSplit(s.undoStack(), cols, 2, "Auto-split");
    }
    const Document& doc() const { return s.document(); }
};

}  // namespace

TEST(Selection, RepeatedSingleClickClimbsToTheParentThenWraps) {
    TwoFloors t;
    const NodeId window = child(t.s, t.floors[0], 1);
    Selection sel = singleSelect(t.doc(), {}, window);
    EXPECT_EQ(sel, Selection{window});
    sel = singleSelect(t.doc(), sel, window);
    EXPECT_EQ(sel, Selection{t.floors[0]});
    sel = singleSelect(t.doc(), sel, window);
    EXPECT_EQ(sel, Selection{root(t.s)});
    sel = singleSelect(t.doc(), sel, window);
    EXPECT_EQ(sel, Selection{window});
}

TEST(Selection, ToggleExtendsAndReduces) {
    TwoFloors t;
    const NodeId a = child(t.s, t.floors[0], 1);
    const NodeId b = child(t.s, t.floors[1], 3);
    Selection sel = toggleSelect(t.doc(), {}, a);
    sel = toggleSelect(t.doc(), sel, b);
    EXPECT_EQ(sel, (Selection{a, b}));
    sel = toggleSelect(t.doc(), sel, a);
    EXPECT_EQ(sel, Selection{b});
}

TEST(Selection, ClusterSelectClimbsFromSiblingsToCousinsToAll) {
    TwoFloors t;
    const NodeId window = child(t.s, t.floors[0], 1);
    const Selection siblings = clusterSelect(t.doc(), window, 0);
    EXPECT_EQ(siblings, (Selection{child(t.s, t.floors[0], 1), child(t.s, t.floors[0], 3)}));
    const Selection cousins = clusterSelect(t.doc(), window, 1);
    EXPECT_EQ(cousins.size(), 4u);  // the windows of both floors
    for (NodeId n : cousins) EXPECT_EQ(t.doc().tree().shape(n).clusterId, t.doc().tree().shape(window).clusterId);
    EXPECT_EQ(clusterSelect(t.doc(), window, 2).size(), 4u);  // above the root: all of the cluster
    // A manual child of a clustered shape selects through its clustered ancestor.
    EXPECT_THROW(clusterSelect(t.doc(), root(t.s), 0), InvalidArgumentError);
    // Wall rows of the first auto-split and wall columns of the second are different clusters.
    const NodeId wallRow = child(t.s, root(t.s), 0);
    const NodeId wallColumn = child(t.s, t.floors[0], 0);
    EXPECT_NE(t.doc().tree().shape(wallRow).clusterId, t.doc().tree().shape(wallColumn).clusterId);
}

TEST(Selection, ClusterClickRepeatsClimbThroughTheSession) {
    TwoFloors t;
    const NodeId window = child(t.s, t.floors[0], 1);
    EXPECT_EQ(t.s.nextClusterLevel(window), 0);
    EXPECT_EQ(t.s.nextClusterLevel(window), 1);
    EXPECT_EQ(t.s.nextClusterLevel(window), 2);
    EXPECT_EQ(t.s.nextClusterLevel(window), 2);  // stays at "all"
    EXPECT_EQ(t.s.nextClusterLevel(child(t.s, t.floors[1], 1)), 0);
}

TEST(Selection, SyncSelectPicksTheCorrespondingChildInEveryMember) {
    TwoFloors t;
    std::vector<NodeId> windows = clusterSelect(t.doc(), child(t.s, t.floors[0], 1), 1);
    const GroupId g = createSyncGroup(t.s.undoStack(), "win", windows);
    splitAt(t.s.undoStack(), windows[0], SplitDirection::Horizontal, 150, {g});
    const NodeId glass = child(t.s, windows[2], 1);
    const Selection sel = syncSelect(t.doc(), g, glass);
    ASSERT_EQ(sel.size(), 4u);
    for (std::size_t i = 0; i < windows.size(); ++i)
        EXPECT_NE(std::find(sel.begin(), sel.end(), child(t.s, windows[i], 1)), sel.end());
    EXPECT_THROW(syncSelect(t.doc(), g, root(t.s)), InvalidArgumentError);
}

TEST(Selection, GroupAdditionAndSubtraction) {
    TwoFloors t;
    const Selection windows = clusterSelect(t.doc(), child(t.s, t.floors[0], 1), 2);
    const GroupId g = createGroup(t.s.undoStack(), "windows", windows);
    const Selection floor0{child(t.s, t.floors[0], 0), child(t.s, t.floors[0], 1)};
    EXPECT_EQ(addGroupToSelection(t.doc(), floor0, g).size(), 5u);
    EXPECT_EQ(subtractGroupFromSelection(t.doc(), floor0, g), Selection{child(t.s, t.floors[0], 0)});
    subtractFromGroup(t.s.undoStack(), g, {windows[0]});
    EXPECT_EQ(t.doc().group(g).members.size(), 3u);
    addToGroup(t.s.undoStack(), g, {windows[0], windows[1]});
    EXPECT_EQ(t.doc().group(g).members.size(), 4u);
    EXPECT_THROW(subtractFromGroup(t.s.undoStack(), g, windows), InvalidStateError);  // would be empty
}
