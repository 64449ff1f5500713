#pragma once
// A COPC test file made by our writer: points on the five outer faces (four walls and the roof)
// of a 100 m x 60 m x 30 m block at a georeferenced offset, PDRF 6, millimetre scale, with RGB-free
// records. Used by the COPC streaming tests (tests/io, tests/app).

#include "io/laz/copc_writer.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace fenestra::test {

struct CopcBlock {
    static constexpr double kX0 = 500000.0, kY0 = 5400000.0, kZ0 = 100.0;  // block's min corner
    static constexpr double kW = 100.0, kD = 60.0, kH = 30.0;
    std::vector<glm::dvec3> points;  // world coordinates, as written (millimetres)
    laz::CopcWriteResult written;
};

/// Writes `n` points to `path` with nodes of at most `leafCapacity` points.
inline CopcBlock writeCopcBlock(const std::string& path, std::size_t n, uint32_t leafCapacity = 3000, uint32_t sample = 1500) {
    CopcBlock b;
    laz::LasHeader h;
    h.pdrf = 6;
    h.recordLength = 30;
    h.scale[0] = h.scale[1] = h.scale[2] = 0.001;
    h.offset[0] = CopcBlock::kX0;
    h.offset[1] = CopcBlock::kY0;
    h.offset[2] = CopcBlock::kZ0;
    std::vector<uint8_t> recs(n * 30, 0);
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double areas[5] = {CopcBlock::kW * CopcBlock::kH, CopcBlock::kW * CopcBlock::kH, CopcBlock::kD * CopcBlock::kH,
                             CopcBlock::kD * CopcBlock::kH, CopcBlock::kW * CopcBlock::kD};
    const double total = areas[0] + areas[1] + areas[2] + areas[3] + areas[4];
    for (std::size_t i = 0; i < n; ++i) {
        double pick = u(rng) * total;
        int face = 0;
        while (face < 4 && pick > areas[face]) pick -= areas[face++];
        const double s = u(rng), t = u(rng);
        glm::dvec3 p;
        switch (face) {
            case 0: p = {s * CopcBlock::kW, 0.0, t * CopcBlock::kH}; break;
            case 1: p = {s * CopcBlock::kW, CopcBlock::kD, t * CopcBlock::kH}; break;
            case 2: p = {0.0, s * CopcBlock::kD, t * CopcBlock::kH}; break;
            case 3: p = {CopcBlock::kW, s * CopcBlock::kD, t * CopcBlock::kH}; break;
            default: p = {s * CopcBlock::kW, t * CopcBlock::kD, CopcBlock::kH}; break;
        }
        const int32_t X = int32_t(std::lround(p.x * 1000)), Y = int32_t(std::lround(p.y * 1000)), Z = int32_t(std::lround(p.z * 1000));
        uint8_t* r = recs.data() + i * 30;
        std::memcpy(r, &X, 4);
        std::memcpy(r + 4, &Y, 4);
        std::memcpy(r + 8, &Z, 4);
        const uint16_t intensity = uint16_t(50 + face * 100);
        std::memcpy(r + 12, &intensity, 2);
        r[14] = 0x11;
        r[16] = 6;  // building
        const double gps = 2.0e5 + double(i) * 1e-4;
        std::memcpy(r + 22, &gps, 8);
        b.points.emplace_back(X * 0.001 + CopcBlock::kX0, Y * 0.001 + CopcBlock::kY0, Z * 0.001 + CopcBlock::kZ0);
    }
    laz::CopcWriteOptions opt;
    opt.leafCapacity = leafCapacity;
    opt.samplePerNode = sample;
    b.written = laz::writeCopc(path, h, recs.data(), n, opt);
    return b;
}

}  // namespace fenestra::test
