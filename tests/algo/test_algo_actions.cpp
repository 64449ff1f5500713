#include "algo/algo_actions.h"
#include "algo/photo/facade_export.h"
#include "io/image_io.h"
#include "model/actions/script.h"
#include "model/atomic_file.h"
#include "model/error.h"
#include "model/project_file.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace fenestra;
using fenestra::test::TempDir;
namespace fs = std::filesystem;

namespace {

// Wall with windows at rows [100,200) and [300,400), columns [100,300) and [500,700); each window
// has a light transom through its centre, and everything a little noise (NCC needs
// texture: two flat colours can be perfectly anti-correlated, which 1-|NCC| calls identical).
std::string writeWindowsImage(const TempDir& d) {
    ImageRgb8 img(800, 500);
    unsigned noise = 12345;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const bool win = ((y >= 100 && y < 200) || (y >= 300 && y < 400)) && ((x >= 100 && x < 300) || (x >= 500 && x < 700));
            const bool bar = win && std::abs(y % 200 - 150) < 5;
            const int base[3] = {bar ? 230 : win ? 40 : 200, bar ? 230 : win ? 60 : 190, bar ? 230 : win ? 90 : 170};
            noise = noise * 1103515245u + 12345u;
            const int n = static_cast<int>((noise >> 16) % 9) - 4;
            std::uint8_t* p = img.at(x, y);
            for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::clamp(base[c] + n, 0, 255));
        }
    const std::string path = d.file("windows.png");
    saveImage(path, img);
    return path;
}

struct ObjCounts {
    int vertices = 0, uvs = 0, faces = 0;
    double minZ = 1e9, maxZ = -1e9;
};

ObjCounts readObj(const std::string& path) {
    ObjCounts c;
    std::istringstream in(readFile(path));
    std::string tag;
    for (std::string line; std::getline(in, line);) {
        std::istringstream ls(line);
        ls >> tag;
        if (tag == "v") {
            double x, y, z;
            ls >> x >> y >> z;
            ++c.vertices;
            c.minZ = std::min(c.minZ, z);
            c.maxZ = std::max(c.maxZ, z);
        } else if (tag == "vt") {
            ++c.uvs;
        } else if (tag == "f") {
            ++c.faces;
        }
    }
    return c;
}

}  // namespace

TEST(AlgoActions, ScriptedAutoSplitFindsTheWindowBandsAndExports) {
    TempDir d;
    const std::string image = writeWindowsImage(d);
    Session s;
    const ActionRegistry r = makeStandardActions();
    const std::string script =
        "open-image windows.png metres-per-pixel=0.02\n"
        "autosplit 0 dir=h k=2\n"
        "select-cluster 0/1\n"          // the window rows
        "autosplit dir=v k=2\n"         // meta-image over both window rows
        "select-cluster 0/1/1 level=1\n"  // all windows
        "set depth=-10 class=window\n"
        "export-obj out.obj\n"
        "export-labels labels.png\n"
        "save p.fenestra\n";
    runScript(r, s, parseScript(script, "t.txt", d.path().string()), "t.txt");
    const Document& doc = s.document();
    EXPECT_EQ(doc.tree().splitPositions(doc.facades()[0].root), (std::vector<double>{100, 200, 300, 400}));
    EXPECT_EQ(doc.tree().splitPositions(doc.nodeAtPath("0/1")), (std::vector<double>{100, 300, 500, 700}));
    EXPECT_EQ(doc.tree().splitPositions(doc.nodeAtPath("0/3")), (std::vector<double>{100, 300, 500, 700}));
    // Both window rows share cluster ids: one meta-image.
    EXPECT_EQ(doc.tree().shape(doc.nodeAtPath("0/1/1")).clusterId, doc.tree().shape(doc.nodeAtPath("0/3/3")).clusterId);

    const ObjCounts obj = readObj(d.file("out.obj"));
    // 13 leaves (3 wall rows + 2 window rows of 5 cells) give 13 fronts; each of the 4 recessed windows
    // shows 4 reveals; and the 12 leaf sides on the façade border drop to the deepest depth (the skirt).
    EXPECT_EQ(obj.faces, 13 + 4 * 4 + 12);
    EXPECT_EQ(obj.vertices, obj.faces * 4);
    EXPECT_EQ(obj.uvs, obj.vertices);
    EXPECT_NEAR(obj.minZ, -10 * 0.02, 1e-9);
    EXPECT_NEAR(obj.maxZ, 0.0, 1e-9);
    EXPECT_TRUE(fs::exists(d.file("out.mtl")));
    EXPECT_NE(readFile(d.file("out.mtl")).find("map_Kd windows.png"), std::string::npos);

    const ImageRgb8 labels = loadImage(d.file("labels.png"));
    EXPECT_EQ(labels.at(150, 150)[0], labelIndex(SemanticClass::Window));
    EXPECT_EQ(labels.at(400, 150)[0], 0);
    EXPECT_EQ(labels.at(99, 150)[0], 0);
    EXPECT_EQ(labels.at(100, 100)[0], labelIndex(SemanticClass::Window));

    auto reloaded = loadProject(d.file("p.fenestra"));
    EXPECT_EQ(canonicalDump(*reloaded), canonicalDump(doc));
}

TEST(AlgoActions, SyncAutoSplitKeepsTheGroupInStep) {
    TempDir d;
    writeWindowsImage(d);
    Session s;
    const ActionRegistry r = makeStandardActions();
    runScript(r, s,
              parseScript("open-image windows.png\n"
                          "split 0 dir=h rel=0.2,0.4,0.6,0.8\n"  // the two window rows are 0/1 and 0/3
                          "split 0/1 dir=v rel=0.0625,0.4375\n"  // cells [50,350) around the first window
                          "split 0/3 dir=v rel=0.0625,0.4375\n"
                          "sync-group-create name=cells 0/1/1 0/3/1\n"
                          "autosplit 0/1/1 dir=v k=2\n",
                          "t", d.path().string()),
              "t");
    const Document& doc = s.document();
    ASSERT_EQ(doc.groups().size(), 1u);
    const auto a = doc.tree().splitPositions(doc.nodeAtPath("0/1/1"));
    const auto b = doc.tree().splitPositions(doc.nodeAtPath("0/3/1"));
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b);  // same columns in both members: the windows' edges 100 and 300
    EXPECT_NEAR(a.front(), 100, 1.0);
    EXPECT_NEAR(a.back(), 300, 1.0);
}

TEST(AlgoActions, BadInputIsRefusedAndChangesNothing) {
    TempDir d;
    writeWindowsImage(d);
    Session s;
    const ActionRegistry r = makeStandardActions();
    ActionArgs open;
    open.baseDir = d.path().string();
    open.positional = {"missing.png"};
    EXPECT_THROW(r.run(s, "open-image", open), IoError);
    std::ofstream(d.file("corrupt.png")) << "not a png at all";
    open.positional = {"corrupt.png"};
    EXPECT_THROW(r.run(s, "open-image", open), ParseError);
    EXPECT_TRUE(s.document().facades().empty());
    open.positional = {"windows.png"};
    r.run(s, "open-image", open);
    const std::string before = canonicalDump(s.document());
    ActionArgs split;
    split.positional = {"0"};
    split.named = {{"dir", "h"}, {"k", "501"}};
    EXPECT_THROW(r.run(s, "autosplit", split), InvalidArgumentError);  // k larger than the rows
    split.named = {{"dir", "h"}, {"k", "2"}, {"mode", "magic"}};
    EXPECT_THROW(r.run(s, "autosplit", split), InvalidArgumentError);
    EXPECT_EQ(canonicalDump(s.document()), before);
    EXPECT_THROW(exportObj(Document{}, d.file("x.obj")), InvalidStateError);
}
