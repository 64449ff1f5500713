// COPC 1.0: info VLR and (paged) hierarchy of the shared data's COPC files, box queries against a
// brute-force filter of the whole file, the bytes a query reads, and damaged files.

#include "io/laz/copc.h"
#include "io/laz/copc_writer.h"
#include "io/laz/laz_reader.h"

#include "common/oracles.h"
#include "common/sha256.h"
#include "common/temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace fenestra::laz {
namespace {

const std::string kLaz = std::string(FENESTRA_SHARED_DATA) + "/laz/";

#define SKIP_WITHOUT_LAZ_DATA()                                                          \
    if (!std::filesystem::exists(kLaz + "README.md")) GTEST_SKIP() << "no " << kLaz;

const char* const kCopcFiles[] = {"laspy/simple.copc.laz", "laspy/simple_with_page.copc.laz", "pdal/autzen_clip_native.copc.laz",
                                  "lasR/example.copc.laz"};

/// Records as a sorted list of strings: queries return points in node order, the brute force in
/// file order, so they are compared as multisets.
std::vector<std::string> sortedRecords(const std::vector<uint8_t>& records, std::size_t rl) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i + rl <= records.size(); i += rl) out.emplace_back(reinterpret_cast<const char*>(records.data() + i), rl);
    std::sort(out.begin(), out.end());
    return out;
}

TEST(Copc, InfoAndHierarchyOfTheSharedFiles) {
    SKIP_WITHOUT_LAZ_DATA();
    struct Expect {
        const char* file;
        std::size_t nodes;
        int depth;
        uint64_t points;
        std::size_t pages;
    };
    // Node and page counts from ../shared/data/laz/README.md.
    for (const Expect& e : {Expect{"laspy/simple.copc.laz", 65, 3, 1065, 1}, Expect{"laspy/simple_with_page.copc.laz", 65, 3, 1065, 2},
                            Expect{"pdal/autzen_clip_native.copc.laz", 1, 0, 43, 1}, Expect{"lasR/example.copc.laz", 1, 0, 30, 1}}) {
        SCOPED_TRACE(e.file);
        const std::string path = kLaz + e.file;
        EXPECT_TRUE(CopcReader::isCopc(path));
        CopcReader r(path);
        EXPECT_EQ(r.pagesLoaded(), 1u);  // only the root page at opening
        EXPECT_EQ(r.allNodes().size(), e.nodes);
        EXPECT_EQ(r.pagesLoaded(), e.pages);
        EXPECT_EQ(r.maxDepth(), e.depth);
        uint64_t points = 0;
        for (const CopcNode& n : r.allNodes()) points += n.pointCount;
        EXPECT_EQ(points, e.points);
        EXPECT_EQ(r.header().pointCount, e.points);
        // The root cube holds the header's bounds.
        const CopcBox cube = r.rootCube();
        for (int a = 0; a < 3; ++a) {
            EXPECT_LE(cube.lo[a], r.header().minXYZ[a] + 1e-9);
            EXPECT_GE(cube.hi[a], r.header().maxXYZ[a] - 1e-9);
        }
        EXPECT_GT(r.info().spacing, 0.0);
    }
    EXPECT_FALSE(CopcReader::isCopc(kLaz + "loaders.gl/pdrf6-1.4.laz"));
    EXPECT_FALSE(CopcReader::isCopc(kLaz + "no-such-file.laz"));
}

TEST(Copc, NodesTogetherAreTheWholeFileAndEachLiesInItsCube) {
    SKIP_WITHOUT_LAZ_DATA();
    for (const char* f : kCopcFiles) {
        SCOPED_TRACE(f);
        CopcReader r(kLaz + f);
        const std::size_t rl = r.header().recordLength;
        std::vector<uint8_t> all;
        std::size_t outside = 0;
        const double step = std::max({r.header().scale[0], r.header().scale[1], r.header().scale[2]});
        for (const CopcNode& n : r.allNodes()) {
            const std::vector<uint8_t> recs = r.decodeNode(n);
            CopcBox cube = r.nodeCube(n.key);
            cube.lo -= glm::dvec3(step);  // a writer's rounding may put a point on a face just outside
            cube.hi += glm::dvec3(step);
            for (std::size_t i = 0; i < n.pointCount; ++i) outside += !cube.contains(r.position(recs.data() + i * rl));
            all.insert(all.end(), recs.begin(), recs.end());
        }
        EXPECT_EQ(outside, 0u);
        const LazReader whole(kLaz + f);
        EXPECT_EQ(sortedRecords(all, rl), sortedRecords(whole.decodeAll(1), rl));
    }
}

/// Brute force: every point of every node of depth <= maxDepth, filtered by the box.
std::vector<uint8_t> bruteForce(CopcReader& r, const CopcBox& box, int maxDepth) {
    const std::size_t rl = r.header().recordLength;
    std::vector<uint8_t> out;
    for (const CopcNode& n : r.allNodes()) {
        if (maxDepth >= 0 && n.key.d > maxDepth) continue;
        const std::vector<uint8_t> recs = r.decodeNode(n);
        for (std::size_t i = 0; i < n.pointCount; ++i)
            if (box.contains(r.position(recs.data() + i * rl))) out.insert(out.end(), recs.begin() + long(i * rl), recs.begin() + long((i + 1) * rl));
    }
    return out;
}

TEST(Copc, BoxQueriesEqualABruteForceFilterAtEveryDepth) {
    SKIP_WITHOUT_LAZ_DATA();
    std::mt19937 rng(12);
    std::size_t queries = 0, nonEmpty = 0, partial = 0;
    for (const char* f : kCopcFiles) {
        SCOPED_TRACE(f);
        CopcReader brute(kLaz + f);
        const std::size_t rl = brute.header().recordLength;
        const glm::dvec3 lo(brute.header().minXYZ[0], brute.header().minXYZ[1], brute.header().minXYZ[2]);
        const glm::dvec3 hi(brute.header().maxXYZ[0], brute.header().maxXYZ[1], brute.header().maxXYZ[2]);
        std::vector<CopcBox> boxes = {{lo, hi}, {lo - 1e6, lo - 1e5}, brute.rootCube(), brute.nodeCube({1, 0, 1, 0}), brute.nodeCube({2, 1, 2, 1})};
        for (int k = 0; k < 30; ++k) {
            glm::dvec3 a, b;
            for (int c = 0; c < 3; ++c) {
                std::uniform_real_distribution<double> u(lo[c], hi[c]);
                a[c] = u(rng);
                b[c] = u(rng);
                if (k % 3 == 0) b[c] = a[c] + (hi[c] - lo[c]) * 0.15;  // small boxes
            }
            boxes.push_back({glm::min(a, b), glm::max(a, b)});
        }
        for (const CopcBox& box : boxes)
            for (const int depth : {-1, 0, 1, 2}) {
                SCOPED_TRACE("depth " + std::to_string(depth));
                CopcReader r(kLaz + f);
                const std::vector<uint8_t> got = r.query(box, depth);
                const std::vector<uint8_t> want = bruteForce(brute, box, depth);
                ASSERT_EQ(sortedRecords(got, rl), sortedRecords(want, rl));
                EXPECT_EQ(r.stats().pointsSelected * rl, got.size());
                ++queries;
                nonEmpty += !got.empty();
                partial += !got.empty() && got.size() < brute.header().pointCount * rl;
            }
    }
    EXPECT_EQ(queries, 4u * 35 * 4);
    EXPECT_GT(nonEmpty, queries / 4);  // the boxes do select points
    EXPECT_GT(partial, queries / 5);   // and often only some of them
    std::printf("[ copc ] %zu queries, %zu non-empty, %zu partial\n", queries, nonEmpty, partial);
}

TEST(Copc, AQueryReadsOnlyTheChunksOfTheNodesItTouches) {
    SKIP_WITHOUT_LAZ_DATA();
    CopcReader r(kLaz + "laspy/simple.copc.laz");
    uint64_t allChunkBytes = 0;
    for (const CopcNode& n : r.allNodes()) allChunkBytes += n.byteSize;
    // A box strictly inside one deep cell touches that cell and its ancestors only.
    const CopcBox cell = r.nodeCube({3, 2, 5, 1});
    const glm::dvec3 pad = (cell.hi - cell.lo) * 0.05;
    const CopcBox small{cell.lo + pad, cell.hi - pad};
    r.resetStats();
    const std::vector<CopcNode> touched = r.nodesIn(small, -1);
    uint64_t touchedBytes = 0;
    for (const CopcNode& n : touched) {
        touchedBytes += n.byteSize;
        EXPECT_TRUE(r.nodeCube(n.key).contains(small)) << n.key.text();
    }
    const std::vector<uint8_t> got = r.query(small, -1);
    EXPECT_EQ(r.stats().chunkBytes, touchedBytes);
    EXPECT_EQ(r.stats().nodesDecoded, touched.size());
    EXPECT_LE(touched.size(), 4u);
    EXPECT_LT(r.stats().chunkBytes * 2, allChunkBytes);
    EXPECT_EQ(r.stats().hierarchyBytes, 0u);  // the root page was read at opening
    // Depth 0 is the root alone.
    r.resetStats();
    (void)r.query(r.rootCube(), 0);
    EXPECT_EQ(r.stats().nodesDecoded, 1u);
}

TEST(Copc, PagedHierarchyLoadsOnlyThePagesAQueryReaches) {
    SKIP_WITHOUT_LAZ_DATA();
    const std::string path = kLaz + "laspy/simple_with_page.copc.laz";
    // Where does the child page's subtree lie? Find it from a full load.
    CopcReader full(path);
    const std::vector<CopcNode> all = full.allNodes();
    CopcReader plain(kLaz + "laspy/simple.copc.laz");
    // Nodes from the second page are those the root page did not list: their common ancestor at
    // depth 1 is the child page's key. Queries elsewhere must not read that page.
    CopcReader probe(path);
    const std::vector<CopcNode> rootOnly = probe.nodesIn(probe.rootCube(), 0);
    ASSERT_EQ(rootOnly.size(), 1u);
    int octantsWithoutPageLoad = 0;
    for (int o = 0; o < 8; ++o) {
        CopcReader r(path);
        const CopcBox cell = r.nodeCube({1, o & 1, (o >> 1) & 1, (o >> 2) & 1});
        // Shrink the cell a little so it does not touch its neighbours.
        const glm::dvec3 pad = (cell.hi - cell.lo) * 0.01;
        const CopcBox inner{cell.lo + pad, cell.hi - pad};
        const std::vector<uint8_t> got = r.query(inner, -1);
        const std::vector<uint8_t> want = plain.query(inner, -1);
        EXPECT_EQ(sortedRecords(got, r.header().recordLength), sortedRecords(want, r.header().recordLength)) << "octant " << o;
        octantsWithoutPageLoad += r.pagesLoaded() == 1;
        EXPECT_EQ(r.stats().pagesRead, r.pagesLoaded());
    }
    EXPECT_EQ(octantsWithoutPageLoad, 7);  // one octant lives in the child page
    EXPECT_EQ(all.size(), 65u);
}

TEST(Copc, QueryBecomesAPointCloudLikeTheWholeFile) {
    SKIP_WITHOUT_LAZ_DATA();
    CopcReader r(kLaz + "laspy/simple.copc.laz");
    const glm::dvec3 lo(r.header().minXYZ[0], r.header().minXYZ[1], r.header().minXYZ[2]);
    const glm::dvec3 hi(r.header().maxXYZ[0], r.header().maxXYZ[1], r.header().maxXYZ[2]);
    const CopcBox half{lo, glm::dvec3((lo.x + hi.x) / 2, hi.y, hi.z)};
    const std::vector<uint8_t> recs = r.query(half, -1);
    PointCloudFileInfo info;
    const PointCloud c = r.toCloud(recs, &info);
    ASSERT_EQ(c.size(), recs.size() / r.header().recordLength);
    ASSERT_GT(c.size(), 100u);
    EXPECT_TRUE(c.hasColors());
    EXPECT_NE(info.format.find("COPC"), std::string::npos);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const glm::dvec3 p = r.position(recs.data() + i * r.header().recordLength);
        ASSERT_NEAR(c.world(i).x, p.x, 1e-2);
        ASSERT_LE(c.world(i).x, half.hi.x + 1e-2);
    }
    // An empty query is an empty cloud, not the whole file.
    EXPECT_EQ(r.toCloud({}).size(), 0u);
}

/// A terrain-like PDRF 7 scan: x, y over 400 m x 300 m, z a gentle surface with noise, in scan order.
std::vector<uint8_t> terrainScan(std::size_t n, uint32_t seed) {
    std::vector<uint8_t> out(n * 36);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        uint8_t* p = out.data() + i * 36;
        const double x = 400.0 * double(i % 997) / 997.0 + u(rng) * 0.4, y = 300.0 * double(i) / double(n);
        const double z = 20.0 + 5.0 * std::sin(x / 40.0) + 3.0 * std::cos(y / 25.0) + u(rng) * 0.05;
        const int32_t X = int32_t(std::lround(x * 1000)), Y = int32_t(std::lround(y * 1000)), Z = int32_t(std::lround(z * 1000));
        std::memcpy(p, &X, 4);
        std::memcpy(p + 4, &Y, 4);
        std::memcpy(p + 8, &Z, 4);
        const uint16_t intensity = uint16_t(100 + rng() % 400);
        std::memcpy(p + 12, &intensity, 2);
        p[14] = 0x11;
        p[16] = uint8_t(2 + (rng() % 5 == 0));
        const double gps = 1.0e5 + double(i) * 1e-5;
        std::memcpy(p + 22, &gps, 8);
        const uint16_t rgb[3] = {uint16_t(z * 2000), uint16_t(x * 100), uint16_t(y * 150)};
        std::memcpy(p + 30, rgb, 6);
    }
    return out;
}

/// The header terrainScan's records are written with (PDRF 7, millimetres).
LasHeader terrainHeader() {
    LasHeader h;
    h.pdrf = 7;
    h.recordLength = 36;
    h.scale[0] = h.scale[1] = h.scale[2] = 0.001;
    return h;
}

TEST(Copc, OurWriterMakesAnOctreeThatQueriesLikeABruteForceFilter) {
    const std::size_t n = 200000;
    const std::vector<uint8_t> recs = terrainScan(n, 3);
    test::TempDir dir;
    const std::string path = dir.file("terrain.copc.laz");
    CopcWriteOptions opt;
    opt.leafCapacity = 5000;
    opt.samplePerNode = 2000;
    const CopcWriteResult w = writeCopc(path, terrainHeader(), recs.data(), n, opt);
    EXPECT_GE(w.depth, 3);
    ASSERT_TRUE(CopcReader::isCopc(path));
    CopcReader r(path);
    EXPECT_EQ(r.allNodes().size(), w.nodes);
    EXPECT_EQ(r.maxDepth(), w.depth);
    uint64_t points = 0;
    for (const CopcNode& node : r.allNodes()) {
        points += node.pointCount;
        EXPECT_LE(node.pointCount, opt.leafCapacity);
    }
    EXPECT_EQ(points, n);
    // The LAZ layer reads it as an ordinary variable-chunk LAZ: every record, once.
    const LazReader laz(path);
    const std::vector<uint8_t> fileOrder = laz.decodeAll(1);
    EXPECT_EQ(sortedRecords(fileOrder, 36), sortedRecords(recs, 36));
    // Queries against the brute force over the input.
    std::mt19937 rng(8);
    for (int k = 0; k < 12; ++k) {
        std::uniform_real_distribution<double> ux(0, 400), uy(0, 300);
        const double x0 = ux(rng), y0 = uy(rng), w0 = 5 + 60 * (k % 3), h0 = 5 + 40 * (k % 4);
        const CopcBox box{{x0, y0, k % 2 ? 18.0 : -1e9}, {x0 + w0, y0 + h0, 1e9}};
        CopcReader q(path);
        const std::vector<uint8_t> got = q.query(box, -1);
        std::vector<uint8_t> want;
        for (std::size_t i = 0; i < n; ++i)
            if (box.contains(q.position(recs.data() + i * 36))) want.insert(want.end(), recs.begin() + long(i * 36), recs.begin() + long((i + 1) * 36));
        ASSERT_EQ(sortedRecords(got, 36), sortedRecords(want, 36)) << "box " << k;
        // Nodes outside the box are not read.
        EXPECT_LT(q.stats().chunkBytes, q.fileSize()) << "box " << k;
    }
}

TEST(Copc, OurCopcFileDecodesIdenticallyInLazPerf) {
    FENESTRA_ORACLE_OR_SKIP(lazperf, "laz-perf");
    (void)lazperf;
    const std::size_t n = 60000;
    const std::vector<uint8_t> recs = terrainScan(n, 4);
    test::TempDir dir;
    const std::string path = dir.file("t.copc.laz");
    // The writer's defaults (10 000-point nodes): a handful of nodes over two levels.
    (void)writeCopc(path, terrainHeader(), recs.data(), n);
    const std::vector<uint8_t> fileOrder = LazReader(path).decodeAll(1);
    const auto res = test::runOracle("node " + std::string(FENESTRA_SOURCE_DIR) + "/tests/oracles/laz_decode.js " + path);
    ASSERT_EQ(res.exitCode, 0) << res.output;
    EXPECT_NE(res.output.find("\"sha256\":\"" + test::sha256Hex(fileOrder.data(), fileOrder.size()) + "\""), std::string::npos) << res.output;
    EXPECT_NE(res.output.find("\"points\":" + std::to_string(n)), std::string::npos) << res.output;
}

TEST(Copc, DepthWithinABudgetIsWhatAViewerLoadsFirst) {
    SKIP_WITHOUT_LAZ_DATA();
    CopcReader r(kLaz + "laspy/simple.copc.laz");
    const CopcBox all = r.rootCube();
    std::vector<uint64_t> cumulative(4, 0);
    for (const CopcNode& n : r.allNodes())
        for (int d = n.key.d; d < 4; ++d) cumulative[std::size_t(d)] += n.pointCount;
    EXPECT_EQ(cumulative[3], 1065u);
    EXPECT_EQ(r.depthWithinBudget(all, 1065), 3);
    EXPECT_EQ(r.depthWithinBudget(all, cumulative[2]), 2);
    EXPECT_EQ(r.depthWithinBudget(all, cumulative[2] - 1), 1);
    EXPECT_EQ(r.depthWithinBudget(all, cumulative[0] - 1), -1);
    // Loading to that depth stays within the budget and is the coarse part of the cloud.
    const int d = r.depthWithinBudget(all, 500);
    ASSERT_GE(d, 0);
    const std::vector<uint8_t> coarse = r.query(all, d);
    EXPECT_LE(coarse.size() / r.header().recordLength, 500u);
    EXPECT_EQ(coarse.size() / r.header().recordLength, cumulative[std::size_t(d)]);
}

TEST(Copc, NotCopcAndDamagedFilesAreRefusedClearly) {
    SKIP_WITHOUT_LAZ_DATA();
    try {
        CopcReader r(kLaz + "loaders.gl/pdrf6-1.4.laz");
        FAIL() << "a plain LAZ opened as COPC";
    } catch (const UnsupportedError& e) {
        EXPECT_NE(std::string(e.what()).find("not COPC"), std::string::npos) << e.what();
    }
    EXPECT_THROW(CopcReader(kLaz + "absent.copc.laz"), IoError);

    const std::string src = kLaz + "laspy/simple.copc.laz";
    std::ifstream f(src, std::ios::binary);
    const std::vector<char> original((std::istreambuf_iterator<char>(f)), {});
    CopcReader intact(src);
    const uint64_t page = intact.info().rootHierOffset;
    const CopcNode node = intact.allNodes().at(5);
    test::TempDir dir;
    auto variant = [&](const std::string& name, auto&& edit) {
        std::vector<char> d = original;
        edit(d);
        const std::string p = dir.file(name);
        std::ofstream(p, std::ios::binary).write(d.data(), std::streamsize(d.size()));
        return p;
    };
    auto expectParse = [](const std::function<void()>& run, const std::string& needle) {
        try {
            run();
            ADD_FAILURE() << "no error (expected '" << needle << "')";
        } catch (const ParseError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    // A hierarchy key off the tree (depth 1, x = 5).
    const std::string offTree = variant("offtree.copc.laz", [&](std::vector<char>& d) {
        const int32_t k[4] = {1, 5, 0, 0};
        std::memcpy(d.data() + page + 32, k, 16);
    });
    expectParse([&] { CopcReader r(offTree); }, "not a node of the octree");
    // A node chunk pointing past the end of the file.
    const std::string outside = variant("outside.copc.laz", [&](std::vector<char>& d) {
        const uint64_t far = uint64_t(d.size()) + 10;
        std::memcpy(d.data() + page + 32 + 16, &far, 8);
    });
    expectParse([&] { CopcReader r(outside); }, "points outside the file");
    // A page size that is not a multiple of 32.
    const std::string badPage = variant("badpage.copc.laz", [&](std::vector<char>& d) {
        const uint64_t size = intact.info().rootHierSize - 3;
        std::memcpy(d.data() + 375 + 54 + 48, &size, 8);
    });
    expectParse([&] { CopcReader r(badPage); }, "32-byte entries");
    // A corrupted node chunk: its layer sizes overwritten.
    const std::string badChunk = variant("badchunk.copc.laz", [&](std::vector<char>& d) {
        const uint32_t huge = 0x7FFFFFFF;
        std::memcpy(d.data() + node.offset + 36 + 4, &huge, 4);
    });
    CopcReader r(badChunk);
    expectParse([&] { (void)r.query(r.rootCube(), -1); }, "node " + node.key.text());
    // Truncated inside the header.
    const std::string cut = variant("cut.copc.laz", [&](std::vector<char>& d) { d.resize(300); });
    expectParse([&] { CopcReader c(cut); }, "");
}

TEST(Copc, RandomDamageGivesAnErrorOrPointsNeverACrash) {
    SKIP_WITHOUT_LAZ_DATA();
    // Bytes flipped anywhere after the header (VLRs, chunks, chunk table, hierarchy) or the file
    // cut: opening and a full query either work or throw a fenestra::Error; never a crash or hang.
    const std::string src = kLaz + "laspy/simple_with_page.copc.laz";
    std::ifstream f(src, std::ios::binary);
    const std::vector<char> original((std::istreambuf_iterator<char>(f)), {});
    test::TempDir dir;
    std::mt19937 rng(21);
    int errors = 0, fine = 0;
    for (int trial = 0; trial < 150; ++trial) {
        std::vector<char> d = original;
        for (int k = 0; k < 1 + trial % 8; ++k) d[375 + rng() % (d.size() - 375)] ^= char(1 + rng() % 255);
        if (trial % 5 == 0) d.resize(375 + rng() % (d.size() - 375));
        const std::string p = dir.file("fuzz.copc.laz");
        std::ofstream(p, std::ios::binary | std::ios::trunc).write(d.data(), std::streamsize(d.size()));
        try {
            CopcReader r(p);
            (void)r.query(r.rootCube(), -1);
            ++fine;
        } catch (const Error&) {
            ++errors;
        }
    }
    EXPECT_EQ(errors + fine, 150);
    EXPECT_GE(errors, 30);  // every cut file at least
}

}  // namespace
}  // namespace fenestra::laz
