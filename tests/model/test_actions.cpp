#include "model_fixtures.h"

#include "model/actions/script.h"
#include "model/error.h"
#include "model/project_file.h"

#include <gtest/gtest.h>

using namespace fenestra;
using namespace fenestra::test;

namespace {
ActionRegistry modelRegistry() {
    ActionRegistry r;
    registerModelActions(r);
    return r;
}
}  // namespace

TEST(Script, ParsesWordsQuotesNamedArgumentsAndComments) {
    const auto lines = parseScript("# comment\n\nsplit 0 dir=h at=10   # trailing\nopen \"my project.fenestra\"\r\n", "s.txt", "/base");
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0].number, 3);
    EXPECT_EQ(lines[0].action, "split");
    EXPECT_EQ(lines[0].args.positional, std::vector<std::string>{"0"});
    EXPECT_EQ(lines[0].args.named.at("at"), "10");
    EXPECT_EQ(lines[1].args.positional[0], "my project.fenestra");
    EXPECT_EQ(lines[1].args.filePath(lines[1].args.positional[0]), "/base/my project.fenestra");
    try {
        parseScript("select 0\nopen \"broken\n", "s.txt", "");
        FAIL();
    } catch (const ParseError& e) {
        EXPECT_NE(std::string(e.what()).find("s.txt: line 2, column 6"), std::string::npos) << e.what();
    }
}

TEST(Script, RunsThroughTheRegistryAndCountsOperations) {
    Session s = sessionWithFacade();
    const ActionRegistry r = modelRegistry();
    const auto lines = parseScript(
        "split 0 dir=h at=400\n"
        "split 0/0 dir=v rel=0.25,0.5,0.75\n"
        "select 0/0/0 0/0/1 0/0/2 0/0/3\n"
        "sync-group-create name=tiles\n"
        "split 0/0/1 dir=h at=200\n"       // synchronized: every tile
        "set 0/0/2 depth=-5 class=window\n"
        "undo\n"
        "redo\n",
        "s.txt", "");
    runScript(r, s, lines, "s.txt");
    const ShapeTree& t = s.document().tree();
    for (int i = 0; i < 4; ++i) EXPECT_EQ(t.shape(s.document().nodeAtPath("0/0/" + std::to_string(i))).children.size(), 2u);
    EXPECT_DOUBLE_EQ(t.effectiveDepth(s.document().nodeAtPath("0/0/2/1")), -5.0);
    const OperationLog& log = s.document().log();
    EXPECT_EQ(log.splitOps, 3);
    EXPECT_EQ(log.selectionOps, 2);
    EXPECT_EQ(log.attributeOps, 1);
    EXPECT_EQ(log.undoOps, 2);
}

TEST(Script, AFailingLineNamesTheFileAndLineAndKeepsEarlierLines) {
    Session s = sessionWithFacade();
    const ActionRegistry r = modelRegistry();
    const auto lines = parseScript("split 0 dir=h at=400\nsplit 0/1 dir=h at=9999\nsplit 0/0 dir=v at=10\n", "edit.txt", "");
    try {
        runScript(r, s, lines, "edit.txt");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
        EXPECT_NE(std::string(e.what()).find("edit.txt: line 2 (split)"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.undoStack().size(), 1u);
}

TEST(Actions, RefuseWhatDoesNotApplyWithAClearMessage) {
    Session s = sessionWithFacade();
    const ActionRegistry r = modelRegistry();
    ActionArgs none;
    EXPECT_THROW(r.run(s, "no-such-action", none), InvalidArgumentError);
    EXPECT_THROW(r.run(s, "undo", none), InvalidStateError);
    ActionArgs group;
    group.named["name"] = "empty";
    EXPECT_THROW(r.run(s, "group-create", group), InvalidStateError);  // empty selection
    ActionArgs split;
    split.named["dir"] = "x";
    split.named["at"] = "3";
    split.positional = {"0"};
    EXPECT_THROW(r.run(s, "split", split), InvalidArgumentError);
    EXPECT_EQ(s.undoStack().size(), 0u);
}

TEST(Actions, ClickFollowsThePapersSelectionSemantics) {
    Session s = sessionWithFacade();
    const ActionRegistry r = modelRegistry();
    runScript(r, s, parseScript("split 0 dir=h at=400\nsplit 0/1 dir=v at=500\n", "s", ""), "s");
    ActionArgs click;
    click.named = {{"x", "700"}, {"y", "600"}};
    r.run(s, "click", click);
    EXPECT_EQ(s.document().pathOf(s.selection().at(0)), "0/1/1");
    r.run(s, "click", click);
    EXPECT_EQ(s.document().pathOf(s.selection().at(0)), "0/1");
    click.named["mode"] = "toggle";
    click.named["y"] = "100";
    r.run(s, "click", click);
    EXPECT_EQ(s.selection().size(), 2u);
}

TEST(OperationLog, ModelingTimeCapsIdleGaps) {
    OperationLog log;
    log.record(OpCategory::Split, 100.0);
    log.record(OpCategory::Selection, 105.0);
    log.record(OpCategory::Split, 1000.0);  // a long pause counts as the cap
    log.record(OpCategory::None, 2000.0);   // not an operation
    EXPECT_EQ(log.splitOps, 2);
    EXPECT_EQ(log.selectionOps, 1);
    EXPECT_DOUBLE_EQ(log.modelingSeconds, 5.0 + OperationLog::kIdleCapSeconds);
}
