// Automatic façade split on procedural façades with known window rows and columns.
#include "algo/photo/auto_split.h"

#include "algo/photo/facade_generator.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fenestra {
namespace {

FacadeParams noisyFacade() {
    FacadeParams p;  // 1024×768, 4 floors × 6 columns
    p.noiseSigma = 6.0;
    p.illumination = 0.3;
    p.seed = 7;
    return p;
}

void expectEdgesWithin(const std::vector<int>& found, const std::vector<int>& truth, int tol) {
    ASSERT_EQ(found.size(), truth.size()) << ::testing::PrintToString(found) << " vs " << ::testing::PrintToString(truth);
    for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_LE(std::abs(found[i] - truth[i]), tol) << "edge " << i;
}

// Shift the truth into a region: edges inside (lo, hi) only.
std::vector<int> edgesInside(const std::vector<int>& edges, int lo, int hi) {
    std::vector<int> out;
    for (int e : edges)
        if (e > lo && e < hi) out.push_back(e);
    return out;
}

class AutoSplitModes : public ::testing::TestWithParam<AutoSplitMode> {
protected:
    // The clustering modes split where the kind of row changes: at the window's outer edge. The
    // grid mode snaps to the strongest edge nearby, which on these façades is the frame/glass edge,
    // one frame width (6 px) inside.
    int tolerance() const { return GetParam() == AutoSplitMode::Grid ? 7 : 1; }
};

TEST_P(AutoSplitModes, FindsTheWindowRowsAndColumnsWithin1px) {
    for (bool shadow : {false, true}) {
        FacadeParams fp = noisyFacade();
        fp.shadow = shadow;
        const GeneratedFacade f = generateFacade(fp);
        const PixelRect whole{0, 0, f.image.width, f.image.height};
        const AutoSplitParams p = defaultAutoSplitParams(GetParam());
        SCOPED_TRACE(shadow ? "with shadow" : "no shadow");
        const SplitResult h = autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, p);
        ASSERT_EQ(h.regions.size(), 1u);
        expectEdgesWithin(h.regions[0].splits, f.rowEdges, tolerance());
        // wall / window / wall … alternate, wall first
        ASSERT_EQ(h.regions[0].segmentLabels.size(), f.rowEdges.size() + 1);
        for (std::size_t i = 0; i < h.regions[0].segmentLabels.size(); ++i)
            EXPECT_EQ(h.regions[0].segmentLabels[i], static_cast<int>(i % 2));
        EXPECT_EQ(h.rowLabels.size(), static_cast<std::size_t>(f.image.height));
        const SplitResult v = autoSplit(f.image, std::span(&whole, 1), SplitDirection::Vertical, p);
        expectEdgesWithin(v.regions[0].splits, f.columnEdges, tolerance());
        EXPECT_GE(h.ms.totalMs, h.ms.dpMs);
    }
}

TEST_P(AutoSplitModes, ExactAndDecimatedLowpassGiveTheSameSplits) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    const PixelRect whole{0, 0, f.image.width, f.image.height};
    AutoSplitParams p = defaultAutoSplitParams(GetParam());
    for (SplitDirection d : {SplitDirection::Horizontal, SplitDirection::Vertical}) {
        p.exactLowpass = false;
        const SplitResult fast = autoSplit(f.image, std::span(&whole, 1), d, p);
        p.exactLowpass = true;
        const SplitResult exact = autoSplit(f.image, std::span(&whole, 1), d, p);
        EXPECT_EQ(fast.regions[0].splits, exact.regions[0].splits);
        expectEdgesWithin(exact.regions[0].splits, d == SplitDirection::Horizontal ? f.rowEdges : f.columnEdges, tolerance());
    }
}

TEST_P(AutoSplitModes, MetaImageChainsPlaceNoSplitAtTheRegionBoundary) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    // Cut the façade in the middle of the wall between floors 2 and 3: the boundary has wall rows
    // on both sides, so neither chain may start or end with a split next to it.
    const int cut = (f.rowEdges[3] + f.rowEdges[4]) / 2;
    const std::vector<PixelRect> regions = {{0, 0, f.image.width, cut}, {0, cut, f.image.width, f.image.height - cut}};
    const SplitResult h = autoSplit(f.image, regions, SplitDirection::Horizontal, defaultAutoSplitParams(GetParam()));
    ASSERT_EQ(h.regions.size(), 2u);
    expectEdgesWithin(h.regions[0].splits, edgesInside(f.rowEdges, 0, cut), tolerance());
    expectEdgesWithin(h.regions[1].splits, edgesInside(f.rowEdges, cut, f.image.height), tolerance());
    // Wall rows get one label in both regions, window rows the other: wall, window, wall, ...
    for (const RegionSplit& r : h.regions) {
        ASSERT_EQ(r.segmentLabels.size(), 5u);
        for (std::size_t i = 0; i < r.segmentLabels.size(); ++i) EXPECT_EQ(r.segmentLabels[i], static_cast<int>(i % 2));
    }
}

TEST_P(AutoSplitModes, MetaImageOfTwoFloorBandsSharesLabelsAndColumns) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    // Two disconnected bands of different heights, each one floor of windows with some wall
    // above and below: their columns have different lengths and are resampled to one.
    const PixelRect a{0, f.rowEdges[0] - 20, f.image.width, f.rowEdges[1] - f.rowEdges[0] + 40};
    const PixelRect b{0, f.rowEdges[4] - 25, f.image.width, f.rowEdges[5] - f.rowEdges[4] + 50};
    const std::vector<PixelRect> regions = {a, b};
    const SplitResult v = autoSplit(f.image, regions, SplitDirection::Vertical, defaultAutoSplitParams(GetParam()));
    ASSERT_EQ(v.regions.size(), 2u);
    expectEdgesWithin(v.regions[0].splits, f.columnEdges, tolerance());
    expectEdgesWithin(v.regions[1].splits, f.columnEdges, tolerance());
    // The same kind of column has the same label in both regions.
    EXPECT_EQ(v.regions[0].segmentLabels, v.regions[1].segmentLabels);
    EXPECT_EQ(v.rowLabels.size(), static_cast<std::size_t>(2 * f.image.width));
}

std::string modeName(const ::testing::TestParamInfo<AutoSplitMode>& param) {
    return param.param == AutoSplitMode::Paper ? "Paper" : param.param == AutoSplitMode::Improved ? "Improved" : "Grid";
}

INSTANTIATE_TEST_SUITE_P(All, AutoSplitModes, ::testing::Values(AutoSplitMode::Paper, AutoSplitMode::Improved, AutoSplitMode::Grid), modeName);

TEST(AutoSplitGrid, RanksAlternativesBestFirstAndTheBestIsTheResult) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    const PixelRect whole{0, 0, f.image.width, f.image.height};
    const AutoSplitParams p = defaultAutoSplitParams(AutoSplitMode::Grid);
    EXPECT_EQ(p.k, 0) << "the default chooses k itself";
    const SplitResult h = autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, p);
    ASSERT_GE(h.alternatives.size(), 2u);
    EXPECT_EQ(h.alternatives[0].regions[0].splits, h.regions[0].splits);
    EXPECT_EQ(h.alternatives[0].regions[0].segmentLabels, h.regions[0].segmentLabels);
    for (std::size_t i = 1; i < h.alternatives.size(); ++i) {
        EXPECT_LE(h.alternatives[i - 1].score, h.alternatives[i].score);
        EXPECT_NE(h.alternatives[i - 1].description, h.alternatives[i].description);
    }
    // Two kinds of row (wall, window) on this façade: k = 2 is chosen, and a lattice of 4 floors found.
    EXPECT_EQ(h.alternatives[0].k, 2);
    EXPECT_NE(h.alternatives[0].description.find("lattice"), std::string::npos) << h.alternatives[0].description;
    // Forcing k keeps every alternative at that k.
    AutoSplitParams k3 = p;
    k3.k = 3;
    for (const SplitAlternative& a : autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, k3).alternatives) EXPECT_EQ(a.k, 3);
}

// The optional per-floor localisation of the columns (floorRefineV): the floors are split again as
// a meta-image and every column line moves to their median; on a regular façade that is where the
// whole-height split put it, so the window sides stay found, and on two regions each keeps its own.
TEST(AutoSplitGrid, FloorRefinedColumnsKeepTheWindowSides) {
    for (bool shadow : {false, true}) {
        FacadeParams fp = noisyFacade();
        fp.shadow = shadow;
        const GeneratedFacade f = generateFacade(fp);
        AutoSplitParams p = defaultAutoSplitParams(AutoSplitMode::Grid);
        p.grid.floorRefineV = 0.02;
        SCOPED_TRACE(shadow ? "with shadow" : "no shadow");
        const PixelRect whole{0, 0, f.image.width, f.image.height};
        const SplitResult v = autoSplit(f.image, std::span(&whole, 1), SplitDirection::Vertical, p);
        expectEdgesWithin(v.regions[0].splits, f.columnEdges, 7);
        const int half = f.image.width / 2;
        const PixelRect two[] = {{0, 0, half, f.image.height}, {half, 0, f.image.width - half, f.image.height}};
        const SplitResult m = autoSplit(f.image, std::span(two), SplitDirection::Vertical, p);
        ASSERT_EQ(m.regions.size(), 2u);
        for (int x : m.regions[0].splits) EXPECT_LT(x, half);
        for (int x : m.regions[1].splits) EXPECT_GE(x, half);
    }
}

TEST(AutoSplitGrid, KZeroIsOnlyForTheGridMode) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    const PixelRect whole{0, 0, f.image.width, f.image.height};
    AutoSplitParams p = defaultAutoSplitParams(AutoSplitMode::Paper);
    p.k = 0;
    EXPECT_THROW(autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, p), InvalidArgumentError);
    p = defaultAutoSplitParams(AutoSplitMode::Grid);
    p.k = -1;
    EXPECT_THROW(autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, p), InvalidArgumentError);
    p.k = 0;
    p.grid.lambda = -1.0;
    EXPECT_THROW(autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, p), InvalidArgumentError);
    const PixelRect thin{0, 0, f.image.width, 2};
    p.grid.lambda = 1.0;
    EXPECT_THROW(autoSplit(f.image, std::span(&thin, 1), SplitDirection::Horizontal, p), InvalidArgumentError);
}

TEST(AutoSplit, DecimatedLowpassIsCloseToTheExactFilter) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    const std::vector<float> exact = lowFrequencyImage(f.image, true);
    const std::vector<float> fast = lowFrequencyImage(f.image, false);
    ASSERT_EQ(exact.size(), fast.size());
    double maxDiff = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
        const double d = std::abs(exact[i] - fast[i]);
        maxDiff = std::max(maxDiff, d);
        sum += d;
    }
    // Grey levels (0..255): the decimated filter is a close stand-in for the 513×385 kernel.
    EXPECT_LT(maxDiff, 3.0);
    EXPECT_LT(sum / exact.size(), 0.5);
}

TEST(AutoSplit, KOneGivesNoSplit) {
    const GeneratedFacade f = generateFacade(noisyFacade());
    const PixelRect whole{0, 0, f.image.width, f.image.height};
    AutoSplitParams p;
    p.k = 1;
    const SplitResult h = autoSplit(f.image, std::span(&whole, 1), SplitDirection::Horizontal, p);
    EXPECT_TRUE(h.regions[0].splits.empty());
    EXPECT_EQ(h.regions[0].segmentLabels, std::vector<int>{0});
}

TEST(AutoSplit, BadInputIsRefused) {
    FacadeParams fp;
    fp.width = 200;
    fp.height = 150;
    fp.floors = 1;
    fp.columns = 1;
    fp.windowWidth = 50;
    fp.windowHeight = 40;
    fp.marginTop = fp.marginBottom = fp.marginLeft = fp.marginRight = 10;
    const ImageRgb8 img = generateFacade(fp).image;
    const AutoSplitParams ok;
    const std::vector<PixelRect> none;
    EXPECT_THROW(autoSplit(img, none, SplitDirection::Horizontal, ok), InvalidArgumentError);
    const PixelRect empty{10, 10, 0, 5};
    EXPECT_THROW(autoSplit(img, std::span(&empty, 1), SplitDirection::Horizontal, ok), InvalidArgumentError);
    const PixelRect outside{150, 100, 100, 20};
    EXPECT_THROW(autoSplit(img, std::span(&outside, 1), SplitDirection::Horizontal, ok), InvalidArgumentError);
    const PixelRect negative{-1, 0, 10, 10};
    EXPECT_THROW(autoSplit(img, std::span(&negative, 1), SplitDirection::Horizontal, ok), InvalidArgumentError);
    const PixelRect thin{0, 0, 200, 3};  // 3 rows, 200 columns
    AutoSplitParams k4;
    k4.k = 4;
    EXPECT_THROW(autoSplit(img, std::span(&thin, 1), SplitDirection::Horizontal, k4), InvalidArgumentError);
    // … but across them (200 columns) it is a region: the strip lies in the plain wall above the
    // window, so the answer is one segment, no split.
    const SplitResult across = autoSplit(img, std::span(&thin, 1), SplitDirection::Vertical, k4);
    ASSERT_EQ(across.regions.size(), 1u);
    EXPECT_TRUE(across.regions[0].splits.empty());
    EXPECT_EQ(across.regions[0].segmentLabels, std::vector<int>{0});
    EXPECT_EQ(across.rowLabels.size(), 200u);
    AutoSplitParams bad;
    bad.k = 0;
    const PixelRect whole{0, 0, 200, 150};
    EXPECT_THROW(autoSplit(img, std::span(&whole, 1), SplitDirection::Horizontal, bad), InvalidArgumentError);
    bad = AutoSplitParams{};
    bad.lambda = -1.0;
    EXPECT_THROW(autoSplit(img, std::span(&whole, 1), SplitDirection::Horizontal, bad), InvalidArgumentError);
    bad.lambda = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(autoSplit(img, std::span(&whole, 1), SplitDirection::Horizontal, bad), InvalidArgumentError);
    EXPECT_THROW(autoSplit(ImageRgb8{}, std::span(&whole, 1), SplitDirection::Horizontal, ok), InvalidArgumentError);
    // A one-row region is fine for k = 1 and 2 … but 1 row cannot hold 2 clusters.
    const PixelRect oneRow{0, 5, 200, 1};
    AutoSplitParams k1;
    k1.k = 1;
    const SplitResult one = autoSplit(img, std::span(&oneRow, 1), SplitDirection::Horizontal, k1);
    ASSERT_EQ(one.regions.size(), 1u);
    EXPECT_TRUE(one.regions[0].splits.empty());
    EXPECT_EQ(one.regions[0].segmentLabels, std::vector<int>{0});
    EXPECT_EQ(one.rowLabels, std::vector<int>{0});
    EXPECT_THROW(autoSplit(img, std::span(&oneRow, 1), SplitDirection::Horizontal, ok), InvalidArgumentError);
}

}  // namespace
}  // namespace fenestra
