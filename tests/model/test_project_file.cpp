#include "model_fixtures.h"

#include "model/actions/action_registry.h"
#include "model/atomic_file.h"
#include "model/error.h"
#include "model/project_file.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace fenestra;
using namespace fenestra::test;
namespace fs = std::filesystem;

namespace {

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Session richSession(const std::string& imagePath) {
    Session s = sessionWithFacade();
    s.document().facades()[0].imagePath = imagePath;
    splitRelative(s.undoStack(), {root(s)}, SplitDirection::Vertical, {0.2, 0.5}, "Split");
    const auto tiles = s.document().tree().shape(root(s)).children;
    const GroupId g = createSyncGroup(s.undoStack(), "windows", tiles);
    splitAt(s.undoStack(), tiles[0], SplitDirection::Horizontal, 300, {g});
    addPolygon(s.undoStack(), child(s, tiles[1], 0), Polygon{{{0, 0}, {1, 0}, {0.5, 1}}}, {g});
    AttributeEdit e;
    e.depth = std::optional<double>(-4.5);
    e.semantic = SemanticClass::Window;
    e.color = std::optional<Color>(Color{0.5f, 0.25f, 1.0f, 1.0f});
    e.extraSet.emplace_back("note", "arched");
    setAttributes(s.undoStack(), {tiles[2]}, e);
    createGroup(s.undoStack(), "plain", {tiles[0], root(s)});
    applyAutoSplit(s.undoStack(), {{child(s, tiles[2], 1), SplitDirection::Horizontal, {500, 600}, {0, 1, 0}}}, 2, "Auto-split");
    return s;
}

}  // namespace

TEST(ProjectFile, RoundTripKeepsEverything) {
    TempDir dir;
    Session s = richSession(dir.file("photo.png"));
    saveProject(s.document(), dir.file("p.fenestra"));
    auto loaded = loadProject(dir.file("p.fenestra"));
    EXPECT_EQ(canonicalDump(*loaded), canonicalDump(s.document()));
    EXPECT_EQ(loaded->tree().nextId(), s.document().tree().nextId());
    EXPECT_EQ(loaded->nextClusterId(), s.document().nextClusterId());
    // The image is stored relative to the project.
    const auto j = nlohmann::json::parse(readFile(dir.file("p.fenestra")));
    EXPECT_EQ(j["facades"][0]["image"], "photo.png");
    EXPECT_EQ(loaded->facades()[0].imagePath, dir.file("photo.png"));
}

TEST(ProjectFile, SaveIsAtomicAndLeavesNoTemporaryFiles) {
    TempDir dir;
    Session s = richSession(dir.file("photo.png"));
    write(dir.file("p.fenestra"), "old content");
    saveProject(s.document(), dir.file("p.fenestra"));
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file() ? 1 : 0;
    EXPECT_EQ(files, 1);
    EXPECT_THROW(saveProject(s.document(), dir.file("no/such/dir/p.fenestra")), IoError);
}

TEST(ProjectFile, BadFilesGiveTheDocumentedErrors) {
    TempDir dir;
    EXPECT_THROW(loadProject(dir.file("missing.fenestra")), IoError);
    write(dir.file("garbage.fenestra"), "{ not json");
    EXPECT_THROW(loadProject(dir.file("garbage.fenestra")), ParseError);
    write(dir.file("other.fenestra"), R"({"format": "something-else", "version": 1})");
    EXPECT_THROW(loadProject(dir.file("other.fenestra")), ParseError);
    write(dir.file("future.fenestra"), R"({"format": "fenestra-project", "version": 99, "facades": []})");
    try {
        loadProject(dir.file("future.fenestra"));
        FAIL();
    } catch (const UnsupportedError& e) {
        EXPECT_NE(std::string(e.what()).find("newer Fenestra"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("future.fenestra"), std::string::npos);
    }
}

TEST(ProjectFile, StructuralErrorsNameTheLocation) {
    TempDir dir;
    Session s = richSession(dir.file("photo.png"));
    auto j = documentToJson(s.document(), dir.path().string());
    auto expectParseError = [&](nlohmann::json bad, const std::string& fragment) {
        write(dir.file("bad.fenestra"), bad.dump());
        try {
            loadProject(dir.file("bad.fenestra"));
            ADD_FAILURE() << "accepted: " << fragment;
        } catch (const ParseError& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    auto gap = j;
    gap["facades"][0]["root"]["children"][1]["rect"][0] = 250.0;  // a gap between children
    expectParseError(gap, "do not tile");
    auto dupe = j;
    dupe["facades"][0]["root"]["children"][1]["id"] = dupe["facades"][0]["root"]["children"][0]["id"];
    expectParseError(dupe, "used twice");
    auto member = j;
    member["groups"][0]["members"].push_back(123456);
    expectParseError(member, "no shape with id 123456");
    auto type = j;
    type["facades"][0]["image_size"] = "big";
    expectParseError(type, "/facades/0/image_size");
    auto nan = j;
    nan["facades"][0]["root"]["rect"][2] = -3;
    expectParseError(nan, "rect");
}

TEST(ProjectFile, AFailedOpenLeavesTheOpenDocumentUntouched) {
    TempDir dir;
    Session s = richSession(dir.file("photo.png"));
    const std::string before = canonicalDump(s.document());
    const std::size_t steps = s.undoStack().size();
    ActionRegistry r;
    registerModelActions(r);
    write(dir.file("bad.fenestra"), R"({"format": "fenestra-project", "version": 1, "facades": [{"image": 3}]})");
    ActionArgs a;
    a.positional = {dir.file("bad.fenestra")};
    EXPECT_THROW(r.run(s, "open", a), ParseError);
    EXPECT_EQ(canonicalDump(s.document()), before);
    EXPECT_EQ(s.undoStack().size(), steps);
}
