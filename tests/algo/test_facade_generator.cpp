// The procedural façade generator: truth consistent with the pixels, determinism, bundled sample.
#include "algo/photo/facade_generator.h"

#include "io/image_io.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fenestra {
namespace {

TEST(FacadeGenerator, TruthMatchesThePixels) {
    FacadeParams p;
    p.noiseSigma = 0.0;
    p.illumination = 0.0;
    const GeneratedFacade f = generateFacade(p);
    ASSERT_EQ(f.image.width, p.width);
    ASSERT_EQ(f.image.height, p.height);
    ASSERT_EQ(f.windows.size(), static_cast<std::size_t>(p.floors * p.columns));
    ASSERT_EQ(f.rowEdges.size(), static_cast<std::size_t>(2 * p.floors));
    ASSERT_EQ(f.columnEdges.size(), static_cast<std::size_t>(2 * p.columns));
    EXPECT_TRUE(std::is_sorted(f.rowEdges.begin(), f.rowEdges.end()));
    auto eq = [](const std::uint8_t* px, const Rgb8& c) { return px[0] == c.r && px[1] == c.g && px[2] == c.b; };
    for (const PixelRect& w : f.windows) {
        // frame on the border, glass inside, wall just outside
        EXPECT_TRUE(eq(f.image.at(w.x, w.y), p.frame));
        EXPECT_TRUE(eq(f.image.at(w.x + w.w - 1, w.y + w.h - 1), p.frame));
        EXPECT_TRUE(eq(f.image.at(w.x + w.w / 2, w.y + p.frameWidth), p.glass));
        EXPECT_TRUE(eq(f.image.at(w.x - 1, w.y), p.wall));
        EXPECT_TRUE(eq(f.image.at(w.x, w.y + w.h), p.wall));
    }
    EXPECT_TRUE(eq(f.image.at(0, 0), p.wall));
}

TEST(FacadeGenerator, DeterministicAndSeedDependent) {
    FacadeParams p;
    p.width = 300;
    p.height = 200;
    p.floors = 2;
    p.columns = 3;
    p.marginTop = p.marginBottom = p.marginLeft = p.marginRight = 10;
    p.windowWidth = 40;
    p.windowHeight = 50;
    p.shadow = true;
    const GeneratedFacade a = generateFacade(p);
    const GeneratedFacade b = generateFacade(p);
    EXPECT_EQ(a.image.data, b.image.data);
    p.seed = 2;
    EXPECT_NE(generateFacade(p).image.data, a.image.data);
}

TEST(FacadeGenerator, JsonRoundTrip) {
    FacadeParams p;
    p.width = 320;
    p.height = 240;
    p.floors = 2;
    p.columns = 2;
    p.windowWidth = 50;
    p.windowHeight = 40;
    p.seed = 99;
    p.noiseSigma = 3.5;
    p.shadow = true;
    const GeneratedFacade f = generateFacade(p);
    const FacadeParams q = facadeParamsFromJson(facadeTruthJson(p, f), "mem");
    EXPECT_EQ(generateFacade(q).image.data, f.image.data);
    EXPECT_THROW(facadeParamsFromJson("{not json", "broken.json"), ParseError);
    EXPECT_THROW(facadeParamsFromJson("{}", "empty.json"), ParseError);
}

TEST(FacadeGenerator, BadParameters) {
    FacadeParams p;
    p.windowWidth = 1000;
    EXPECT_THROW(generateFacade(p), InvalidArgumentError);
    p = FacadeParams{};
    p.floors = 0;
    EXPECT_THROW(generateFacade(p), InvalidArgumentError);
    p = FacadeParams{};
    p.noiseSigma = -1;
    EXPECT_THROW(generateFacade(p), InvalidArgumentError);
    p = FacadeParams{};
    p.width = 0;
    EXPECT_THROW(generateFacade(p), InvalidArgumentError);
}

TEST(FacadeGenerator, ReproducesTheBundledSample) {
    const std::string dir = std::string(FENESTRA_SOURCE_DIR) + "/assets/";
    const std::string truthPath = dir + "facade_sample_truth.json";
    ASSERT_TRUE(std::filesystem::exists(truthPath)) << truthPath;
    const std::string truth = readFile(truthPath);
    const FacadeParams p = facadeParamsFromJson(truth, truthPath);
    const GeneratedFacade f = generateFacade(p);
    const ImageRgb8 png = loadImage(dir + "facade_sample.png");
    ASSERT_EQ(png.width, f.image.width);
    ASSERT_EQ(png.height, f.image.height);
    EXPECT_TRUE(png.data == f.image.data) << "assets/facade_sample.png no longer matches its seed";
    EXPECT_EQ(facadeTruthJson(p, f), truth);
}

}  // namespace
}  // namespace fenestra
