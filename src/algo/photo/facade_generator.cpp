#include "algo/photo/facade_generator.h"

#include "io/image_io.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fenestra {
namespace {

struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
};

void check(bool ok, const std::string& what) {
    if (!ok) throw InvalidArgumentError("facade generator: " + what);
}

}  // namespace

GeneratedFacade generateFacade(const FacadeParams& p) {
    check(p.width > 0 && p.height > 0, "image size must be positive");
    check(p.floors >= 1 && p.columns >= 1, "need at least one floor and one column");
    check(p.marginTop >= 0 && p.marginBottom >= 0 && p.marginLeft >= 0 && p.marginRight >= 0, "margins must be >= 0");
    const int gridW = p.width - p.marginLeft - p.marginRight;
    const int gridH = p.height - p.marginTop - p.marginBottom;
    check(gridW > 0 && gridH > 0, "margins leave no room for windows");
    const int bayW = gridW / p.columns;
    const int bayH = gridH / p.floors;
    check(p.windowWidth >= 1 && p.windowHeight >= 1, "window size must be positive");
    check(p.windowWidth < bayW && p.windowHeight < bayH,
          "windows (" + std::to_string(p.windowWidth) + "x" + std::to_string(p.windowHeight) + ") do not fit their bays (" +
              std::to_string(bayW) + "x" + std::to_string(bayH) + ")");
    check(p.frameWidth >= 0 && 2 * p.frameWidth < std::min(p.windowWidth, p.windowHeight), "frame too wide");
    check(std::isfinite(p.noiseSigma) && p.noiseSigma >= 0.0 && p.noiseSigma <= 100.0, "noise sigma must be in [0, 100]");
    check(std::isfinite(p.illumination) && p.illumination >= 0.0 && p.illumination <= 1.0,
          "illumination must be in [0, 1]");
    check(p.glassGradient >= 0 && p.glassGradient <= 255, "glass gradient must be in [0, 255]");

    GeneratedFacade out;
    out.image = ImageRgb8(p.width, p.height);
    std::vector<int> winX, winY;
    for (int c = 0; c < p.columns; ++c) winX.push_back(p.marginLeft + c * bayW + (bayW - p.windowWidth) / 2);
    for (int f = 0; f < p.floors; ++f) winY.push_back(p.marginTop + f * bayH + (bayH - p.windowHeight) / 2);
    for (int y : winY)
        for (int x : winX) out.windows.push_back({x, y, p.windowWidth, p.windowHeight});
    for (int y : winY) {
        out.rowEdges.push_back(y);
        out.rowEdges.push_back(y + p.windowHeight);
    }
    for (int x : winX) {
        out.columnEdges.push_back(x);
        out.columnEdges.push_back(x + p.windowWidth);
    }

    // Per-pixel class maps along each axis keep the paint loop simple: which window column/floor
    // a coordinate falls in (-1 = wall) and where inside it.
    auto classify = [](int n, const std::vector<int>& starts, int size) {
        std::vector<int> at(static_cast<std::size_t>(n), -1);
        for (int s : starts)
            for (int i = s; i < s + size && i < n; ++i) at[static_cast<std::size_t>(i)] = i - s;
        return at;
    };
    const std::vector<int> inX = classify(p.width, winX, p.windowWidth);
    const std::vector<int> inY = classify(p.height, winY, p.windowHeight);

    // Fixed-point parameters: brightness factor in 1/4096, noise scale in 1/1000 (x sqrt(3) makes
    // the Irwin–Hall sum of 4 uniforms have standard deviation sigma).
    const long long illum = std::llround(p.illumination * 4096.0);
    const long long noiseScale = std::llround(p.noiseSigma * std::sqrt(3.0) * 1000.0);
    const long long diag = static_cast<long long>(p.width) + p.height;
    check(p.noiseGrain >= 1 && p.noiseGrain <= 64, "noise grain must be in [1, 64]");
    const long long cellsX = (p.width + p.noiseGrain - 1) / p.noiseGrain;
    const int innerH = p.windowHeight - 2 * p.frameWidth;
    for (int y = 0; y < p.height; ++y) {
        for (int x = 0; x < p.width; ++x) {
            Rgb8 base = p.wall;
            const int ix = inX[static_cast<std::size_t>(x)];
            const int iy = inY[static_cast<std::size_t>(y)];
            if (ix >= 0 && iy >= 0) {
                const bool isFrame = ix < p.frameWidth || iy < p.frameWidth || ix >= p.windowWidth - p.frameWidth ||
                                     iy >= p.windowHeight - p.frameWidth;
                if (isFrame) {
                    base = p.frame;
                } else {
                    const int dark = innerH > 1 ? p.glassGradient * (iy - p.frameWidth) / (innerH - 1) : 0;
                    base = {static_cast<std::uint8_t>(std::max(0, p.glass.r - dark)),
                            static_cast<std::uint8_t>(std::max(0, p.glass.g - dark)),
                            static_cast<std::uint8_t>(std::max(0, p.glass.b - dark))};
                }
            }
            // factor = 1 + illumination * (t - 1/2), t = (x + y) / (w + h) in [0, 1)
            long long factor = 4096 + illum * (2 * (static_cast<long long>(x) + y) - diag) / (2 * diag);
            if (p.shadow && 4 * x < p.width + 2 * (p.height - y) * p.width / (3 * p.height)) factor = factor * 65 / 100;
            std::uint8_t* px = out.image.at(x, y);
            const std::uint8_t chans[3] = {base.r, base.g, base.b};
            for (int c = 0; c < 3; ++c) {
                long long v = chans[c] * factor / 4096;
                if (noiseScale > 0) {
                    // Position-hashed, so a grain cell shares its noise and the stream is order-free.
                    const long long cell = (static_cast<long long>(y / p.noiseGrain) * cellsX + x / p.noiseGrain) * 3 + c;
                    SplitMix64 rng{p.seed * 0x2545F4914F6CDD1Dull + static_cast<std::uint64_t>(cell)};
                    const std::uint64_t r = rng.next();
                    const long long s = static_cast<long long>(r & 0xFFFF) + static_cast<long long>((r >> 16) & 0xFFFF) +
                                        static_cast<long long>((r >> 32) & 0xFFFF) + static_cast<long long>(r >> 48) -
                                        2 * 65535;  // in [-131070, 131070], sd = 65535/sqrt(3)
                    const long long num = s * noiseScale;
                    const long long den = 65535LL * 1000LL;
                    v += (num >= 0 ? num + den / 2 : num - den / 2) / den;  // rounded half away from zero
                }
                px[c] = static_cast<std::uint8_t>(std::clamp<long long>(v, 0, 255));
            }
        }
    }
    return out;
}

void saveFacadePng(const std::string& path, const ImageRgb8& image) {
    if (image.empty()) throw IoError(path, "cannot write an empty image");
    ImageWriteOptions o;
    o.pngCompression = 9;
    o.pngFiltered = true;
    saveImage(path, image, o);
}

std::string facadeTruthJson(const FacadeParams& p, const GeneratedFacade& f) {
    nlohmann::json j;
    auto rgb = [](const Rgb8& c) { return nlohmann::json::array({c.r, c.g, c.b}); };
    j["params"] = {{"width", p.width},
                   {"height", p.height},
                   {"floors", p.floors},
                   {"columns", p.columns},
                   {"marginTop", p.marginTop},
                   {"marginBottom", p.marginBottom},
                   {"marginLeft", p.marginLeft},
                   {"marginRight", p.marginRight},
                   {"windowWidth", p.windowWidth},
                   {"windowHeight", p.windowHeight},
                   {"frameWidth", p.frameWidth},
                   {"wall", rgb(p.wall)},
                   {"frame", rgb(p.frame)},
                   {"glass", rgb(p.glass)},
                   {"glassGradient", p.glassGradient},
                   {"noiseSigma", p.noiseSigma},
                   {"noiseGrain", p.noiseGrain},
                   {"illumination", p.illumination},
                   {"shadow", p.shadow},
                   {"seed", p.seed}};
    nlohmann::json wins = nlohmann::json::array();
    for (const PixelRect& r : f.windows) wins.push_back({r.x, r.y, r.w, r.h});
    j["windows"] = wins;
    j["rowEdges"] = f.rowEdges;
    j["columnEdges"] = f.columnEdges;
    return j.dump(2) + "\n";
}

FacadeParams facadeParamsFromJson(const std::string& text, const std::string& sourceName) {
    FacadeParams p;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        const nlohmann::json& q = j.at("params");
        auto get = [&](const char* key, auto& v) {
            if (q.contains(key)) q.at(key).get_to(v);
        };
        auto getRgb = [&](const char* key, Rgb8& c) {
            if (!q.contains(key)) return;
            const auto& a = q.at(key);
            if (!a.is_array() || a.size() != 3) throw ParseError(sourceName, key, "expected [r, g, b]");
            c = {a[0].get<std::uint8_t>(), a[1].get<std::uint8_t>(), a[2].get<std::uint8_t>()};
        };
        get("width", p.width);
        get("height", p.height);
        get("floors", p.floors);
        get("columns", p.columns);
        get("marginTop", p.marginTop);
        get("marginBottom", p.marginBottom);
        get("marginLeft", p.marginLeft);
        get("marginRight", p.marginRight);
        get("windowWidth", p.windowWidth);
        get("windowHeight", p.windowHeight);
        get("frameWidth", p.frameWidth);
        getRgb("wall", p.wall);
        getRgb("frame", p.frame);
        getRgb("glass", p.glass);
        get("glassGradient", p.glassGradient);
        get("noiseSigma", p.noiseSigma);
        get("noiseGrain", p.noiseGrain);
        get("illumination", p.illumination);
        get("shadow", p.shadow);
        get("seed", p.seed);
    } catch (const nlohmann::json::exception& e) {
        throw ParseError(sourceName, "", std::string("not a façade truth file: ") + e.what());
    }
    return p;
}

}  // namespace fenestra
