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

class AutoSplitModes : public ::testing::TestWithParam<AutoSplitMode> {};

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
        expectEdgesWithin(h.regions[0].splits, f.rowEdges, 1);
        // wall / window / wall … alternate, wall first
        ASSERT_EQ(h.regions[0].segmentLabels.size(), f.rowEdges.size() + 1);
        for (std::size_t i = 0; i < h.regions[0].segmentLabels.size(); ++i)
            EXPECT_EQ(h.regions[0].segmentLabels[i], static_cast<int>(i % 2));
        EXPECT_EQ(h.rowLabels.size(), static_cast<std::size_t>(f.image.height));
        const SplitResult v = autoSplit(f.image, std::span(&whole, 1), SplitDirection::Vertical, p);
        expectEdgesWithin(v.regions[0].splits, f.columnEdges, 1);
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
        expectEdgesWithin(exact.regions[0].splits, d == SplitDirection::Horizontal ? f.rowEdges : f.columnEdges, 1);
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
    expectEdgesWithin(h.regions[0].splits, edgesInside(f.rowEdges, 0, cut), 1);
    expectEdgesWithin(h.regions[1].splits, edgesInside(f.rowEdges, cut, f.image.height), 1);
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
    expectEdgesWithin(v.regions[0].splits, f.columnEdges, 1);
    expectEdgesWithin(v.regions[1].splits, f.columnEdges, 1);
    // The same kind of column has the same label in both regions.
    EXPECT_EQ(v.regions[0].segmentLabels, v.regions[1].segmentLabels);
    EXPECT_EQ(v.rowLabels.size(), static_cast<std::size_t>(2 * f.image.width));
}

std::string modeName(const ::testing::TestParamInfo<AutoSplitMode>& param) {
    return param.param == AutoSplitMode::Paper ? "Paper" : "Improved";
}

INSTANTIATE_TEST_SUITE_P(Both, AutoSplitModes, ::testing::Values(AutoSplitMode::Paper, AutoSplitMode::Improved), modeName);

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
    EXPECT_NO_THROW(autoSplit(img, std::span(&thin, 1), SplitDirection::Vertical, k4));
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
    EXPECT_NO_THROW(autoSplit(img, std::span(&oneRow, 1), SplitDirection::Horizontal, k1));
    EXPECT_THROW(autoSplit(img, std::span(&oneRow, 1), SplitDirection::Horizontal, ok), InvalidArgumentError);
}

}  // namespace
}  // namespace fenestra
