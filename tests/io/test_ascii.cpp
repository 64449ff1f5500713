// ASCII point columns: column detection, separators, headers, count lines, comments, errors with
// line numbers, writer round trip, and the real files of ../shared/data when present.

#include "io/point_cloud_io.h"
#include "io_test_util.h"

#include <cmath>
#include <filesystem>

using namespace fenestra;
using namespace fenestra::test;

namespace {

struct Box {
    glm::dvec3 lo{INFINITY}, hi{-INFINITY};
};
Box worldBox(const PointCloud& c) {
    Box b;
    for (std::size_t i = 0; i < c.size(); ++i) {
        b.lo = glm::min(b.lo, c.world(i));
        b.hi = glm::max(b.hi, c.world(i));
    }
    return b;
}

}  // namespace

TEST(AsciiPoints, XyzWriterRoundTripWithEveryAttribute) {
    TempDir dir;
    PointCloud c;
    c.origin = glm::dvec3(690000.0, 5336000.0, 500.0);
    c.scalars.push_back({"gps time", {}});
    for (int i = 0; i < 100; ++i) {
        c.positions.emplace_back(0.01f * i, -0.5f * i, 0.125f);
        c.normals.emplace_back(0.0f, 1.0f, 0.0f);
        c.colors.emplace_back(i, 2 * i, 3 * i);
        c.intensity.push_back(static_cast<float>(i) / 3.0f);
        c.scalars[0].values.push_back(1.0e5f + static_cast<float>(i));
    }
    writePointCloud(dir.file("a.xyz"), c);
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("a.xyz"), &info);
    ASSERT_EQ(r.size(), c.size());
    EXPECT_EQ(info.properties.size(), 11u);
    for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_NEAR(r.world(i).x, c.world(i).x, 1e-6);
        EXPECT_NEAR(r.world(i).y, c.world(i).y, 1e-6);
        EXPECT_EQ(r.colors[i], c.colors[i]);
        EXPECT_FLOAT_EQ(r.intensity[i], c.intensity[i]);
        EXPECT_EQ(r.normals[i], c.normals[i]);
    }
    ASSERT_NE(r.scalar("gps_time"), nullptr);
    EXPECT_EQ(r.scalar("gps_time")->values, c.scalars[0].values);
}

TEST(AsciiPoints, CsvWithHeaderAndQuotedNames) {
    TempDir dir;
    writeBytes(dir.file("a.csv"), "\"X\",\"Y\",\"Z\",\"Intensity\",\"Classification\"\n1.5, 2.5, 3.5, 10, 2\n4,5,6,20,6\n");
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("a.csv"), &info);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_NE(info.format.find("comma"), std::string::npos);
    EXPECT_EQ(r.positions[0], glm::vec3(1.5f, 2.5f, 3.5f));
    EXPECT_EQ(r.intensity[1], 20.0f);
    ASSERT_NE(r.scalar("Classification"), nullptr);
    EXPECT_EQ(r.scalar("Classification")->values[1], 6.0f);
}

TEST(AsciiPoints, SemicolonTabAndCommentLines) {
    TempDir dir;
    writeBytes(dir.file("s.txt"), "# exported\n1;2;3\n// a comment in the middle\n4;5;6\n");
    EXPECT_EQ(readPointCloud(dir.file("s.txt")).size(), 2u);
    writeBytes(dir.file("t.txt"), "1\t2\t3\t255\t0\t128\n4\t5\t6\t0\t10\t20\n");
    const PointCloud t = readPointCloud(dir.file("t.txt"));
    ASSERT_TRUE(t.hasColors());  // six integer columns in 0..255: colours
    EXPECT_EQ(t.colors[0], glm::u8vec3(255, 0, 128));
    writeBytes(dir.file("n.xyz"), "1 2 3 0 0 1\n4 5 6 0.6 0.8 0\n");
    const PointCloud n = readPointCloud(dir.file("n.xyz"));
    ASSERT_TRUE(n.hasNormals());  // six columns with a unit tail: normals
    EXPECT_FLOAT_EQ(n.normals[1].y, 0.8f);
}

TEST(AsciiPoints, PtsCountLineAndSevenColumns) {
    TempDir dir;
    writeBytes(dir.file("a.pts"), "3\n0 0 0 -1200 255 0 0\n1 0 0 -800 0 255 0\n0 1 0 -400 0 0 255\n");
    const PointCloud r = readPointCloud(dir.file("a.pts"));
    ASSERT_EQ(r.size(), 3u);
    EXPECT_FLOAT_EQ(r.intensity[1], -800.0f);
    EXPECT_EQ(r.colors[2], glm::u8vec3(0, 0, 255));
}

TEST(AsciiPoints, HeaderThatDoesNotMatchTheColumnsFallsBackToGenericNames) {
    TempDir dir;
    // The layout of sa_gibbs/face2.txt: a // header naming 10 columns, a line "100", 4-column data, CRLF.
    writeBytes(dir.file("f.txt"), "//X Y Z UserData ScanAngleRank NumberOfReturns ReturnNumber GpsTime Intensity Classification\r\n"
                                  "100\r\n23.45 -726.46 56.38 10.0\r\n23.49 -726.43 56.40 10.0\r\n");
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("f.txt"), &info);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(info.properties, (std::vector<std::string>{"x", "y", "z", "intensity"}));
    EXPECT_FLOAT_EQ(r.positions[1].y, -726.43f);
}

TEST(AsciiPoints, ManyColumnsWithoutHeaderBecomeNumberedScalars) {
    TempDir dir;
    writeBytes(dir.file("m.txt"), "718727.22999954 4295399.59 121.775 255 0 0 32 41 1 1 164914.845842 307 1\n"
                                  "718727.31999969 4295399.56 121.827 255 0 0 32 41 1 1 164914.852522 141 1\n");
    const PointCloud r = readPointCloud(dir.file("m.txt"));
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r.scalars.size(), 10u);
    ASSERT_NE(r.scalar("column_12"), nullptr);
    EXPECT_EQ(r.scalar("column_12")->values[1], 141.0f);
    EXPECT_NEAR(r.world(0).x, 718727.22999954, 1e-6);  // global shift keeps the micrometres
    EXPECT_NEAR(r.world(1).y, 4295399.56, 1e-6);
}

TEST(AsciiPoints, NanCoordinatesAreDroppedNanAttributesKept) {
    TempDir dir;
    writeBytes(dir.file("n.txt"), "1 2 3 nan\nnan 2 3 4\n4 5 6 7\n");
    PointCloudFileInfo info;
    const PointCloud r = readPointCloud(dir.file("n.txt"), &info);
    EXPECT_EQ(info.droppedPoints, 1u);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_TRUE(std::isnan(r.intensity[0]));
    EXPECT_EQ(r.intensity[1], 7.0f);
}

TEST(AsciiPoints, ErrorsNameTheLineAndColumn) {
    TempDir dir;
    writeBytes(dir.file("a.xyz"), "1 2 3\n4 5 6\n7 8\n");
    std::string msg = messageOf<ParseError>([&] { readPointCloud(dir.file("a.xyz")); });
    EXPECT_NE(msg.find("a.xyz: line 3: expected 3 values, found 2"), std::string::npos) << msg;
    writeBytes(dir.file("b.xyz"), "1 2 3\n4 5 6\n7 8 x9\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("b.xyz")); });
    EXPECT_NE(msg.find("b.xyz: line 3, column 3: 'x9' is not a number"), std::string::npos) << msg;
    writeBytes(dir.file("c.csv"), "1,2,3\n4,,6\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("c.csv")); });
    EXPECT_NE(msg.find("c.csv: line 2, column 2: empty value"), std::string::npos) << msg;
    writeBytes(dir.file("d.txt"), "# only comments\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("d.txt")); });
    EXPECT_NE(msg.find("d.txt: no point data"), std::string::npos) << msg;
    writeBytes(dir.file("e.txt"), "1 2\n");
    msg = messageOf<ParseError>([&] { readPointCloud(dir.file("e.txt")); });
    EXPECT_NE(msg.find("e.txt: line 1: expected at least 3 numbers"), std::string::npos) << msg;
}

// ---- real data (skipped when ../shared/data is absent) ----

TEST(AsciiRealData, NuistWallsWindowsDoors) {
    if (!haveSharedData("nuist")) GTEST_SKIP() << "no shared data";
    for (const char* b : {"building_1", "building_2"}) {
        const std::string dirPath = sharedData(std::string("nuist/") + b + "/facade_1");
        const PointCloud wall = readPointCloud(dirPath + "/wall_1.txt");
        EXPECT_GT(wall.size(), 20000u);
        EXPECT_LT(wall.size(), 30000u);
        ASSERT_TRUE(wall.hasIntensity());
        const Box box = worldBox(wall);
        const glm::dvec3 ext = box.hi - box.lo;
        // Façades about 21–24 m wide and 8–11 m tall; the other horizontal extent is small.
        const double width = std::max(ext.x, ext.y), depth = std::min(ext.x, ext.y);
        EXPECT_GT(width, 18.0) << b;
        EXPECT_LT(width, 30.0) << b;
        EXPECT_GT(ext.z, 6.0) << b;
        EXPECT_LT(ext.z, 14.0) << b;
        EXPECT_LT(depth, 5.0) << b;
        std::size_t elements = 0;
        for (const auto& e : std::filesystem::directory_iterator(dirPath)) {
            const std::string name = e.path().filename().string();
            if (!name.starts_with("windows_") && !name.starts_with("door_")) continue;
            const PointCloud c = readPointCloud(e.path().string());
            EXPECT_GT(c.size(), 500u) << name;
            const Box eb = worldBox(c);
            // Every element lies within the wall's box (plus the 0.14 m recess).
            EXPECT_GT(eb.lo.z, box.lo.z - 1.0) << name;
            EXPECT_LT(eb.hi.z, box.hi.z + 1.0) << name;
            ++elements;
        }
        EXPECT_GE(elements, 8u);
    }
}

TEST(AsciiRealData, SaGibbsFacades) {
    if (!haveSharedData("sa_gibbs")) GTEST_SKIP() << "no shared data";
    struct Case {
        const char* file;
        std::size_t points;
        bool utm;
    };
    for (const Case& k : {Case{"face1.txt", 3418, true}, Case{"face2.txt", 40348, false}, Case{"face3.txt", 14549, true},
                          Case{"original_facade_01.txt", 31205, true}, Case{"gt/window_01.txt", 2993, true},
                          Case{"gt/window_03.txt", 15202, true}}) {
        PointCloudFileInfo info;
        const PointCloud c = readPointCloud(sharedData(std::string("sa_gibbs/") + k.file), &info);
        EXPECT_EQ(c.size(), k.points) << k.file;
        EXPECT_EQ(info.droppedPoints, 0u) << k.file;
        const Box b = worldBox(c);
        const glm::dvec3 ext = b.hi - b.lo;
        EXPECT_GT(std::max(ext.x, ext.y), 2.0) << k.file;
        EXPECT_LT(std::max({ext.x, ext.y, ext.z}), 200.0) << k.file;
        if (k.utm) {
            EXPECT_GT(b.lo.x, 718000.0) << k.file;
            EXPECT_LT(b.hi.x, 719000.0) << k.file;
            EXPECT_GT(b.lo.y, 4295000.0) << k.file;
            EXPECT_NE(c.origin, glm::dvec3(0.0)) << k.file;
            EXPECT_LT(glm::length(glm::dvec3(c.positions[0])), 2.0) << k.file;  // shifted near the first point
        } else {
            EXPECT_EQ(c.origin, glm::dvec3(0.0)) << k.file;
        }
    }
    const PointCloud o = readPointCloud(sharedData("sa_gibbs/original_facade_01.txt"));
    EXPECT_NEAR(o.world(0).x, 718727.22999954, 1e-5);
    EXPECT_NEAR(o.world(0).z, 121.77500153, 1e-5);
}
