// The template library of a document, its commands (one undo step each, document unchanged after
// a refused edit), template assignments on shapes (sync-aware) and their project-file round trip.
#include "model_fixtures.h"

#include "model/atomic_file.h"
#include "model/commands/template_commands.h"
#include "model/error.h"
#include "model/project_file.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace fenestra;
using namespace fenestra::test;

namespace {

TemplateEntry windowEntry(const std::string& name, double w = 1.2, double h = 1.5) {
    return {rectangleTemplate(name, w, h, {FaceCode{SculptOp::Difference, 0.3, 0.0, SculptDirection::Into}}), 1.0};
}

// A façade split into three tiles that form a sync-group.
Session tiledSession(std::vector<NodeId>& tiles, GroupId& sync) {
    Session s = sessionWithFacade();
    splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.3, 0.6}, "Split");
    tiles = s.document().tree().shape(root(s)).children;
    sync = createSyncGroup(s.undoStack(), "tiles", tiles);
    return s;
}

}  // namespace

TEST(TemplateLibrary, NamesAreUniqueAndEntriesValidated) {
    TemplateLibrary lib;
    lib.insert(windowEntry("T1"), 0);
    EXPECT_THROW(lib.insert(windowEntry("T1"), 1), InvalidArgumentError);
    TemplateEntry bad = windowEntry("");
    EXPECT_THROW(lib.insert(bad, 1), InvalidArgumentError);
    TemplateEntry heavy = windowEntry("T2");
    heavy.weight = 0.0;
    EXPECT_THROW(lib.insert(heavy, 1), InvalidArgumentError);
    TemplateEntry broken = windowEntry("T3");
    broken.mesh.faces[0].vertices = {0, 1, 7};
    EXPECT_THROW(lib.insert(broken, 1), InvalidArgumentError);
    EXPECT_EQ(lib.size(), 1u);
    lib.insert(windowEntry("T0"), 0);
    EXPECT_EQ(lib.all()[0].name(), "T0");
    EXPECT_EQ(lib.indexOf("T1"), 1);
    EXPECT_THROW(lib.get("nope"), InvalidArgumentError);
    EXPECT_THROW(lib.replace("T0", windowEntry("T1")), InvalidArgumentError);  // would duplicate
}

TEST(TemplateCommands, AddRemoveRenameEditAreSingleUndoSteps) {
    Session s = sessionWithFacade();
    UndoStack& st = s.undoStack();
    const std::string before = canonicalDump(s.document());
    addTemplate(st, windowEntry("T1"));
    addTemplate(st, windowEntry("T2", 2.0, 1.0));
    EXPECT_EQ(st.size(), 2u);
    EXPECT_THROW(addTemplate(st, windowEntry("T1")), InvalidArgumentError);
    EXPECT_EQ(st.size(), 2u);

    renameTemplate(st, "T1", "window");
    EXPECT_TRUE(s.document().templates().find("window"));
    EXPECT_FALSE(s.document().templates().find("T1"));
    setTemplateWeight(st, "window", 1.5);
    EXPECT_DOUBLE_EQ(s.document().templates().get("window").weight, 1.5);
    EXPECT_THROW(setTemplateWeight(st, "window", -1), InvalidArgumentError);
    TemplateEntry edited = windowEntry("T2", 3.0, 1.0);
    replaceTemplate(st, "T2", edited);
    EXPECT_EQ(s.document().templates().get("T2"), edited);
    removeTemplate(st, "T2", false);
    EXPECT_EQ(s.document().templates().size(), 1u);
    EXPECT_EQ(st.size(), 6u);
    while (st.canUndo()) st.undo();
    EXPECT_EQ(canonicalDump(s.document()), before);
    while (st.canRedo()) st.redo();
    EXPECT_EQ(s.document().templates().size(), 1u);
    EXPECT_DOUBLE_EQ(s.document().templates().get("window").weight, 1.5);
}

TEST(TemplateCommands, AssignmentFollowsSyncGroupAndRenames) {
    std::vector<NodeId> tiles;
    GroupId sync = kNoGroup;
    Session s = tiledSession(tiles, sync);
    UndoStack& st = s.undoStack();
    addTemplate(st, windowEntry("T1"));
    const std::size_t steps = st.size();
    TemplateAssignment a{"T1", {10, 150}, 1.0, std::nullopt};
    assignTemplate(st, {tiles[1]}, a, SyncScope{sync});
    EXPECT_EQ(st.size(), steps + 1);  // one gesture, one step
    for (NodeId t : tiles) ASSERT_EQ(s.document().tree().shape(t).attributes.templateAssignment, a);
    EXPECT_EQ(s.document().shapesUsingTemplate("T1").size(), 3u);

    // Without the scope only the shape itself changes.
    assignTemplate(st, {tiles[0]}, std::nullopt);
    EXPECT_FALSE(s.document().tree().shape(tiles[0]).attributes.templateAssignment);
    EXPECT_TRUE(s.document().tree().shape(tiles[2]).attributes.templateAssignment);

    setAssignmentWeight(st, {tiles[1]}, 2.0, SyncScope{sync});
    EXPECT_DOUBLE_EQ(s.document().tree().shape(tiles[2]).attributes.templateAssignment->weight, 2.0);
    EXPECT_FALSE(s.document().tree().shape(tiles[0]).attributes.templateAssignment);  // had none: skipped

    renameTemplate(st, "T1", "W");
    EXPECT_EQ(s.document().tree().shape(tiles[1]).attributes.templateAssignment->name, "W");
    st.undo();
    EXPECT_EQ(s.document().tree().shape(tiles[1]).attributes.templateAssignment->name, "T1");

    EXPECT_THROW(assignTemplate(st, {tiles[0]}, TemplateAssignment{"missing", {}, 1.0, std::nullopt}), InvalidArgumentError);
    EXPECT_THROW(assignTemplate(st, {tiles[0]}, TemplateAssignment{"T1", {}, 0.0, std::nullopt}), InvalidArgumentError);
    EXPECT_THROW(assignTemplate(st, {}, a), InvalidStateError);
}

TEST(TemplateCommands, RemovingAUsedTemplateIsRefusedOrClearsInOneStep) {
    std::vector<NodeId> tiles;
    GroupId sync = kNoGroup;
    Session s = tiledSession(tiles, sync);
    UndoStack& st = s.undoStack();
    addTemplate(st, windowEntry("T1"));
    assignTemplate(st, {tiles[0], tiles[2]}, TemplateAssignment{"T1", {0, 150}, 1.0, std::nullopt});
    const std::string before = canonicalDump(s.document());
    const std::size_t steps = st.size();
    try {
        removeTemplate(st, "T1", false);
        FAIL() << "removing a used template must be refused";
    } catch (const InvalidStateError& e) {
        EXPECT_NE(std::string(e.what()).find("used by 2 shapes"), std::string::npos) << e.what();
    }
    EXPECT_EQ(canonicalDump(s.document()), before);
    // The bare command refuses too (a script cannot leave dangling names).
    EXPECT_THROW(st.push(std::make_unique<RemoveTemplate>("T1")), InvalidStateError);
    EXPECT_EQ(st.size(), steps);

    removeTemplate(st, "T1", true);
    EXPECT_EQ(st.size(), steps + 1);
    EXPECT_TRUE(s.document().templates().empty());
    EXPECT_TRUE(s.document().shapesUsingTemplate("T1").empty());
    st.undo();
    EXPECT_EQ(canonicalDump(s.document()), before);
}

TEST(TemplateProjectFile, RoundTripEmbedsTemplatesAndAssignments) {
    TempDir dir;
    std::vector<NodeId> tiles;
    GroupId sync = kNoGroup;
    Session s = tiledSession(tiles, sync);
    TemplateEntry balcony{rectangleTemplate("balcony", 2.0, 1.0,
                                            {FaceCode{SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf},
                                             FaceCode{SculptOp::Difference, 0.5, 0.05, SculptDirection::Down},
                                             FaceCode{SculptOp::Difference, 0.1, 0.0, SculptDirection::Into}}),
                          0.75};
    addTemplate(s.undoStack(), windowEntry("T1"));
    addTemplate(s.undoStack(), balcony);
    assignTemplate(s.undoStack(), {tiles[1]}, TemplateAssignment{"balcony", {12.5, 400.25}, 1.25, -3.5});
    s.document().facades()[0].imagePath = dir.file("photo.png");
    saveProject(s.document(), dir.file("t.fenestra"));
    const auto loaded = loadProject(dir.file("t.fenestra"));
    EXPECT_EQ(canonicalDump(*loaded), canonicalDump(s.document()));
    EXPECT_EQ(loaded->templates().get("balcony"), balcony);
    EXPECT_EQ(loaded->tree().shape(tiles[1]).attributes.templateAssignment, s.document().tree().shape(tiles[1]).attributes.templateAssignment);
    const auto j = nlohmann::json::parse(readFile(dir.file("t.fenestra")));
    EXPECT_EQ(j["version"], kProjectFormatVersion);
    EXPECT_EQ(j["templates"][1]["faces"][0]["codes"], "{+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)$}");
}

TEST(TemplateProjectFile, VersionOneFilesLoadAndBadTemplatesAreNamed) {
    TempDir dir;
    const std::string v1 = R"({"format": "fenestra-project", "version": 1, "facades": [{"image": "a.png", "image_size": [10, 10],
        "root": {"id": 1, "rect": [0, 0, 10, 10]}}], "groups": []})";
    std::ofstream(dir.file("v1.fenestra")) << v1;
    const auto doc = loadProject(dir.file("v1.fenestra"));
    EXPECT_TRUE(doc->templates().empty());

    auto expectParseError = [&](const std::string& text, const std::string& needle) {
        std::ofstream(dir.file("bad.fenestra")) << text;
        try {
            loadProject(dir.file("bad.fenestra"));
            ADD_FAILURE() << "accepted: " << text;
        } catch (const ParseError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("bad.fenestra"), std::string::npos) << e.what();
        }
    };
    const std::string head = R"({"format": "fenestra-project", "version": 2, "facades": [{"image": "a.png", "image_size": [10, 10],
        "root": {"id": 1, "rect": [0, 0, 10, 10] ATTR}}], "groups": [], "templates": [{"name": "T1", "vertices": [[0,0],[1,0],[1,1],[0,1]],
        "faces": [{"vertices": [0,1,2,3], "codes": "CODES"}]}]})";
    auto make = [&](const std::string& attr, const std::string& codes) {
        std::string t = head;
        t.replace(t.find("ATTR"), 4, attr);
        t.replace(t.find("CODES"), 5, codes);
        return t;
    };
    expectParseError(make("", "{-(0.5/0)x}"), "column");                      // bad direction symbol
    const std::string good = make("", "{-(0.5/0)$}");
    std::ofstream(dir.file("good.fenestra")) << good;
    EXPECT_EQ(loadProject(dir.file("good.fenestra"))->templates().size(), 1u);
    expectParseError(make(R"(, "attributes": {"template": {"name": "T9"}})", "{-(0.5/0)$}"), "T9");
}
