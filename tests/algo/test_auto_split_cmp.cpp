// The auto-split default on real façade photos: CMP 61-120, the half the defaults were NOT tuned
// on (docs/autosplit.md), scored like ../shared/tools/score_splits_cmp.py. Skips when the shared
// data is absent. The floors are the measured F1 (h 0.731, v 0.667 on 61-120; 0.760 / 0.752 on
// 1-60) rounded down by about 0.01.
#include "algo/photo/auto_split.h"
#include "common/cmp_facades.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fenestra {
namespace {

struct HalfScore {
    cmp::Counts h, v;
};

HalfScore scoreDefault(int first, int last) {
    HalfScore s;
    const auto samples = cmp::loadSamples(std::string(FENESTRA_SHARED_DATA) + "/cmp", first, last);
    const AutoSplitParams p = defaultAutoSplitParams(AutoSplitMode::Grid);
    for (const cmp::Sample& smp : samples) {
        const PixelRect whole{0, 0, smp.image.width, smp.image.height};
        const SplitResult h = autoSplit(smp.image, std::span(&whole, 1), SplitDirection::Horizontal, p);
        cmp::score(s.h, h.regions[0].splits, smp.truthH, smp.image.height);
        const SplitResult v = autoSplit(smp.image, std::span(&whole, 1), SplitDirection::Vertical, p);
        cmp::score(s.v, v.regions[0].splits, smp.truthV, smp.image.width);
    }
    return s;
}

TEST(AutoSplitCmp, DefaultKeepsItsHeldOutF1) {
    if (!std::filesystem::exists(std::string(FENESTRA_SHARED_DATA) + "/cmp/cmp_b0061.xml")) GTEST_SKIP() << "no CMP data";
    const HalfScore held = scoreDefault(61, 120);
    ASSERT_GT(held.h.truth, 300);  // 60 images' window edges, not an empty read
    EXPECT_GE(held.h.f1(), 0.72) << "h: tp " << held.h.tp << " pred " << held.h.pred << " truth " << held.h.truth;
    EXPECT_GE(held.v.f1(), 0.655) << "v: tp " << held.v.tp << " pred " << held.v.pred << " truth " << held.v.truth;
}

TEST(AutoSplitCmp, DefaultKeepsItsF1OnTheTuningHalf) {
    if (!std::filesystem::exists(std::string(FENESTRA_SHARED_DATA) + "/cmp/cmp_b0001.xml")) GTEST_SKIP() << "no CMP data";
    const HalfScore tuned = scoreDefault(1, 60);
    EXPECT_GE(tuned.h.f1(), 0.75);
    EXPECT_GE(tuned.v.f1(), 0.74);
}

}  // namespace
}  // namespace fenestra
