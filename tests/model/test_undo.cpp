// Undo: one gesture is one step, transactions are all-or-nothing, and any sequence of edits undone
// completely gives back the initial document (and redone, the final one).

#include "model_fixtures.h"

#include "model/commands/split_shape.h"
#include "model/error.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

#include <random>

using namespace fenestra;
using namespace fenestra::test;

namespace {

// One random gesture; returns false if the random choice was refused (that is fine: refused edits
// must leave the document unchanged, which the caller checks).
bool randomEdit(Session& s, std::mt19937& rng) {
    const ShapeTree& tree = s.document().tree();
    std::vector<NodeId> all = tree.subtree(root(s));
    std::uniform_int_distribution<std::size_t> pickNode(0, all.size() - 1);
    std::uniform_real_distribution<double> unit(0.05, 0.95);
    const NodeId n = all[pickNode(rng)];
    const Shape& sh = tree.shape(n);
    const SplitDirection d = rng() % 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
    const std::string before = canonicalDump(s.document());
    const std::size_t steps = s.undoStack().size();
    try {
        switch (rng() % 8) {
            case 0:
            case 1: splitAt(s.undoStack(), n, d, sh.rect.start(d) + unit(rng) * sh.rect.extent(d), s.syncScope()); break;
            case 2:
                if (sh.isLeaf()) return false;
                moveSplitLine(s.undoStack(), n, int(rng() % (sh.children.size() - 1)),
                              sh.rect.start(sh.splitDirection) + unit(rng) * sh.rect.extent(sh.splitDirection), s.syncScope());
                break;
            case 3:
                if (sh.isLeaf()) return false;
                removeSplitLine(s.undoStack(), n, int(rng() % (sh.children.size() - 1)), s.syncScope());
                break;
            case 4: {
                AttributeEdit e;
                e.depth = std::optional<double>(unit(rng) * 10);
                e.semantic = SemanticClass::Window;
                setAttributes(s.undoStack(), {n}, e);
                break;
            }
            case 5: {
                std::vector<NodeId> leaves = tree.leaves(root(s));
                if (leaves.size() < 2) return false;
                std::shuffle(leaves.begin(), leaves.end(), rng);
                leaves.resize(std::min<std::size_t>(leaves.size(), 3));
                s.setActiveSyncGroup(createSyncGroup(s.undoStack(), "sync" + std::to_string(rng()), leaves));
                break;
            }
            case 6: addPolygon(s.undoStack(), n, Polygon{{{0, 0}, {1, 0}, {unit(rng), 1}}}, s.syncScope()); break;
            case 7: createGroup(s.undoStack(), "g" + std::to_string(rng()), {n}); break;
        }
    } catch (const Error&) {
        EXPECT_EQ(canonicalDump(s.document()), before) << "a refused edit changed the document";
        EXPECT_EQ(s.undoStack().size(), steps);
        return false;
    }
    s.pruneSelection();
    return true;
}

}  // namespace

TEST(Undo, RandomEditSequencesUndoToTheInitialAndRedoToTheFinalDocument) {
    for (unsigned seed = 1; seed <= 40; ++seed) {
        Session s = sessionWithFacade();
        std::mt19937 rng(seed);
        const std::string initial = canonicalDump(s.document());
        int applied = 0;
        for (int i = 0; i < 60; ++i) applied += randomEdit(s, rng) ? 1 : 0;
        ASSERT_EQ(s.undoStack().size(), static_cast<std::size_t>(applied)) << "seed " << seed;
        const std::string final = canonicalDump(s.document());
        while (s.undoStack().canUndo()) s.undoStack().undo();
        ASSERT_EQ(canonicalDump(s.document()), initial) << "seed " << seed;
        while (s.undoStack().canRedo()) s.undoStack().redo();
        ASSERT_EQ(canonicalDump(s.document()), final) << "seed " << seed;
    }
}

TEST(Undo, ATransactionThatFailsHalfwayRollsBack) {
    Session s = sessionWithFacade();
    splitAt(s.undoStack(), root(s), SplitDirection::Vertical, 500);
    const NodeId left = child(s, root(s), 0);
    const NodeId right = child(s, root(s), 1);
    const std::string before = canonicalDump(s.document());
    {
        Transaction tx(s.undoStack(), "half");
        tx.add(std::make_unique<SplitShape>(left, SplitDirection::Horizontal, std::vector<double>{100}));
        EXPECT_THROW(tx.add(std::make_unique<SplitShape>(right, SplitDirection::Horizontal, std::vector<double>{5000})), InvalidArgumentError);
    }  // destroyed without commit
    EXPECT_EQ(canonicalDump(s.document()), before);
    EXPECT_EQ(s.undoStack().size(), 1u);
}

TEST(Undo, MemoryCapDropsTheOldestStepsOnly) {
    Session s = sessionWithFacade();
    s.undoStack().setLimits(5, std::size_t(1) << 30);
    for (int i = 0; i < 8; ++i) {
        AttributeEdit e;
        e.depth = std::optional<double>(i);
        setAttributes(s.undoStack(), {root(s)}, e);
    }
    EXPECT_EQ(s.undoStack().size(), 5u);
    EXPECT_EQ(s.undoStack().trimmedCount(), 3u);
    while (s.undoStack().canUndo()) s.undoStack().undo();
    EXPECT_DOUBLE_EQ(*s.document().tree().shape(root(s)).attributes.depth, 2.0);  // steps 0..2 can no longer be undone
    s.undoStack().setLimits(100, 1);  // a byte cap keeps at least the newest step
    EXPECT_GE(s.undoStack().size(), 1u);
}

TEST(Undo, CleanStateFollowsSaveAndHistory) {
    Session s = sessionWithFacade();
    EXPECT_FALSE(s.modified());
    splitAt(s.undoStack(), root(s), SplitDirection::Vertical, 500);
    EXPECT_TRUE(s.modified());
    s.undoStack().markClean();
    s.undoStack().undo();
    EXPECT_TRUE(s.modified());
    s.undoStack().redo();
    EXPECT_FALSE(s.modified());
    EXPECT_EQ(s.undoStack().undoLabel(), "Split");
    EXPECT_THROW(s.undoStack().redo(), InvalidStateError);
}

TEST(Undo, HistoryJump) {
    Session s = sessionWithFacade();
    for (int i = 1; i <= 4; ++i) splitAt(s.undoStack(), s.document().tree().leaves(root(s)).front(), SplitDirection::Vertical, 1000 - 100 * i);
    s.undoStack().jumpTo(1);
    EXPECT_EQ(s.document().tree().size(), 3u);
    s.undoStack().jumpTo(4);
    EXPECT_EQ(s.document().tree().size(), 9u);
    EXPECT_THROW(s.undoStack().jumpTo(9), InvalidArgumentError);
}
