// fenestra-cli run and export, end to end on the bundled sample and on bad input.

#include "cli_runner.h"

#include "model/atomic_file.h"
#include "model/project_file.h"

#include "common/oracles.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <glm/glm.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace fenestra;
using namespace fenestra::test;
namespace fs = std::filesystem;

namespace {

const std::string kSample = std::string(FENESTRA_SOURCE_DIR) + "/assets/facade_sample.png";

// An 8-bit grey, non-interlaced PNG decoded with zlib alone; prints the set of values of the upper
// and the lower half of the rows.
const char* const kPngRowClasses = R"(import sys, struct, zlib
d = open(sys.argv[1], 'rb').read()
w, h, depth, kind = struct.unpack('>IIBB', d[16:26])
assert depth == 8 and kind == 0, (depth, kind)
pos, idat = 8, b''
while pos < len(d):
    n, = struct.unpack('>I', d[pos:pos + 4]); t = d[pos + 4:pos + 8]
    if t == b'IDAT': idat += d[pos + 8:pos + 8 + n]
    pos += 12 + n
raw, rows, prev = zlib.decompress(idat), [], bytearray(w)
for y in range(h):
    f, line = raw[y * (w + 1)], bytearray(raw[y * (w + 1) + 1:(y + 1) * (w + 1)])
    for x in range(w):
        a = line[x - 1] if x else 0; b = prev[x]; c = prev[x - 1] if x else 0
        p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
        line[x] = (line[x] + [0, a, b, (a + b) // 2, a if pa <= pb and pa <= pc else (b if pb <= pc else c)][f]) & 255
    rows.append(line); prev = line
top = sorted(set(v for r in rows[:h // 2] for v in r)); bottom = sorted(set(v for r in rows[h // 2:] for v in r))
print('%dx%d rows 0-%d:{%s} rows %d-%d:{%s}' % (w, h, h // 2 - 1, ','.join(map(str, top)), h // 2, h - 1, ','.join(map(str, bottom))))
)";


}  // namespace

TEST(CliRun, ScriptBuildsAndSavesAProjectThatExports) {
    TempDir d;
    fs::copy_file(kSample, d.file("facade.png"));
    std::ofstream(d.file("s.txt")) << "open-image facade.png\nsplit 0 dir=h rel=0.5\nset 0/1 depth=-20 class=wall\n";
    const CliResult r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto summary = nlohmann::json::parse(r.lastLine());
    EXPECT_EQ(summary["shapes"], 3);
    EXPECT_EQ(summary["split_ops"], 1);
    EXPECT_TRUE(summary["saved"].get<bool>());
    const auto doc = loadProject(d.file("p.fenestra"));
    EXPECT_EQ(doc->tree().size(), 3u);

    const CliResult e = runCli("export " + d.file("p.fenestra") + " --obj " + d.file("m.obj") + " --labels " + d.file("l.png"));
    ASSERT_EQ(e.exitCode, 0) << e.output;
    EXPECT_NE(e.output.find("(2 leaves, 6 faces)"), std::string::npos) << e.output;
    // The 1024 x 768 photo at 0.01 m/pixel: the upper half a quad at z = 0, the lower half recessed
    // by 20 pixels = 0.2 m, with its four reveal walls from z = 0 to -0.2.
    std::ifstream obj(d.file("m.obj"));
    int vertices = 0, faces = 0, recessed = 0;
    glm::dvec3 lo(1e9), hi(-1e9);
    for (std::string line; std::getline(obj, line);) {
        if (line.rfind("v ", 0) == 0) {
            glm::dvec3 v;
            std::istringstream(line.substr(2)) >> v.x >> v.y >> v.z;
            lo = glm::min(lo, v);
            hi = glm::max(hi, v);
            ++vertices;
            recessed += std::abs(v.z + 0.2) < 1e-9;
        }
        faces += line.rfind("f ", 0) == 0;
    }
    EXPECT_EQ(vertices, 24);
    EXPECT_EQ(faces, 6);
    EXPECT_EQ(recessed, 4 + 4 * 2) << "the recessed quad and the back edge of each reveal";
    EXPECT_NEAR(lo.x, 0.0, 1e-9);
    EXPECT_NEAR(hi.x, 10.24, 1e-9);
    EXPECT_NEAR(lo.y, 0.0, 1e-9);
    EXPECT_NEAR(hi.y, 7.68, 1e-9);
    EXPECT_NEAR(lo.z, -0.2, 1e-9);
    EXPECT_NEAR(hi.z, 0.0, 1e-9);
    EXPECT_NE(readFile(d.file("m.mtl")).find("map_Kd facade.png"), std::string::npos);
    // The label map, decoded by python's zlib (not Fenestra's image code): 1024 x 768, class 0
    // (unset) in the upper 384 rows, 1 (wall) below.
    writeFileAtomically(d.file("rows.py"), kPngRowClasses);
    const OracleResult png = runOracle("python3 '" + d.file("rows.py") + "' '" + d.file("l.png") + "'");
    ASSERT_EQ(png.exitCode, 0) << png.output;
    EXPECT_EQ(png.output, "1024x768 rows 0-383:{0} rows 384-767:{1}\n");
}

TEST(CliRun, AFailingLineNamesTheScriptAndLineAndSavesNothing) {
    TempDir d;
    fs::copy_file(kSample, d.file("facade.png"));
    std::ofstream(d.file("s.txt")) << "open-image facade.png\n\nsplit 0 dir=h at=99999\n";
    const CliResult r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("s.txt: line 3 (split)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("outside the shape"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d.file("p.fenestra")));
}

TEST(CliRun, BadInputGivesOneLineAndTheDocumentedExitCode) {
    TempDir d;
    std::ofstream(d.file("s.txt")) << "open-image missing.png\n";
    CliResult r = runCli("run " + d.file("p.fenestra") + " " + d.file("s.txt"));
    EXPECT_EQ(r.exitCode, 3) << r.output;
    EXPECT_NE(r.output.find("missing.png"), std::string::npos) << r.output;

    std::ofstream(d.file("future.fenestra")) << R"({"format": "fenestra-project", "version": 7, "facades": []})";
    r = runCli("export " + d.file("future.fenestra") + " --obj " + d.file("x.obj"));
    EXPECT_EQ(r.exitCode, 5) << r.output;
    EXPECT_NE(r.output.find("future.fenestra"), std::string::npos);

    std::ofstream(d.file("broken.fenestra")) << "{ \"format\": ";
    r = runCli("export " + d.file("broken.fenestra") + " --obj " + d.file("x.obj"));
    EXPECT_EQ(r.exitCode, 4) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
}

TEST(CliRun, TheBundledSampleSessionRuns) {
    TempDir d;
    const CliResult r = runCli("run " + d.file("sample.fenestra") + " " + std::string(FENESTRA_SOURCE_DIR) + "/assets/sample_session.txt --json");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto doc = loadProject(d.file("sample.fenestra"));
    // What the script builds: the sync-group of the 24 pane columns, each split by the one synced
    // manual split into head / glass / sill with the attributes the script sets; the 48 heads and
    // sills in "sills-and-heads".
    const Group& panes = doc->groupByName("panes");
    EXPECT_TRUE(panes.sync);
    ASSERT_EQ(panes.members.size(), 24u);
    for (NodeId m : panes.members) {
        const Shape& pane = doc->tree().shape(m);
        ASSERT_EQ(pane.children.size(), 3u) << "pane " << m;
        EXPECT_EQ(pane.attributes.semantic, SemanticClass::Window);
        const Shape &head = doc->tree().shape(pane.children[0]), &glass = doc->tree().shape(pane.children[1]),
                    &sill = doc->tree().shape(pane.children[2]);
        EXPECT_EQ(head.attributes.semantic, SemanticClass::Frame);
        EXPECT_EQ(glass.attributes.semantic, SemanticClass::Glass);
        EXPECT_EQ(glass.attributes.depth, -14.0);
        EXPECT_EQ(sill.attributes.semantic, SemanticClass::Frame);
        EXPECT_EQ(sill.attributes.depth, 3.0);
    }
    const Group& sillsAndHeads = doc->groupByName("sills-and-heads");
    EXPECT_FALSE(sillsAndHeads.sync);
    EXPECT_EQ(sillsAndHeads.members.size(), 48u);
}
