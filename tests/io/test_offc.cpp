// .offc templates (Peethambaran & Wang 2017, Fig. 13): reading, writing, errors with line and
// column, and damaged files that must give a fenestra::Error, never a crash.

#include "io/file_format.h"
#include "io/offc_io.h"
#include "io_test_util.h"
#include "model/error.h"

#include <map>
#include <random>

using namespace fenestra;
using namespace fenestra::test;

namespace {

// The paper's Fig. 13 layout: a window with a frame face around a recessed pane.
const char* kFramed =
    "OFFC\n"
    "# a framed window, metres\n"
    "8 2 8\n"
    "0 0 0\n2 0 0\n2 3 0\n0 3 0\n"
    "0.5 0.5 0\n1.5 0.5 0\n1.5 2.5 0\n0.5 2.5 0\n"
    "4 0 1 2 3 {+(0.1/0)#}\n"
    "4 4 5 6 7 \"{-(0.3/0.05)$} {-(0.1/0)u}\"\n";

std::string parseMessage(const std::string& text) {
    try {
        parseCodedMesh(text, "w.offc", "w");
    } catch (const ParseError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Offc, ReadsThePapersLayout) {
    const CodedPlanarMesh m = parseCodedMesh(kFramed, "w.offc", "framed");
    EXPECT_EQ(m.name, "framed");
    ASSERT_EQ(m.vertices.size(), 8u);
    ASSERT_EQ(m.faces.size(), 2u);
    EXPECT_EQ(m.faces[1].vertices, (std::vector<int>{4, 5, 6, 7}));
    ASSERT_EQ(m.faces[0].codes.size(), 1u);  // the bare '#' is a direction, not a comment
    EXPECT_EQ(m.faces[0].codes[0].direction, SculptDirection::OutOf);
    ASSERT_EQ(m.faces[1].codes.size(), 2u);
    EXPECT_EQ(m.faces[1].codes[0], (FaceCode{SculptOp::Difference, 0.3, 0.05, SculptDirection::Into}));
    EXPECT_EQ(m.holeBounds(), (CodedPlanarMesh::Bounds{0.5, 0.5, 1.5, 2.5}));
}

TEST(Offc, AcceptsVariants) {
    // Counts on the OFFC line, 2-D vertices, an empty and a quoted-empty code, CRLF, comments and
    // blank lines anywhere.
    const std::string text = "OFFC 5 2 0\r\n\n  # comment\n0 0\n1 0\n1 1\n0 1\n+2 0.5 -0\n"
                             "# between faces\n3 0 1 2\n3 0 2 3 \"\"\r\n\n# trailing comment\n";
    const CodedPlanarMesh m = parseCodedMesh(text, "v.offc", "v");
    ASSERT_EQ(m.faces.size(), 2u);
    EXPECT_TRUE(m.faces[0].codes.empty());
    EXPECT_TRUE(m.faces[1].codes.empty());
    EXPECT_EQ(m.vertices[4], (Vec2{2, 0.5}));
}

TEST(Offc, WriteReadRoundTrip) {
    TempDir dir;
    CodedPlanarMesh m = parseCodedMesh(kFramed, "w.offc", "T9");
    m.vertices[1].x = 1.0 / 3.0;  // shortest round-trip numbers keep every bit
    m.vertices[2].x = 1.0 / 3.0;
    const std::string path = dir.file("T9.offc");
    writeCodedMesh(path, m);
    const CodedPlanarMesh back = readCodedMesh(path);
    EXPECT_EQ(back, m);
    EXPECT_EQ(formatCodedMesh(back), formatCodedMesh(m));
    EXPECT_NE(readBytes(path).find("8 2 8\n"), std::string::npos);  // E = distinct edges (4 + 4)
    EXPECT_TRUE(isCodedMeshFile(path));
    EXPECT_TRUE(isCodedMeshFile("/a/B.OFFC"));
    EXPECT_FALSE(isCodedMeshFile("/a/b.off"));
    EXPECT_EQ(detectFileKind(path), FileKind::Unknown);

    CodedPlanarMesh bad = m;
    bad.faces[0].vertices = {0, 1};
    EXPECT_THROW(writeCodedMesh(dir.file("bad.offc"), bad), InvalidArgumentError);
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.offc")));
    EXPECT_THROW(readCodedMesh(dir.file("missing.offc")), IoError);
}

TEST(Offc, ErrorsNameFileLineAndColumn) {
    struct Case {
        std::string text;
        const char* where;
        const char* what;
    };
    const std::string v4 = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    const Case cases[] = {
        {"", "", "empty file"},
        {"OFF\n4 1 0\n", "line 1, column 1", "must start with OFFC"},
        {"OFFC\n", "line 2", "file ends before the counts"},
        {"OFFC\n4 1\n", "line 2", "three counts"},
        {"OFFC\n4 x 0\n", "line 2, column 3", "the face count"},
        {"OFFC\n4 0 0\n", "line 2, column 3", "at least one face"},
        {"OFFC\n99999999999 1 0\n", "line 2, column 1", "implausibly large"},
        {"OFFC\n4 1 0\n0 0 0\n1 0 0\n", "line 5", "after 2 of 4 vertices"},
        {"OFFC\n4 1 0\n0 0 0\n1 0 2\n", "line 4, column 5", "z != 0"},
        {"OFFC\n4 1 0\n0 0 0\n1 nan 0\n", "line 4, column 3", "finite number"},
        {"OFFC\n4 1 0\n0 0 0 0\n", "line 3, column 1", "found 4 values"},
        {"OFFC\n4 1 0\n" + v4, "line 7", "after 0 of 1 faces"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2\n", "line 7, column 8", "ends after 3 of 4 vertex indices"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 7\n", "line 7, column 9", "refers to vertex 7"},
        {"OFFC\n4 1 0\n" + v4 + "2 0 1\n", "line 7, column 1", "needs at least 3"},
        {"OFFC\n4 1 0\n" + v4 + "4 3 2 1 0\n", "line 7", "face 0 is clockwise"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 1 2\n", "line 7", "twice"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 3\n3 0 1 2\n", "line 8, column 1", "after the last of 1 faces"},
        // A face-code error points at the character inside the line.
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 3 {-(0.5/0)x}\n", "line 7, column 20", "expected a direction"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 3 \"{-(0.5/0)$}{+(0/0)u}\"\n", "line 7, column 26", "depth must be > 0"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 3 \"{-(0.5/0)$}\n", "line 7, column 11", "unterminated"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 3 \"{-(0.5/0)$}\" x\n", "line 7, column 25", "after the quoted"},
        {"OFFC\n4 1 0\n" + v4 + "4 0 1 2 3 {+(1/0)l}\n", "line 7, column 11", "along the face normal"},
    };
    for (const Case& c : cases) {
        const std::string msg = parseMessage(c.text);
        const std::string prefix = std::string("w.offc: ") + c.where;
        EXPECT_EQ(msg.rfind(prefix, 0), 0u) << c.text << "-> " << msg;
        EXPECT_NE(msg.find(c.what), std::string::npos) << c.text << "-> " << msg;
    }
}

TEST(Offc, DamagedFilesOnlyThrowFenestraErrors) {
    TempDir dir;
    const std::string path = dir.file("d.offc");
    const std::string valid = kFramed;
    auto tryRead = [&](const std::string& bytes) {
        writeBytes(path, bytes);
        try {
            readCodedMesh(path);
            return true;
        } catch (const fenestra::Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
            return false;
        }
    };
    ASSERT_TRUE(tryRead(valid));
    std::size_t failures = 0, cuts = 0;
    for (std::size_t cut = 0; cut < valid.size(); ++cut, ++cuts) failures += !tryRead(valid.substr(0, cut));
    // Every cut loses data the counts promise, except three that leave a valid file: without the
    // final newline, and just after the last face's indices ("4 4 5 6 7" and "4 4 5 6 7 "), where
    // the face legitimately has no codes.
    EXPECT_EQ(failures, cuts - 3) << "truncation went unnoticed";
    std::mt19937 rng(99);
    for (int round = 0; round < 400; ++round) {
        std::string s = valid;
        const int flips = 1 + static_cast<int>(rng() % 6);
        for (int k = 0; k < flips; ++k) s[rng() % s.size()] = static_cast<char>(rng() & 0xFF);
        tryRead(s);
    }
}

TEST(OffcBundled, EveryTemplateLoadsAndValidates) {
    const std::filesystem::path dir = std::filesystem::path(FENESTRA_SOURCE_DIR) / "assets" / "templates";
    std::map<std::string, CodedPlanarMesh> all;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (isCodedMeshFile(e.path().string())) {
            const CodedPlanarMesh m = readCodedMesh(e.path().string());
            EXPECT_NO_THROW(validate(m, e.path().string()));
            EXPECT_EQ(m.bounds().x0, 0.0) << m.name;  // the paper's convention: a corner at the origin
            EXPECT_EQ(m.bounds().y0, 0.0) << m.name;
            all[m.name] = m;
        }
    ASSERT_EQ(all.size(), 15u);  // the 11 of Table 1, arch_door, fig10_balcony, the bundled scan's 2
    // Table 1, spot checks.
    EXPECT_EQ(all["fig15_T1"].bounds(), (CodedPlanarMesh::Bounds{0, 0, 1.3, 2.3}));
    EXPECT_EQ(formatFaceCodes(all["fig15_T2"].faces[0].codes), "{-(1/0)$}");
    EXPECT_EQ(all["fig16_T4"].bounds(), (CodedPlanarMesh::Bounds{0, 0, 8.6, 6.2}));
    EXPECT_EQ(formatFaceCodes(all["fig16_T4"].faces[0].codes), "{-(2/0)$}");
    for (int i = 1; i <= 7; ++i) EXPECT_EQ(all.count("fig16_T" + std::to_string(i)), 1u);
    const CodedPlanarMesh& t17 = all["fig17_T1"];
    ASSERT_EQ(t17.faces.size(), 2u);
    EXPECT_TRUE(t17.isHoleFace(0));
    EXPECT_FALSE(t17.isHoleFace(1));
    EXPECT_EQ(formatFaceCodes(t17.faces[1].codes), "{+(0.4/0)#}");  // README: '#', not Table 1's '$'
    EXPECT_EQ(t17.holeBounds(), (CodedPlanarMesh::Bounds{0, 0, 5.3, 4.0}));
    EXPECT_EQ(formatFaceCodes(all["fig10_balcony"].faces[1].codes), "{+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)$}");
    EXPECT_EQ(all["fig10_balcony"].holeBounds(), (CodedPlanarMesh::Bounds{0.4, 1.2, 1.6, 2.6}));
    EXPECT_EQ(all["arch_door"].faces[0].vertices.size(), 15u);
    EXPECT_NEAR(all["arch_door"].bounds().y1, 2.7, 1e-9);
    EXPECT_EQ(all["sample_window"].holeBounds(), (CodedPlanarMesh::Bounds{0, 0, 1.4, 1.8}));
    EXPECT_EQ(formatFaceCodes(all["sample_shop"].faces[0].codes), "{-(0.15/0)$}");
    // Written back, every template reads back equal.
    TempDir tmp;
    for (const auto& [name, m] : all) {
        writeCodedMesh(tmp.file(name + ".offc"), m);
        EXPECT_EQ(readCodedMesh(tmp.file(name + ".offc")), m) << name;
    }
}
