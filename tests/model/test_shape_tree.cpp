#include "model_fixtures.h"

#include "model/error.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

using namespace fenestra;
using namespace fenestra::test;

TEST(ShapeTree, SplitMakesChildrenThatTileTheParent) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 300);
    const ShapeTree& t = s.document().tree();
    ASSERT_EQ(t.shape(root(s)).children.size(), 2u);
    EXPECT_EQ(t.shape(child(s, root(s), 0)).rect, (Rect{0, 0, 1000, 300}));
    EXPECT_EQ(t.shape(child(s, root(s), 1)).rect, (Rect{0, 300, 1000, 500}));
    EXPECT_EQ(t.splitPositions(root(s)), std::vector<double>{300});
    EXPECT_EQ(s.document().pathOf(child(s, root(s), 1)), "0/1");
    EXPECT_EQ(s.document().nodeAtPath("0/1"), child(s, root(s), 1));
}

TEST(ShapeTree, SplitIntoKPlusOneChildren) {
    Session s = sessionWithFacade();
    splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.25, 0.5, 0.75}, "Split");
    EXPECT_EQ(s.document().tree().shape(root(s)).children.size(), 4u);
    EXPECT_EQ(s.document().tree().splitPositions(root(s)), (std::vector<double>{250, 500, 750}));
}

TEST(ShapeTree, BadSplitsAreRefusedAndChangeNothing) {
    Session s = sessionWithFacade();
    const std::string before = canonicalDump(s.document());
    EXPECT_THROW(splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 800), InvalidArgumentError);  // on the border
    EXPECT_THROW(splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, -5), InvalidArgumentError);
    EXPECT_THROW(splitAt(s.undoStack(), root(s), SplitDirection::Vertical, 1e9), InvalidArgumentError);
    EXPECT_THROW(splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.5, 0.5}, "x"), InvalidArgumentError);  // empty child
    EXPECT_THROW(splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.7, 0.3}, "x"), InvalidArgumentError);
    EXPECT_EQ(canonicalDump(s.document()), before);
    EXPECT_EQ(s.undoStack().size(), 0u);
}

TEST(ShapeTree, SplittingAnInnerShapeIsRefused) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 300);
    EXPECT_THROW(splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 100), InvalidArgumentError);
}

TEST(ShapeTree, DeepestAtAndPaths) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 300);
    splitAt(s.undoStack(), child(s, root(s), 1), SplitDirection::Vertical, 600);
    const NodeId hit = s.document().tree().deepestAt(root(s), {700, 500});
    EXPECT_EQ(s.document().pathOf(hit), "0/1/1");
    EXPECT_EQ(s.document().tree().deepestAt(root(s), {1000, 10}), kNoNode);  // half-open border
    EXPECT_THROW(s.document().nodeAtPath("0/5"), InvalidArgumentError);
    EXPECT_THROW(s.document().nodeAtPath("1"), InvalidArgumentError);
    EXPECT_THROW(s.document().nodeAtPath("0/x"), InvalidArgumentError);
}

TEST(ShapeTree, MovingALineRescalesBothSubtreesProportionally) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 400);
    const NodeId top = child(s, root(s), 0);
    splitAt(s.undoStack(), top, SplitDirection::Horizontal, 100);  // top: 0..100 | 100..400
    moveSplitLine(s.undoStack(), root(s), 0, 200);
    const ShapeTree& t = s.document().tree();
    EXPECT_DOUBLE_EQ(t.shape(child(s, top, 0)).rect.h, 50.0);  // a quarter of the top, as before
    EXPECT_DOUBLE_EQ(t.shape(child(s, top, 1)).rect.y, 50.0);
    EXPECT_DOUBLE_EQ(t.shape(child(s, root(s), 1)).rect.y, 200.0);
    EXPECT_DOUBLE_EQ(t.shape(child(s, root(s), 1)).rect.h, 600.0);
    EXPECT_THROW(moveSplitLine(s.undoStack(), root(s), 0, 0), InvalidArgumentError);
    EXPECT_THROW(moveSplitLine(s.undoStack(), root(s), 0, 800), InvalidArgumentError);
    EXPECT_THROW(moveSplitLine(s.undoStack(), root(s), 1, 300), InvalidArgumentError);
    s.undoStack().undo();
    EXPECT_DOUBLE_EQ(t.shape(child(s, top, 0)).rect.h, 100.0);
}

TEST(ShapeTree, RemovingALineMergesChildrenAndDropsTheirSubtrees) {
    Session s = sessionWithFacade();
    splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.25, 0.5}, "Split");
    const NodeId a = child(s, root(s), 0);
    const NodeId b = child(s, root(s), 1);
    splitAt(s.undoStack(), b, SplitDirection::Horizontal, 400);
    const GroupId g = createGroup(s.undoStack(), "g", {b, child(s, b, 0)});
    const std::string before = canonicalDump(s.document());

    removeSplitLine(s.undoStack(), root(s), 0);
    const ShapeTree& t = s.document().tree();
    ASSERT_EQ(t.shape(root(s)).children.size(), 2u);
    EXPECT_EQ(child(s, root(s), 0), a);  // the first child survives, enlarged
    EXPECT_EQ(t.shape(a).rect, (Rect{0, 0, 500, 800}));
    EXPECT_TRUE(t.shape(a).isLeaf());
    EXPECT_FALSE(t.contains(b));
    // The removed shapes left the group; the group is now empty but kept until the user deletes it.
    EXPECT_TRUE(s.document().group(g).members.empty());

    s.undoStack().undo();
    EXPECT_EQ(canonicalDump(s.document()), before);
}

TEST(ShapeTree, RemovingTheLastLineMakesTheShapeALeafAgain) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Vertical, 300);
    removeSplitLine(s.undoStack(), root(s), 0);
    EXPECT_TRUE(s.document().tree().shape(root(s)).isLeaf());
    EXPECT_EQ(s.document().tree().size(), 1u);
    EXPECT_THROW(removeSplitLine(s.undoStack(), root(s), 0), InvalidArgumentError);
}

TEST(ShapeTree, AttributesInheritFromAncestors) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 300);
    AttributeEdit e;
    e.depth = std::optional<double>(-12.0);
    e.semantic = SemanticClass::Window;
    setAttributes(s.undoStack(), {root(s)}, e);
    const NodeId c = child(s, root(s), 1);
    EXPECT_DOUBLE_EQ(s.document().tree().effectiveDepth(c), -12.0);
    EXPECT_EQ(s.document().tree().effectiveSemantic(c), SemanticClass::Window);
    AttributeEdit own;
    own.depth = std::optional<double>(3.0);
    setAttributes(s.undoStack(), {c}, own);
    EXPECT_DOUBLE_EQ(s.document().tree().effectiveDepth(c), 3.0);
    AttributeEdit bad;
    bad.depth = std::optional<double>(std::numeric_limits<double>::quiet_NaN());
    EXPECT_THROW(setAttributes(s.undoStack(), {c}, bad), InvalidArgumentError);
    EXPECT_DOUBLE_EQ(s.document().tree().effectiveDepth(c), 3.0);
}

TEST(ShapeTree, PolygonsLiveAtLeavesInRelativeCoordinates) {
    Session s = sessionWithFacade();
    const Polygon tri{{{0, 0}, {1, 0}, {0.5, 1}}};
    addPolygon(s.undoStack(), root(s), tri);
    EXPECT_EQ(s.document().tree().shape(root(s)).polygons.size(), 1u);
    EXPECT_THROW(addPolygon(s.undoStack(), root(s), Polygon{{{0, 0}, {1, 0}}}), InvalidArgumentError);
    EXPECT_THROW(addPolygon(s.undoStack(), root(s), Polygon{{{0, 0}, {2, 0}, {0, 1}}}), InvalidArgumentError);
    splitAt(s.undoStack(), root(s), SplitDirection::Horizontal, 300);
    EXPECT_THROW(addPolygon(s.undoStack(), root(s), tri), InvalidArgumentError);  // not a leaf any more
    EXPECT_THROW(removePolygon(s.undoStack(), child(s, root(s), 0), 0), InvalidArgumentError);
}
