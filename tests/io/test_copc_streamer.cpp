// COPC level-of-detail streaming (io/laz/copc_streamer.h) without a GPU: node selection for a
// budget and a camera, coarse-first releases, eviction on a new view, the full-depth union.

#include "io/laz/copc_streamer.h"

#include "common/copc_block.h"
#include "common/temp_dir.h"
#include "model/error.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

namespace fenestra::laz {
namespace {

using test::CopcBlock;

/// A camera at `eye` looking at `target`, 40° vertical field of view, 4:3.
StreamView lookAt(const glm::dvec3& eye, const glm::dvec3& target) {
    StreamView v;
    v.hasView = true;
    v.eye = eye;
    v.viewProjection = glm::perspective(glm::radians(40.0), 4.0 / 3.0, 0.1, 2000.0) * glm::lookAt(eye, target, glm::dvec3(0, 0, 1));
    return v;
}

uint64_t pointsOf(const std::vector<StreamNode>& nodes, const std::vector<std::size_t>& chosen) {
    uint64_t n = 0;
    for (std::size_t i : chosen) n += nodes[i].node.pointCount;
    return n;
}

/// Polls until the target is resident; per poll, the depths released. Checks the budget each poll.
std::vector<std::set<int>> pollToCompletion(CopcStreamer& s, uint64_t budget) {
    std::vector<std::set<int>> releases;
    std::vector<std::size_t> before = s.resident();
    for (int guard = 0; guard < 10000 && !s.complete(); ++guard) {
        s.waitForReady(5.0);
        s.poll();
        const std::vector<std::size_t> now = s.resident();
        std::set<int> depths;
        for (std::size_t i : now)
            if (std::find(before.begin(), before.end(), i) == before.end()) depths.insert(s.nodes()[i].node.key.d);
        if (!depths.empty()) releases.push_back(depths);
        EXPECT_LE(s.progress().residentPoints, budget);
        before = now;
    }
    s.poll();
    EXPECT_TRUE(s.complete());
    EXPECT_EQ(s.error(), "");
    return releases;
}

class CopcStreaming : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_dir = new test::TempDir;
        s_path = s_dir->file("block.copc.laz");
        s_block = new CopcBlock(test::writeCopcBlock(s_path, 150000));
    }
    static void TearDownTestSuite() {
        delete s_block;
        delete s_dir;
    }
    static test::TempDir* s_dir;
    static std::string s_path;
    static CopcBlock* s_block;
};
test::TempDir* CopcStreaming::s_dir = nullptr;
std::string CopcStreaming::s_path;
CopcBlock* CopcStreaming::s_block = nullptr;

TEST_F(CopcStreaming, NodesFormATreeWithTheFilesPoints) {
    CopcReader r(s_path);
    const std::vector<StreamNode> nodes = streamNodes(r);
    ASSERT_EQ(nodes.size(), s_block->written.nodes);
    EXPECT_GE(s_block->written.depth, 3);
    uint64_t total = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        total += nodes[i].node.pointCount;
        if (i == 0) {
            EXPECT_EQ(nodes[i].node.key.d, 0);
            EXPECT_EQ(nodes[i].parent, -1);
            continue;
        }
        ASSERT_GE(nodes[i].parent, 0);
        ASSERT_LT(std::size_t(nodes[i].parent), i);  // parents first
        EXPECT_EQ(nodes[std::size_t(nodes[i].parent)].node.key.d, nodes[i].node.key.d - 1);
        CopcBox parent = nodes[std::size_t(nodes[i].parent)].cube;  // within rounding of the cube arithmetic
        parent.lo -= glm::dvec3(1e-6);
        parent.hi += glm::dvec3(1e-6);
        EXPECT_TRUE(parent.contains(nodes[i].cube)) << nodes[i].node.key.text();
    }
    EXPECT_EQ(total, 150000u);
}

TEST_F(CopcStreaming, SelectionStaysWithinTheBudgetAndKeepsParents) {
    CopcReader r(s_path);
    const std::vector<StreamNode> nodes = streamNodes(r);
    const glm::dvec3 centre(CopcBlock::kX0 + 50, CopcBlock::kY0 + 30, CopcBlock::kZ0 + 15);
    const StreamView views[] = {StreamView{}, lookAt(centre + glm::dvec3(0, -150, 20), centre),
                                lookAt(centre + glm::dvec3(-70, -50, 5), centre + glm::dvec3(-50, -30, 0))};
    for (const uint64_t budget : {5000u, 20000u, 60000u, 149999u}) {
        for (const StreamView& v : views) {
            const std::vector<std::size_t> chosen = selectStreamNodes(nodes, v, budget);
            ASSERT_FALSE(chosen.empty());
            EXPECT_EQ(chosen[0], 0u);  // the root first
            EXPECT_LE(pointsOf(nodes, chosen), budget);
            std::set<std::size_t> seen;
            for (std::size_t i : chosen) {
                if (nodes[i].parent >= 0) {
                    EXPECT_TRUE(seen.count(std::size_t(nodes[i].parent))) << "node " << nodes[i].node.key.text();
                }
                seen.insert(i);
            }
            // The budget is used: no unchosen node whose parent is chosen would still fit.
            const uint64_t used = pointsOf(nodes, chosen);
            for (std::size_t i = 1; i < nodes.size(); ++i)
                if (!seen.count(i) && seen.count(std::size_t(nodes[i].parent)) && !v.hasView) {
                    EXPECT_GT(used + nodes[i].node.pointCount, budget) << nodes[i].node.key.text();
                }
        }
    }
    // Without a view and with room for everything, everything is chosen; level by level.
    const std::vector<std::size_t> all = selectStreamNodes(nodes, StreamView{}, 150000);
    EXPECT_EQ(all.size(), nodes.size());
    for (std::size_t k = 1; k < all.size(); ++k) EXPECT_LE(nodes[all[k - 1]].node.key.d, nodes[all[k]].node.key.d);
}

TEST_F(CopcStreaming, OpeningReleasesTheRootThenOneLevelPerPoll) {
    const uint64_t budget = 40000;
    CopcStreamer s(s_path, budget);
    // Right after opening, only the root is resident.
    ASSERT_EQ(s.resident().size(), 1u);
    EXPECT_EQ(s.nodes()[s.resident()[0]].node.key.d, 0);
    const uint64_t rootPoints = s.nodes()[0].node.pointCount;
    EXPECT_EQ(s.residentCloud()->size(), rootPoints);
    EXPECT_TRUE(s.poll());   // the root arrived
    EXPECT_FALSE(s.poll());  // nothing else since
    s.setView(StreamView{});
    const std::vector<std::set<int>> releases = pollToCompletion(s, budget);
    ASSERT_GE(releases.size(), 2u);
    int last = 0;
    for (const std::set<int>& r : releases) {
        EXPECT_EQ(r.size(), 1u) << "one level per poll";
        EXPECT_GE(*r.begin(), last) << "coarse first";
        last = *r.begin();
    }
    EXPECT_EQ(*releases.front().begin(), 1);
    EXPECT_GE(s.progress().residentDepth, 2);
    const StreamProgress p = s.progress();
    EXPECT_EQ(p.residentPoints, p.targetPoints);
    EXPECT_LE(p.residentPoints, budget);
    EXPECT_GT(p.residentPoints, budget / 2);  // the budget is mostly used
    EXPECT_EQ(s.residentCloud()->size(), p.residentPoints);
}

TEST_F(CopcStreaming, AViewOnOneCornerRefinesThereAndEvictsElsewhere) {
    const uint64_t budget = 30000;
    CopcStreamer s(s_path, budget);
    const std::vector<StreamNode>& nodes = s.nodes();
    // Close to the block's (x0, y0) corner, looking at it from outside, 8 m away.
    const glm::dvec3 corner(CopcBlock::kX0, CopcBlock::kY0, CopcBlock::kZ0 + 10);
    const StreamView view = lookAt(corner + glm::dvec3(-6, -6, 2), corner);
    const std::vector<std::size_t> chosen = selectStreamNodes(nodes, view, budget, s.overviewDepth());
    int deepestNear = 0, deepestFar = 0;
    const CopcBox farCorner{{CopcBlock::kX0 + 70, CopcBlock::kY0 + 40, -1e9}, {CopcBlock::kX0 + 100, CopcBlock::kY0 + 60, 1e9}};
    for (std::size_t i : chosen) {
        const int d = nodes[i].node.key.d;
        if (d > s.overviewDepth()) {
            EXPECT_TRUE(boxMeetsFrustum(nodes[i].cube, view.viewProjection)) << nodes[i].node.key.text();
        }
        if (nodes[i].cube.contains(corner)) deepestNear = std::max(deepestNear, d);
        if (farCorner.contains(nodes[i].cube)) deepestFar = std::max(deepestFar, d);
    }
    int leafAtCorner = 0;
    for (const StreamNode& n : nodes)
        if (n.cube.contains(corner)) leafAtCorner = std::max(leafAtCorner, n.node.key.d);
    EXPECT_GT(leafAtCorner, s.overviewDepth() + 1);
    EXPECT_EQ(deepestNear, leafAtCorner) << "the corner is refined to the leaves";
    EXPECT_LE(deepestFar, s.overviewDepth()) << "the far corner stays at the overview";

    // Stream the overview first, then move to the corner: nodes leave, the corner's arrive.
    s.setView(StreamView{});
    pollToCompletion(s, budget);
    const std::vector<std::size_t> overview = s.resident();
    s.setView(view);
    s.poll();
    for (std::size_t i : s.resident()) EXPECT_TRUE(std::find(chosen.begin(), chosen.end(), i) != chosen.end());
    pollToCompletion(s, budget);
    std::vector<std::size_t> got = s.resident(), want = chosen;
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
    std::size_t evicted = 0;
    for (std::size_t i : overview) evicted += !std::binary_search(want.begin(), want.end(), i);
    EXPECT_GT(evicted, 0u);
    EXPECT_LE(s.progress().residentPoints, budget);
}

TEST_F(CopcStreaming, LoadingEverythingGivesTheFilesPoints) {
    CopcStreamer s(s_path, 10000);
    s.loadAll();
    pollToCompletion(s, ~0ull);
    const std::shared_ptr<const PointCloud> cloud = s.residentCloud();
    ASSERT_EQ(cloud->size(), s_block->points.size());
    std::vector<std::array<long long, 3>> got, want;
    for (std::size_t i = 0; i < cloud->size(); ++i) {
        const glm::dvec3 p = cloud->world(i);
        got.push_back({std::llround(p.x * 1000), std::llround(p.y * 1000), std::llround(p.z * 1000)});
    }
    for (const glm::dvec3& p : s_block->points) want.push_back({std::llround(p.x * 1000), std::llround(p.y * 1000), std::llround(p.z * 1000)});
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want);
    ASSERT_TRUE(cloud->hasIntensity());
    EXPECT_EQ(cloud->intensity.size(), cloud->size());
}

TEST_F(CopcStreaming, BadFilesAreRefusedNamingTheFile) {
    test::TempDir dir;
    const std::string path = dir.file("not.copc.laz");
    std::ofstream(path) << "this is not a LAS file at all, just text padded to be long enough for a header ..........";
    try {
        CopcStreamer s(path, 1000);
        FAIL() << "opened a text file";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("not.copc.laz"), std::string::npos) << e.what();
    }
    // Cut before the hierarchy (the last EVLR): refused at opening, naming the file.
    const std::string cut = dir.file("cut.copc.laz");
    std::filesystem::copy_file(s_path, cut);
    std::filesystem::resize_file(cut, std::filesystem::file_size(s_path) / 2);
    try {
        CopcStreamer s(cut, 1000);
        FAIL() << "opened a cut file";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("cut.copc.laz"), std::string::npos) << e.what();
    }
    // Junk over a deep node's chunk: the stream stops with an error naming the
    // file and the node, the nodes resident so far stay, nothing crashes.
    const std::string bad = dir.file("bad.copc.laz");
    std::filesystem::copy_file(s_path, bad);
    CopcReader r(s_path);
    const std::vector<StreamNode> nodes = streamNodes(r);
    const CopcNode& victim = nodes.back().node;  // a deep node
    {
        std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(std::streamoff(victim.offset));
        const std::vector<char> junk(victim.byteSize, char(0xA5));
        f.write(junk.data(), std::streamsize(junk.size()));
    }
    CopcStreamer s(bad, ~0ull);
    s.loadAll();
    for (int guard = 0; guard < 10000 && !s.complete(); ++guard) {
        s.waitForReady(5.0);
        s.poll();
    }
    s.poll();
    ASSERT_FALSE(s.error().empty());
    EXPECT_NE(s.error().find("bad.copc.laz"), std::string::npos) << s.error();
    EXPECT_NE(s.error().find("node " + victim.key.text()), std::string::npos) << s.error();
    EXPECT_TRUE(s.complete());  // stopped, not hanging
    EXPECT_LT(s.progress().residentPoints, s.filePoints());
    EXPECT_GT(s.progress().residentPoints, 0u);
    std::printf("[copc] junk in node %s: %s\n", victim.key.text().c_str(), s.error().empty() ? "decoded without error" : s.error().c_str());
}

}  // namespace
}  // namespace fenestra::laz
