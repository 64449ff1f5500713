// writeCopcPointCloud (laz_point_cloud.h): a PointCloud written as COPC reads back, through the COPC
// reader's box queries, with every point and its LAS fields; what `convert x.laz x.copc.laz` and
// `city plan` on COPC tiles rely on.

#include "io/laz/copc.h"
#include "io/laz/laz_point_cloud.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

namespace fenestra::laz {
namespace {

using Key = std::tuple<long long, long long, long long>;
Key mm(const glm::dvec3& w) { return {std::llround(w.x * 1000), std::llround(w.y * 1000), std::llround(w.z * 1000)}; }

TEST(CopcPointCloud, WritesAnOctreeWhoseQueriesGiveBackEveryPointAndField) {
    const std::size_t n = 30000;
    PointCloud c;
    c.origin = {85000.0, 446000.0, 0.0};
    ScalarField cls{"classification", {}}, ret{"return_number", {}}, num{"number_of_returns", {}}, gps{"gps_time", {}};
    for (std::size_t i = 0; i < n; ++i) {  // (i % 200, i / 200) is unique: one point per 0.2 × 0.13 m cell
        c.positions.emplace_back(0.2f * float(i % 200), 0.13f * float(i / 200 % 150), 0.1f * float(i * 7 % 100));
        c.intensity.push_back(float(i % 1000));
        c.colors.emplace_back(i % 256, (i / 3) % 256, 255 - i % 256);
        cls.values.push_back(float(i % 7));
        ret.values.push_back(float(1 + i % 3));
        num.values.push_back(3.0f);
        gps.values.push_back(1000.0f + 0.01f * float(i));
    }
    c.scalars = {cls, ret, num, gps};
    test::TempDir t;
    const std::string path = t.file("cloud.copc.laz");
    CopcWriteOptions o;
    o.leafCapacity = 2000;
    o.samplePerNode = 1000;
    writeCopcPointCloud(path, c, o);

    ASSERT_TRUE(CopcReader::isCopc(path));
    CopcReader r(path);
    EXPECT_EQ(r.header().pdrf, 7);  // colours: format 7
    EXPECT_EQ(r.header().pointCount, n);
    EXPECT_GE(r.maxDepth(), 2);
    std::map<Key, std::size_t> original;
    for (std::size_t i = 0; i < n; ++i) original[mm(c.world(i))] = i;
    ASSERT_EQ(original.size(), n);

    const PointCloud back = r.toCloud(r.query(r.rootCube(), -1));
    ASSERT_EQ(back.size(), n);
    const ScalarField* bc = back.scalar("classification");
    const ScalarField* br = back.scalar("return_number");
    const ScalarField* bn = back.scalar("number_of_returns");
    const ScalarField* bg = back.scalar("gps_time");
    ASSERT_TRUE(bc && br && bn && bg && back.hasIntensity() && back.hasColors());
    std::size_t matched = 0;
    for (std::size_t k = 0; k < back.size(); ++k) {
        const auto it = original.find(mm(back.world(k)));
        ASSERT_NE(it, original.end()) << "a point that was not written, at " << k;
        const std::size_t i = it->second;
        ++matched;
        EXPECT_EQ(back.intensity[k], c.intensity[i]);
        EXPECT_EQ(back.colors[k], c.colors[i]);
        EXPECT_EQ(bc->values[k], cls.values[i]);
        EXPECT_EQ(br->values[k], ret.values[i]);
        EXPECT_EQ(bn->values[k], 3.0f);
        EXPECT_NEAR(bg->values[k], gps.values[i], 1e-3);
    }
    EXPECT_EQ(matched, n);

    // A box query returns exactly the written points inside the box, reading only some nodes.
    const CopcBox box{{85010.0, 446005.0, 2.0}, {85020.0, 446012.0, 6.0}};
    r.resetStats();
    const PointCloud inside = r.toCloud(r.query(box, -1));
    std::size_t expected = 0;
    for (std::size_t i = 0; i < n; ++i) expected += box.contains(c.world(i)) ? 1 : 0;
    EXPECT_GT(expected, 500u);
    EXPECT_EQ(inside.size(), expected);
    EXPECT_LT(r.stats().nodesDecoded, r.allNodes().size());
}

}  // namespace
}  // namespace fenestra::laz
