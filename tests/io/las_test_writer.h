#pragma once
// A minimal LAS writer for tests only (Fenestra does not write LAS): header 1.2 or 1.4, point
// formats 0–10, scale/offset, and an extra-bytes VLR with typed, optionally scaled dimensions.

#include "io_test_util.h"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace fenestra::test {

struct LasExtraDim {
    std::string name;
    int type = 9;  // 1..10 as in the LAS spec (9 = float, 4 = short, …)
    double scale = 0.0;  // 0: no scale option
    std::vector<double> values;  // stored values (already divided by scale when scale != 0)
};

struct LasSpec {
    int minor = 2;
    int format = 0;
    glm::dvec3 scale{0.001}, offset{0.0};
    std::vector<glm::dvec3> points;
    std::vector<std::uint16_t> intensity;
    std::vector<std::array<std::uint16_t, 3>> rgb;
    std::vector<std::uint8_t> classification;
    std::vector<LasExtraDim> extras;
    bool compressedBit = false;
};

inline std::size_t lasBaseSize(int format) {
    static constexpr std::size_t s[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
    return s[format];
}

inline std::size_t lasExtraSize(int type) {
    static constexpr std::size_t s[11] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
    return s[type];
}

template <class T>
void putAt(std::string& s, std::size_t off, T v) {
    std::memcpy(s.data() + off, &v, sizeof(T));
}

inline std::string makeLas(const LasSpec& spec) {
    const std::size_t headerSize = spec.minor >= 4 ? 375 : 227;
    std::size_t extraBytes = 0;
    for (const auto& e : spec.extras) extraBytes += lasExtraSize(e.type);
    const std::size_t recLen = lasBaseSize(spec.format) + extraBytes;
    std::string vlr;
    if (!spec.extras.empty()) {
        std::string desc(192 * spec.extras.size(), '\0');
        for (std::size_t k = 0; k < spec.extras.size(); ++k) {
            const auto& e = spec.extras[k];
            const std::size_t b = 192 * k;
            desc[b + 2] = static_cast<char>(e.type);
            desc[b + 3] = static_cast<char>(e.scale != 0.0 ? 8 : 0);
            std::memcpy(desc.data() + b + 4, e.name.data(), std::min<std::size_t>(e.name.size(), 32));
            if (e.scale != 0.0) putAt<double>(desc, b + 112, e.scale);
        }
        vlr.assign(54, '\0');
        std::memcpy(vlr.data() + 2, "LASF_Spec", 9);
        putAt<std::uint16_t>(vlr, 18, 4);
        putAt<std::uint16_t>(vlr, 20, static_cast<std::uint16_t>(desc.size()));
        vlr += desc;
    }
    std::string h(headerSize, '\0');
    std::memcpy(h.data(), "LASF", 4);
    h[24] = 1;
    h[25] = static_cast<char>(spec.minor);
    putAt<std::uint16_t>(h, 94, static_cast<std::uint16_t>(headerSize));
    putAt<std::uint32_t>(h, 96, static_cast<std::uint32_t>(headerSize + vlr.size()));
    putAt<std::uint32_t>(h, 100, spec.extras.empty() ? 0u : 1u);
    h[104] = static_cast<char>(spec.format | (spec.compressedBit ? 0x80 : 0));
    putAt<std::uint16_t>(h, 105, static_cast<std::uint16_t>(recLen));
    putAt<std::uint32_t>(h, 107, spec.format >= 6 ? 0u : static_cast<std::uint32_t>(spec.points.size()));
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : spec.points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    for (int k = 0; k < 3; ++k) {
        putAt<double>(h, 131 + 8 * k, spec.scale[k]);
        putAt<double>(h, 155 + 8 * k, spec.offset[k]);
        putAt<double>(h, 179 + 16 * k, hi[k]);
        putAt<double>(h, 187 + 16 * k, lo[k]);
    }
    if (spec.minor >= 4) putAt<std::uint64_t>(h, 247, spec.points.size());
    std::string out = h + vlr;
    const bool legacy = spec.format <= 5;
    const std::size_t rgbOff = spec.format == 2 ? 20 : (legacy ? 28 : 30);
    const bool hasRgb = spec.format == 2 || spec.format == 3 || spec.format == 5 || spec.format == 7 || spec.format == 8 ||
                        spec.format == 10;
    for (std::size_t i = 0; i < spec.points.size(); ++i) {
        std::string r(recLen, '\0');
        for (int k = 0; k < 3; ++k)
            putAt<std::int32_t>(r, 4 * k, static_cast<std::int32_t>(std::llround((spec.points[i][k] - spec.offset[k]) / spec.scale[k])));
        if (!spec.intensity.empty()) putAt<std::uint16_t>(r, 12, spec.intensity[i]);
        r[14] = static_cast<char>(legacy ? (1 | (2 << 3)) : (1 | (2 << 4)));
        if (!spec.classification.empty()) r[legacy ? 15 : 16] = static_cast<char>(spec.classification[i]);
        if (hasRgb && !spec.rgb.empty())
            for (int k = 0; k < 3; ++k) putAt<std::uint16_t>(r, rgbOff + 2 * k, spec.rgb[i][k]);
        std::size_t off = lasBaseSize(spec.format);
        for (const auto& e : spec.extras) {
            const double v = e.values[i];
            switch (e.type) {
                case 1: r[off] = static_cast<char>(static_cast<std::uint8_t>(v)); break;
                case 3: putAt<std::uint16_t>(r, off, static_cast<std::uint16_t>(v)); break;
                case 4: putAt<std::int16_t>(r, off, static_cast<std::int16_t>(v)); break;
                case 6: putAt<std::int32_t>(r, off, static_cast<std::int32_t>(v)); break;
                case 9: putAt<float>(r, off, static_cast<float>(v)); break;
                case 10: putAt<double>(r, off, v); break;
                default: break;
            }
            off += lasExtraSize(e.type);
        }
        out += r;
    }
    return out;
}

}  // namespace fenestra::test
