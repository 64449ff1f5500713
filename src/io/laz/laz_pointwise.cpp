// Item codecs of LAZ compressors 1 and 2, written from the format's description (LASzip's
// item versions 1 and 2): each item predicts its fields from the previous point of the chunk and
// codes the difference with adaptive models. The models and prediction contexts below define the
// bit stream, so the choices (which context, which predictor) follow LASzip exactly; the comments
// say what each one models.
//
// Speed: every item codec is a concrete class with inline decode/encode, dispatched per item by a
// switch over a small op list (no virtual call per field or per item).

#include "io/laz/laz_pointwise.h"

#include "io/laz/arithmetic_coder.h"
#include "io/laz/integer_compressor.h"
#include "io/laz/streaming_median.h"

#include <array>
#include <cstring>
#include <memory>
#include <type_traits>

namespace fenestra::laz {
namespace {

// ---- little-endian field access ----------------------------------------------------------------

inline int32_t ld32(const uint8_t* p) { return loadLE<int32_t>(p); }
inline uint32_t ldu32(const uint8_t* p) { return loadLE<uint32_t>(p); }
inline uint16_t ld16(const uint8_t* p) { return loadLE<uint16_t>(p); }
inline uint64_t ld64(const uint8_t* p) { return loadLE<uint64_t>(p); }
inline void st32(uint8_t* p, uint32_t v) { std::memcpy(p, &v, 4); }
inline void st16(uint8_t* p, uint16_t v) { std::memcpy(p, &v, 2); }
inline void st64(uint8_t* p, uint64_t v) { std::memcpy(p, &v, 8); }

inline int32_t clamp8(int32_t v) { return v < 0 ? 0 : (v > 255 ? 255 : v); }
inline int32_t wrapAdd(int32_t a, int32_t b) { return int32_t(uint32_t(a) + uint32_t(b)); }
inline int32_t wrapSub(int32_t a, int32_t b) { return int32_t(uint32_t(a) - uint32_t(b)); }
inline int32_t wrapMul(int32_t a, int32_t b) { return int32_t(uint32_t(a) * uint32_t(b)); }

// Return-number contexts. Files with correctly filled return number r and number of returns n use
// only the upper-left part; the rest maps the "impossible" (r, n) pairs some writers produce to
// separate contexts so they do not spoil the regular ones.
constexpr uint8_t kReturnMap[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8}, {14, 0, 1, 3, 6, 10, 10, 9},   {13, 1, 2, 4, 7, 11, 11, 10},
    {12, 3, 4, 5, 8, 12, 12, 11},   {11, 6, 7, 8, 9, 13, 13, 12},  {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14}, {8, 9, 10, 11, 12, 13, 14, 15}};
// Height context: how far a return is from the last return of its pulse, |n - r|.
inline uint32_t returnLevel(uint32_t n, uint32_t r) { return n > r ? n - r : r - n; }


/// 256 symbol models indexed by the previous value of a byte, created on first use (most files
/// use a handful of classifications / flag bytes).
class LazyModels {
public:
    SymbolModel& operator[](uint8_t previous) {
        auto& m = m_models[previous];
        if (!m) m = std::make_unique<SymbolModel>(256);
        return *m;
    }
    void reset() {
        for (auto& m : m_models)
            if (m) m->reset();
    }

private:
    std::array<std::unique_ptr<SymbolModel>, 256> m_models;
};

// ================================ item version 2 ================================================

/// POINT10 v2: x/y as differences predicted by the median of recent differences in the same
/// return context, z predicted by the last z at the same return level, the other fields coded only
/// when a 6-bit "changed" mask says so.
class Point10V2 {
public:
    void init(const uint8_t* first) {
        for (int i = 0; i < 16; ++i) {
            m_lastXDiff[i].reset();
            m_lastYDiff[i].reset();
            m_lastIntensity[i] = 0;
        }
        for (int i = 0; i < 8; ++i) m_lastHeight[i] = 0;
        m_changed.reset();
        m_intensity.reset();
        m_scanAngle[0].reset();
        m_scanAngle[1].reset();
        m_pointSource.reset();
        m_bitByte.reset();
        m_classification.reset();
        m_userData.reset();
        m_dx.reset();
        m_dy.reset();
        m_z.reset();
        std::memcpy(m_last, first, 20);
        m_last[12] = m_last[13] = 0;  // the first point's intensity is not a predictor
    }

    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        const uint32_t changed = dec.decodeSymbol(m_changed);
        if (changed & 32) m_last[14] = uint8_t(dec.decodeSymbol(m_bitByte[m_last[14]]));
        const uint32_t r = m_last[14] & 7, n = (m_last[14] >> 3) & 7;
        const uint32_t m = kReturnMap[n][r], l = returnLevel(n, r);
        if (changed) {
            if (changed & 16) {
                const uint16_t v = uint16_t(m_intensity.decompress(dec, m_lastIntensity[m], m < 3 ? m : 3));
                m_lastIntensity[m] = v;
                st16(m_last + 12, v);
            } else {
                st16(m_last + 12, m_lastIntensity[m]);
            }
            if (changed & 8) m_last[15] = uint8_t(dec.decodeSymbol(m_classification[m_last[15]]));
            if (changed & 4) {
                const uint32_t v = dec.decodeSymbol(m_scanAngle[(m_last[14] >> 6) & 1]);
                m_last[16] = uint8_t(v + m_last[16]);
            }
            if (changed & 2) m_last[17] = uint8_t(dec.decodeSymbol(m_userData[m_last[17]]));
            if (changed & 1) st16(m_last + 18, uint16_t(m_pointSource.decompress(dec, ld16(m_last + 18))));
        }
        // x: context "single return" (n == 1).
        int32_t diff = m_dx.decompress(dec, m_lastXDiff[m].get(), n == 1);
        st32(m_last, uint32_t(wrapAdd(ld32(m_last), diff)));
        m_lastXDiff[m].add(diff);
        // y: contexts also by how many bits the x difference needed (even k only).
        uint32_t kb = m_dx.k();
        diff = m_dy.decompress(dec, m_lastYDiff[m].get(), (n == 1) + (kb < 20 ? (kb & ~1u) : 20));
        st32(m_last + 4, uint32_t(wrapAdd(ld32(m_last + 4), diff)));
        m_lastYDiff[m].add(diff);
        // z: absolute, predicted from the last z at the same return level.
        kb = (m_dx.k() + m_dy.k()) / 2;
        const int32_t z = m_z.decompress(dec, m_lastHeight[l], (n == 1) + (kb < 18 ? (kb & ~1u) : 18));
        st32(m_last + 8, uint32_t(z));
        m_lastHeight[l] = z;
        std::memcpy(out, m_last, 20);
    }

    void encode(ArithmeticEncoder& enc, const uint8_t* item) {
        const uint32_t r = item[14] & 7, n = (item[14] >> 3) & 7;
        const uint32_t m = kReturnMap[n][r], l = returnLevel(n, r);
        const uint16_t intensity = ld16(item + 12);
        const uint32_t changed = (uint32_t(m_last[14] != item[14]) << 5) | (uint32_t(m_lastIntensity[m] != intensity) << 4) |
                                 (uint32_t(m_last[15] != item[15]) << 3) | (uint32_t(m_last[16] != item[16]) << 2) |
                                 (uint32_t(m_last[17] != item[17]) << 1) | uint32_t(ld16(m_last + 18) != ld16(item + 18));
        enc.encodeSymbol(m_changed, changed);
        if (changed & 32) enc.encodeSymbol(m_bitByte[m_last[14]], item[14]);
        if (changed & 16) {
            m_intensity.compress(enc, m_lastIntensity[m], intensity, m < 3 ? m : 3);
            m_lastIntensity[m] = intensity;
        }
        if (changed & 8) enc.encodeSymbol(m_classification[m_last[15]], item[15]);
        if (changed & 4) enc.encodeSymbol(m_scanAngle[(item[14] >> 6) & 1], uint8_t(item[16] - m_last[16]));
        if (changed & 2) enc.encodeSymbol(m_userData[m_last[17]], item[17]);
        if (changed & 1) m_pointSource.compress(enc, ld16(m_last + 18), ld16(item + 18));
        int32_t diff = wrapSub(ld32(item), ld32(m_last));
        m_dx.compress(enc, m_lastXDiff[m].get(), diff, n == 1);
        m_lastXDiff[m].add(diff);
        uint32_t kb = m_dx.k();
        diff = wrapSub(ld32(item + 4), ld32(m_last + 4));
        m_dy.compress(enc, m_lastYDiff[m].get(), diff, (n == 1) + (kb < 20 ? (kb & ~1u) : 20));
        m_lastYDiff[m].add(diff);
        kb = (m_dx.k() + m_dy.k()) / 2;
        const int32_t z = ld32(item + 8);
        m_z.compress(enc, m_lastHeight[l], z, (n == 1) + (kb < 18 ? (kb & ~1u) : 18));
        m_lastHeight[l] = z;
        std::memcpy(m_last, item, 20);
    }

private:
    SymbolModel m_changed{64};
    IntegerCompressor m_intensity{16, 4};
    SymbolModel m_scanAngle[2] = {SymbolModel(256), SymbolModel(256)};
    IntegerCompressor m_pointSource{16};
    LazyModels m_bitByte, m_classification, m_userData;
    IntegerCompressor m_dx{32, 2}, m_dy{32, 22}, m_z{32, 20};
    Median5 m_lastXDiff[16], m_lastYDiff[16];
    uint16_t m_lastIntensity[16];
    int32_t m_lastHeight[8];
    uint8_t m_last[20];
};

// GPS time v2 constants: multipliers of the last time difference 1..500 and -1..-10 have symbols;
// 511 means "unchanged", 512 "full 64-bit value", 513..515 "switch to sequence last+1..3".
constexpr int32_t kGpsMulti = 500;
constexpr int32_t kGpsMultiMinus = -10;
constexpr int32_t kGpsUnchanged = kGpsMulti - kGpsMultiMinus + 1;
constexpr int32_t kGpsCodeFull = kGpsMulti - kGpsMultiMinus + 2;
constexpr int32_t kGpsMultiTotal = kGpsMulti - kGpsMultiMinus + 6;

inline int32_t quantize(float f) {
    // LASzip's I32_QUANTIZE; values far outside the symbol range all land in the same branch, so
    // they are clamped first (a float beyond int range must not be converted).
    if (f > 1.0e9f) f = 1.0e9f;
    if (f < -1.0e9f) f = -1.0e9f;
    return f >= 0 ? int32_t(f + 0.5f) : int32_t(f - 0.5f);
}

/// GPSTIME11 v2: the 64-bit pattern of the double is treated as an integer; up to four interleaved
/// time sequences (e.g. several scanners) are tracked, each with its last integer difference, and a
/// new time is coded as a multiple of that difference plus a correction.
class GpsTime11V2 {
public:
    void init(const uint8_t* first) {
        m_last = m_next = 0;
        for (int i = 0; i < 4; ++i) {
            m_lastDiff[i] = 0;
            m_extreme[i] = 0;
            m_lastTime[i] = 0;
        }
        m_multi.reset();
        m_zeroDiff.reset();
        m_ic.reset();
        m_lastTime[0] = ld64(first);
    }

    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        // A sequence switch re-runs the decision for the other sequence; valid streams switch once.
        for (int pass = 0; pass < 4; ++pass) {
            if (m_lastDiff[m_last] == 0) {
                const uint32_t multi = dec.decodeSymbol(m_zeroDiff);
                if (multi == 1) {
                    m_lastDiff[m_last] = m_ic.decompress(dec, 0, 0);
                    m_lastTime[m_last] += uint64_t(int64_t(m_lastDiff[m_last]));
                    m_extreme[m_last] = 0;
                } else if (multi == 2) {
                    readFull(dec);
                } else if (multi > 2) {
                    m_last = (m_last + multi - 2) & 3;
                    continue;
                }
            } else {
                const int32_t multi = int32_t(dec.decodeSymbol(m_multi));
                if (multi == 1) {
                    m_lastTime[m_last] += uint64_t(int64_t(m_ic.decompress(dec, m_lastDiff[m_last], 1)));
                    m_extreme[m_last] = 0;
                } else if (multi < kGpsUnchanged) {
                    int32_t diff;
                    if (multi == 0) {
                        diff = m_ic.decompress(dec, 0, 7);
                        countExtreme(diff);
                    } else if (multi < kGpsMulti) {
                        diff = m_ic.decompress(dec, wrapMul(multi, m_lastDiff[m_last]), multi < 10 ? 2 : 3);
                    } else if (multi == kGpsMulti) {
                        diff = m_ic.decompress(dec, wrapMul(kGpsMulti, m_lastDiff[m_last]), 4);
                        countExtreme(diff);
                    } else {
                        const int32_t neg = kGpsMulti - multi;
                        if (neg > kGpsMultiMinus) {
                            diff = m_ic.decompress(dec, wrapMul(neg, m_lastDiff[m_last]), 5);
                        } else {
                            diff = m_ic.decompress(dec, wrapMul(kGpsMultiMinus, m_lastDiff[m_last]), 6);
                            countExtreme(diff);
                        }
                    }
                    m_lastTime[m_last] += uint64_t(int64_t(diff));
                } else if (multi == kGpsCodeFull) {
                    readFull(dec);
                } else if (multi > kGpsCodeFull) {
                    m_last = (m_last + uint32_t(multi - kGpsCodeFull)) & 3;
                    continue;
                }
            }
            break;
        }
        st64(out, m_lastTime[m_last]);
    }

    void encode(ArithmeticEncoder& enc, const uint8_t* item) {
        const uint64_t t = ld64(item);
        for (int pass = 0; pass < 4; ++pass) {
            if (m_lastDiff[m_last] == 0) {
                if (t == m_lastTime[m_last]) {
                    enc.encodeSymbol(m_zeroDiff, 0);
                    return;
                }
                const int64_t d64 = int64_t(t - m_lastTime[m_last]);
                const int32_t d = int32_t(d64);
                if (d64 == int64_t(d)) {
                    enc.encodeSymbol(m_zeroDiff, 1);
                    m_ic.compress(enc, 0, d, 0);
                    m_lastDiff[m_last] = d;
                    m_extreme[m_last] = 0;
                    m_lastTime[m_last] = t;
                    return;
                }
                const int other = otherSequence(t);
                if (other > 0) {
                    enc.encodeSymbol(m_zeroDiff, uint32_t(other + 2));
                    m_last = (m_last + uint32_t(other)) & 3;
                    continue;
                }
                enc.encodeSymbol(m_zeroDiff, 2);
                writeFull(enc, t);
                return;
            }
            if (t == m_lastTime[m_last]) {
                enc.encodeSymbol(m_multi, kGpsUnchanged);
                return;
            }
            const int64_t d64 = int64_t(t - m_lastTime[m_last]);
            const int32_t d = int32_t(d64);
            if (d64 == int64_t(d)) {
                const int32_t multi = quantize(float(d) / float(m_lastDiff[m_last]));
                if (multi == 1) {
                    enc.encodeSymbol(m_multi, 1);
                    m_ic.compress(enc, m_lastDiff[m_last], d, 1);
                    m_extreme[m_last] = 0;
                } else if (multi > 0) {
                    if (multi < kGpsMulti) {
                        enc.encodeSymbol(m_multi, uint32_t(multi));
                        m_ic.compress(enc, wrapMul(multi, m_lastDiff[m_last]), d, multi < 10 ? 2 : 3);
                    } else {
                        enc.encodeSymbol(m_multi, kGpsMulti);
                        m_ic.compress(enc, wrapMul(kGpsMulti, m_lastDiff[m_last]), d, 4);
                        countExtreme(d);
                    }
                } else if (multi < 0) {
                    if (multi > kGpsMultiMinus) {
                        enc.encodeSymbol(m_multi, uint32_t(kGpsMulti - multi));
                        m_ic.compress(enc, wrapMul(multi, m_lastDiff[m_last]), d, 5);
                    } else {
                        enc.encodeSymbol(m_multi, uint32_t(kGpsMulti - kGpsMultiMinus));
                        m_ic.compress(enc, wrapMul(kGpsMultiMinus, m_lastDiff[m_last]), d, 6);
                        countExtreme(d);
                    }
                } else {
                    enc.encodeSymbol(m_multi, 0);
                    m_ic.compress(enc, 0, d, 7);
                    countExtreme(d);
                }
                m_lastTime[m_last] = t;
                return;
            }
            const int other = otherSequence(t);
            if (other > 0) {
                enc.encodeSymbol(m_multi, uint32_t(kGpsCodeFull + other));
                m_last = (m_last + uint32_t(other)) & 3;
                continue;
            }
            enc.encodeSymbol(m_multi, kGpsCodeFull);
            writeFull(enc, t);
            return;
        }
    }

private:
    // After more than three "extreme" multipliers in a row the difference itself becomes the new
    // reference difference.
    void countExtreme(int32_t diff) {
        if (++m_extreme[m_last] > 3) {
            m_lastDiff[m_last] = diff;
            m_extreme[m_last] = 0;
        }
    }
    // A time far from every sequence starts a new one: upper 32 bits predicted from the current
    // sequence's, lower 32 bits raw.
    void readFull(ArithmeticDecoder& dec) {
        m_next = (m_next + 1) & 3;
        const uint64_t hi = uint32_t(m_ic.decompress(dec, int32_t(uint32_t(m_lastTime[m_last] >> 32)), 8));
        m_lastTime[m_next] = (hi << 32) | dec.readInt();
        m_last = m_next;
        m_lastDiff[m_last] = 0;
        m_extreme[m_last] = 0;
    }
    void writeFull(ArithmeticEncoder& enc, uint64_t t) {
        m_ic.compress(enc, int32_t(uint32_t(m_lastTime[m_last] >> 32)), int32_t(uint32_t(t >> 32)), 8);
        enc.writeInt(uint32_t(t));
        m_next = (m_next + 1) & 3;
        m_last = m_next;
        m_lastDiff[m_last] = 0;
        m_extreme[m_last] = 0;
        m_lastTime[m_last] = t;
    }
    // 1..3: the sequence (relative to the current one) within 32-bit reach of t, or 0.
    int otherSequence(uint64_t t) const {
        for (uint32_t i = 1; i < 4; ++i) {
            const int64_t d64 = int64_t(t - m_lastTime[(m_last + i) & 3]);
            if (d64 == int64_t(int32_t(d64))) return int(i);
        }
        return 0;
    }

    SymbolModel m_multi{kGpsMultiTotal};
    SymbolModel m_zeroDiff{6};
    IntegerCompressor m_ic{32, 9};
    uint64_t m_lastTime[4];
    int32_t m_lastDiff[4];
    int32_t m_extreme[4];
    uint32_t m_last = 0, m_next = 0;
};

/// RGB12 v2: a 7-bit mask says which colour bytes changed and whether the colour is grey; red is
/// coded as a byte difference, green and blue as corrections of red's change (colours of
/// neighbouring points change together).
class Rgb12V2 {
public:
    void init(const uint8_t* first) {
        m_used.reset();
        for (auto& m : m_diff) m.reset();
        for (int i = 0; i < 3; ++i) m_last[i] = ld16(first + 2 * i);
    }

    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        uint16_t c[3];
        const uint32_t sym = dec.decodeSymbol(m_used);
        if (sym & 1)
            c[0] = uint8_t(dec.decodeSymbol(m_diff[0]) + (m_last[0] & 0xFF));
        else
            c[0] = m_last[0] & 0xFF;
        if (sym & 2)
            c[0] |= uint16_t(uint8_t(dec.decodeSymbol(m_diff[1]) + (m_last[0] >> 8)) << 8);
        else
            c[0] |= m_last[0] & 0xFF00;
        if (sym & 64) {
            int32_t diff = int32_t(c[0] & 0xFF) - int32_t(m_last[0] & 0xFF);
            if (sym & 4)
                c[1] = uint8_t(dec.decodeSymbol(m_diff[2]) + uint32_t(clamp8(diff + (m_last[1] & 0xFF))));
            else
                c[1] = m_last[1] & 0xFF;
            if (sym & 16) {
                diff = (diff + int32_t(c[1] & 0xFF) - int32_t(m_last[1] & 0xFF)) / 2;
                c[2] = uint8_t(dec.decodeSymbol(m_diff[4]) + uint32_t(clamp8(diff + (m_last[2] & 0xFF))));
            } else {
                c[2] = m_last[2] & 0xFF;
            }
            diff = int32_t(c[0] >> 8) - int32_t(m_last[0] >> 8);
            if (sym & 8)
                c[1] |= uint16_t(uint8_t(dec.decodeSymbol(m_diff[3]) + uint32_t(clamp8(diff + (m_last[1] >> 8)))) << 8);
            else
                c[1] |= m_last[1] & 0xFF00;
            if (sym & 32) {
                diff = (diff + int32_t(c[1] >> 8) - int32_t(m_last[1] >> 8)) / 2;
                c[2] |= uint16_t(uint8_t(dec.decodeSymbol(m_diff[5]) + uint32_t(clamp8(diff + (m_last[2] >> 8)))) << 8);
            } else {
                c[2] |= m_last[2] & 0xFF00;
            }
        } else {
            c[1] = c[2] = c[0];
        }
        for (int i = 0; i < 3; ++i) {
            m_last[i] = c[i];
            st16(out + 2 * i, c[i]);
        }
    }

    void encode(ArithmeticEncoder& enc, const uint8_t* item) {
        uint16_t c[3];
        for (int i = 0; i < 3; ++i) c[i] = ld16(item + 2 * i);
        uint32_t sym = uint32_t((m_last[0] & 0xFF) != (c[0] & 0xFF)) | (uint32_t((m_last[0] & 0xFF00) != (c[0] & 0xFF00)) << 1) |
                       (uint32_t((m_last[1] & 0xFF) != (c[1] & 0xFF)) << 2) | (uint32_t((m_last[1] & 0xFF00) != (c[1] & 0xFF00)) << 3) |
                       (uint32_t((m_last[2] & 0xFF) != (c[2] & 0xFF)) << 4) | (uint32_t((m_last[2] & 0xFF00) != (c[2] & 0xFF00)) << 5);
        if (c[0] != c[1] || c[0] != c[2]) sym |= 64;
        enc.encodeSymbol(m_used, sym);
        int32_t diffL = 0, diffH = 0;
        if (sym & 1) {
            diffL = int32_t(c[0] & 0xFF) - int32_t(m_last[0] & 0xFF);
            enc.encodeSymbol(m_diff[0], uint8_t(diffL));
        }
        if (sym & 2) {
            diffH = int32_t(c[0] >> 8) - int32_t(m_last[0] >> 8);
            enc.encodeSymbol(m_diff[1], uint8_t(diffH));
        }
        if (sym & 64) {
            if (sym & 4) enc.encodeSymbol(m_diff[2], uint8_t(int32_t(c[1] & 0xFF) - clamp8(diffL + (m_last[1] & 0xFF))));
            if (sym & 16) {
                diffL = (diffL + int32_t(c[1] & 0xFF) - int32_t(m_last[1] & 0xFF)) / 2;
                enc.encodeSymbol(m_diff[4], uint8_t(int32_t(c[2] & 0xFF) - clamp8(diffL + (m_last[2] & 0xFF))));
            }
            if (sym & 8) enc.encodeSymbol(m_diff[3], uint8_t(int32_t(c[1] >> 8) - clamp8(diffH + (m_last[1] >> 8))));
            if (sym & 32) {
                diffH = (diffH + int32_t(c[1] >> 8) - int32_t(m_last[1] >> 8)) / 2;
                enc.encodeSymbol(m_diff[5], uint8_t(int32_t(c[2] >> 8) - clamp8(diffH + (m_last[2] >> 8))));
            }
        }
        for (int i = 0; i < 3; ++i) m_last[i] = c[i];
    }

private:
    SymbolModel m_used{128};
    SymbolModel m_diff[6] = {SymbolModel(256), SymbolModel(256), SymbolModel(256),
                             SymbolModel(256), SymbolModel(256), SymbolModel(256)};
    uint16_t m_last[3];
};

/// BYTE v2 (extra bytes): each byte as the difference to the same byte of the previous point.
class ByteV2 {
public:
    explicit ByteV2(uint32_t count) : m_models(count, SymbolModel(256)), m_last(count) {}
    void init(const uint8_t* first) {
        for (auto& m : m_models) m.reset();
        std::memcpy(m_last.data(), first, m_last.size());
    }
    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        for (size_t i = 0; i < m_last.size(); ++i) {
            m_last[i] = uint8_t(m_last[i] + dec.decodeSymbol(m_models[i]));
            out[i] = m_last[i];
        }
    }
    void encode(ArithmeticEncoder& enc, const uint8_t* item) {
        for (size_t i = 0; i < m_last.size(); ++i) {
            enc.encodeSymbol(m_models[i], uint8_t(item[i] - m_last[i]));
            m_last[i] = item[i];
        }
    }

private:
    std::vector<SymbolModel> m_models;
    std::vector<uint8_t> m_last;
};

/// WAVEPACKET13 v1 (used by compressor 2 too): descriptor index as a symbol, the waveform offset
/// as "same", "right after the previous packet", a 32-bit difference or raw, the rest predicted
/// from the previous packet.
class Wavepacket13V1 {
public:
    void init(const uint8_t* first) {
        m_lastDiff32 = 0;
        m_lastOffsetSym = 0;
        m_index.reset();
        for (auto& m : m_offsetSym) m.reset();
        m_offsetDiff.reset();
        m_packetSize.reset();
        m_returnPoint.reset();
        m_xyz.reset();
        std::memcpy(m_last, first + 1, 28);
    }
    // Layout after the index byte: u64 offset, u32 size, f32 return point, f32 x, y, z (as bits).
    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        out[0] = uint8_t(dec.decodeSymbol(m_index));
        uint8_t* w = out + 1;
        m_lastOffsetSym = dec.decodeSymbol(m_offsetSym[m_lastOffsetSym]);
        const uint64_t lastOffset = ld64(m_last);
        uint64_t offset;
        if (m_lastOffsetSym == 0) {
            offset = lastOffset;
        } else if (m_lastOffsetSym == 1) {
            offset = lastOffset + ldu32(m_last + 8);
        } else if (m_lastOffsetSym == 2) {
            m_lastDiff32 = m_offsetDiff.decompress(dec, m_lastDiff32);
            offset = lastOffset + uint64_t(int64_t(m_lastDiff32));
        } else {
            offset = dec.readInt64();
        }
        st64(w, offset);
        st32(w + 8, uint32_t(m_packetSize.decompress(dec, ld32(m_last + 8))));
        st32(w + 12, uint32_t(m_returnPoint.decompress(dec, ld32(m_last + 12))));
        for (uint32_t c = 0; c < 3; ++c) st32(w + 16 + 4 * c, uint32_t(m_xyz.decompress(dec, ld32(m_last + 16 + 4 * c), c)));
        std::memcpy(m_last, w, 28);
    }
    void encode(ArithmeticEncoder& enc, const uint8_t* item) {
        enc.encodeSymbol(m_index, item[0]);
        const uint8_t* w = item + 1;
        const int64_t d64 = int64_t(ld64(w) - ld64(m_last));
        const int32_t d32 = int32_t(d64);
        uint32_t sym;
        if (d64 == int64_t(d32)) {
            sym = d32 == 0 ? 0 : (d32 == ld32(m_last + 8) ? 1 : 2);
        } else {
            sym = 3;
        }
        enc.encodeSymbol(m_offsetSym[m_lastOffsetSym], sym);
        m_lastOffsetSym = sym;
        if (sym == 2) {
            m_offsetDiff.compress(enc, m_lastDiff32, d32);
            m_lastDiff32 = d32;
        } else if (sym == 3) {
            enc.writeInt64(ld64(w));
        }
        m_packetSize.compress(enc, ld32(m_last + 8), ld32(w + 8));
        m_returnPoint.compress(enc, ld32(m_last + 12), ld32(w + 12));
        for (uint32_t c = 0; c < 3; ++c) m_xyz.compress(enc, ld32(m_last + 16 + 4 * c), ld32(w + 16 + 4 * c), c);
        std::memcpy(m_last, w, 28);
    }

private:
    SymbolModel m_index{256};
    SymbolModel m_offsetSym[4] = {SymbolModel(4), SymbolModel(4), SymbolModel(4), SymbolModel(4)};
    IntegerCompressor m_offsetDiff{32}, m_packetSize{32}, m_returnPoint{32}, m_xyz{32, 3};
    int32_t m_lastDiff32 = 0;
    uint32_t m_lastOffsetSym = 0;
    uint8_t m_last[28];
};

// ================================ item version 1 ================================================

/// POINT10 v1 (LASzip 1.x): coordinates first (x/y predicted by the median of the last three
/// differences), then the changed mask for the other fields.
class Point10V1 {
public:
    void init(const uint8_t* first) {
        for (int i = 0; i < 3; ++i) m_lastXDiff[i] = m_lastYDiff[i] = 0;
        m_lastIncr = 0;
        m_dx.reset();
        m_dy.reset();
        m_z.reset();
        m_intensity.reset();
        m_scanAngle.reset();
        m_pointSource.reset();
        m_changed.reset();
        m_bitByte.reset();
        m_classification.reset();
        m_userData.reset();
        std::memcpy(m_last, first, 20);
    }
    static int32_t median3(const int32_t* d) {
        if (d[0] < d[1]) {
            if (d[1] < d[2]) return d[1];
            if (d[0] < d[2]) return d[2];
            return d[0];
        }
        if (d[0] < d[2]) return d[0];
        if (d[1] < d[2]) return d[2];
        return d[1];
    }
    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        uint8_t item[20];
        std::memcpy(item, m_last, 20);
        const int32_t xDiff = m_dx.decompress(dec, median3(m_lastXDiff));
        st32(item, uint32_t(wrapAdd(ld32(item), xDiff)));
        uint32_t kb = m_dx.k();
        const int32_t yDiff = m_dy.decompress(dec, median3(m_lastYDiff), kb < 19 ? kb : 19);
        st32(item + 4, uint32_t(wrapAdd(ld32(item + 4), yDiff)));
        kb = (kb + m_dy.k()) / 2;
        st32(item + 8, uint32_t(m_z.decompress(dec, ld32(m_last + 8), kb < 19 ? kb : 19)));
        const uint32_t changed = dec.decodeSymbol(m_changed);
        if (changed) {
            if (changed & 32) st16(item + 12, uint16_t(m_intensity.decompress(dec, ld16(m_last + 12))));
            if (changed & 16) item[14] = uint8_t(dec.decodeSymbol(m_bitByte[m_last[14]]));
            if (changed & 8) item[15] = uint8_t(dec.decodeSymbol(m_classification[m_last[15]]));
            if (changed & 4) item[16] = uint8_t(m_scanAngle.decompress(dec, m_last[16], kb < 3));
            if (changed & 2) item[17] = uint8_t(dec.decodeSymbol(m_userData[m_last[17]]));
            if (changed & 1) st16(item + 18, uint16_t(m_pointSource.decompress(dec, ld16(m_last + 18))));
        }
        m_lastXDiff[m_lastIncr] = xDiff;
        m_lastYDiff[m_lastIncr] = yDiff;
        if (++m_lastIncr > 2) m_lastIncr = 0;
        std::memcpy(m_last, item, 20);
        std::memcpy(out, item, 20);
    }

private:
    IntegerCompressor m_dx{32}, m_dy{32, 20}, m_z{32, 20}, m_intensity{16}, m_scanAngle{8, 2}, m_pointSource{16};
    SymbolModel m_changed{64};
    LazyModels m_bitByte, m_classification, m_userData;
    int32_t m_lastXDiff[3], m_lastYDiff[3];
    int m_lastIncr = 0;
    uint8_t m_last[20];
};

/// GPSTIME11 v1: one sequence, multipliers 0..508 of the last difference.
class GpsTime11V1 {
public:
    static constexpr int32_t kMultiMax = 512;
    void init(const uint8_t* first) {
        m_lastDiff = 0;
        m_extreme = 0;
        m_multi.reset();
        m_zeroDiff.reset();
        m_ic.reset();
        m_lastTime = ld64(first);
    }
    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        if (m_lastDiff == 0) {
            const uint32_t multi = dec.decodeSymbol(m_zeroDiff);
            if (multi == 1) {
                m_lastDiff = m_ic.decompress(dec, 0, 0);
                m_lastTime += uint64_t(int64_t(m_lastDiff));
            } else if (multi == 2) {
                m_lastTime = dec.readInt64();
            }
        } else {
            const int32_t multi = int32_t(dec.decodeSymbol(m_multi));
            if (multi < kMultiMax - 2) {
                int32_t diff;
                if (multi == 1) {
                    diff = m_ic.decompress(dec, m_lastDiff, 1);
                    m_lastDiff = diff;
                    m_extreme = 0;
                } else if (multi == 0) {
                    diff = m_ic.decompress(dec, m_lastDiff / 4, 2);
                    if (++m_extreme > 3) {
                        m_lastDiff = diff;
                        m_extreme = 0;
                    }
                } else if (multi < 10) {
                    diff = m_ic.decompress(dec, wrapMul(multi, m_lastDiff), 3);
                } else if (multi < 50) {
                    diff = m_ic.decompress(dec, wrapMul(multi, m_lastDiff), 4);
                } else {
                    diff = m_ic.decompress(dec, wrapMul(multi, m_lastDiff), 5);
                    if (multi == kMultiMax - 3 && ++m_extreme > 3) {
                        m_lastDiff = diff;
                        m_extreme = 0;
                    }
                }
                m_lastTime += uint64_t(int64_t(diff));
            } else if (multi < kMultiMax - 1) {
                m_lastTime = dec.readInt64();
            }
        }
        st64(out, m_lastTime);
    }

private:
    SymbolModel m_multi{kMultiMax}, m_zeroDiff{3};
    IntegerCompressor m_ic{32, 6};
    uint64_t m_lastTime = 0;
    int32_t m_lastDiff = 0, m_extreme = 0;
};

/// RGB12 v1: changed-byte mask, each changed byte predicted by its previous value.
class Rgb12V1 {
public:
    void init(const uint8_t* first) {
        m_used.reset();
        m_ic.reset();
        for (int i = 0; i < 3; ++i) m_last[i] = ld16(first + 2 * i);
    }
    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        const uint32_t sym = dec.decodeSymbol(m_used);
        for (uint32_t c = 0; c < 3; ++c) {
            uint16_t v = (sym & (1u << (2 * c))) ? uint16_t(uint8_t(m_ic.decompress(dec, m_last[c] & 0xFF, 2 * c))) : uint16_t(m_last[c] & 0xFF);
            if (sym & (1u << (2 * c + 1)))
                v |= uint16_t(uint8_t(m_ic.decompress(dec, m_last[c] >> 8, 2 * c + 1)) << 8);
            else
                v |= m_last[c] & 0xFF00;
            m_last[c] = v;
            st16(out + 2 * c, v);
        }
    }

private:
    SymbolModel m_used{64};
    IntegerCompressor m_ic{8, 6};
    uint16_t m_last[3];
};

/// BYTE v1: each byte predicted by its previous value, one context per byte.
class ByteV1 {
public:
    explicit ByteV1(uint32_t count) : m_ic(8, count), m_last(count) {}
    void init(const uint8_t* first) {
        m_ic.reset();
        std::memcpy(m_last.data(), first, m_last.size());
    }
    void decode(ArithmeticDecoder& dec, uint8_t* out) {
        for (uint32_t i = 0; i < m_last.size(); ++i) {
            m_last[i] = uint8_t(m_ic.decompress(dec, m_last[i], i));
            out[i] = m_last[i];
        }
    }

private:
    IntegerCompressor m_ic;
    std::vector<uint8_t> m_last;
};

// ================================ chunk codecs ==================================================

enum class Op : uint8_t { Point10V1, GpsV1, RgbV1, ByteV1, Wave13, Point10V2, GpsV2, RgbV2, ByteV2 };

struct ItemSlot {
    Op op;
    uint32_t offset;  // of the item inside the record
};

/// Owns the item codecs of one record layout and runs them in VLR order.
class PointwiseItems {
public:
    PointwiseItems(const LaszipVlr& vlr, const std::string& path, bool forEncoding) {
        uint32_t off = 0;
        for (size_t i = 0; i < vlr.items.size(); ++i) {
            const LazItem& it = vlr.items[i];
            const auto type = ItemType(it.type);
            auto refuse = [&](const std::string& why) {
                throw UnsupportedError(path, "LAZ item " + std::to_string(i) + " (" + itemTypeName(it.type) + " size " +
                                                 std::to_string(it.size) + " version " + std::to_string(it.version) + "): " + why);
            };
            auto needSize = [&](uint16_t s) {
                if (it.size != s) refuse("size must be " + std::to_string(s));
            };
            const bool v1 = it.version == 1, v2 = it.version == 2;
            if (forEncoding && !v2 && !(type == ItemType::Wavepacket13 && v1)) refuse("the writer encodes item version 2 only");
            // Version 1 or 2 of an item: create that codec (constructor arguments `args`) and its slot.
            auto choose = [&](auto& v1Codec, Op v1Op, auto& v2Codec, Op v2Op, auto... args) {
                if (v1) {
                    v1Codec = std::make_unique<typename std::decay_t<decltype(v1Codec)>::element_type>(args...);
                    m_slots.push_back({v1Op, off});
                } else if (v2) {
                    v2Codec = std::make_unique<typename std::decay_t<decltype(v2Codec)>::element_type>(args...);
                    m_slots.push_back({v2Op, off});
                } else {
                    refuse("only versions 1 and 2 exist for compressors 1 and 2");
                }
            };
            switch (type) {
                case ItemType::Point10:
                    needSize(20);
                    if (i != 0) refuse("POINT10 must be the first item");
                    choose(m_p10v1, Op::Point10V1, m_p10v2, Op::Point10V2);
                    break;
                case ItemType::GpsTime11:
                    needSize(8);
                    choose(m_gpsv1, Op::GpsV1, m_gpsv2, Op::GpsV2);
                    break;
                case ItemType::Rgb12:
                    needSize(6);
                    choose(m_rgbv1, Op::RgbV1, m_rgbv2, Op::RgbV2);
                    break;
                case ItemType::Wavepacket13:
                    needSize(29);
                    if (!v1) refuse("only version 1 exists");
                    m_wave = std::make_unique<Wavepacket13V1>();
                    m_slots.push_back({Op::Wave13, off});
                    break;
                case ItemType::Byte:
                    if (it.size == 0) refuse("size must be at least 1");
                    choose(m_bytev1, Op::ByteV1, m_bytev2, Op::ByteV2, uint32_t(it.size));
                    break;
                default:
                    refuse("not an item of compressors 1 and 2");
            }
            // Two items of one kind would share one codec instance: refuse (no writer does this).
            for (size_t j = 0; j + 1 < m_slots.size(); ++j)
                if (m_slots[j].op == m_slots.back().op) refuse("appears twice");
            off += it.size;
        }
        if (m_slots.empty()) throw UnsupportedError(path, "LAZ item list is empty");
        m_recordLength = off;
        if (forEncoding && (m_p10v1 || m_gpsv1 || m_rgbv1 || m_bytev1)) throw UnsupportedError(path, "the writer encodes item version 2 only");
    }

    uint32_t recordLength() const { return m_recordLength; }

    void init(const uint8_t* rec) {
        forEachItem([&](auto& item, uint32_t off) { item.init(rec + off); });
    }
    void decode(ArithmeticDecoder& dec, uint8_t* rec) {
        forEachItem([&](auto& item, uint32_t off) { item.decode(dec, rec + off); });
    }
    void encode(ArithmeticEncoder& enc, const uint8_t* rec) {
        // Version 1 items have no encoder; the constructor refused them for encoding.
        forEachItem([&](auto& item, uint32_t off) {
            if constexpr (requires { item.encode(enc, rec); }) item.encode(enc, rec + off);
        });
    }

private:
    // The one place that maps an op to its codec; `fn(codec, offset)` is inlined per type.
    template <class Fn>
    void forEachItem(Fn&& fn) {
        for (const ItemSlot& s : m_slots) {
            switch (s.op) {
                case Op::Point10V1: fn(*m_p10v1, s.offset); break;
                case Op::GpsV1: fn(*m_gpsv1, s.offset); break;
                case Op::RgbV1: fn(*m_rgbv1, s.offset); break;
                case Op::ByteV1: fn(*m_bytev1, s.offset); break;
                case Op::Wave13: fn(*m_wave, s.offset); break;
                case Op::Point10V2: fn(*m_p10v2, s.offset); break;
                case Op::GpsV2: fn(*m_gpsv2, s.offset); break;
                case Op::RgbV2: fn(*m_rgbv2, s.offset); break;
                case Op::ByteV2: fn(*m_bytev2, s.offset); break;
            }
        }
    }

    std::vector<ItemSlot> m_slots;
    uint32_t m_recordLength = 0;
    std::unique_ptr<Point10V1> m_p10v1;
    std::unique_ptr<GpsTime11V1> m_gpsv1;
    std::unique_ptr<Rgb12V1> m_rgbv1;
    std::unique_ptr<ByteV1> m_bytev1;
    std::unique_ptr<Wavepacket13V1> m_wave;
    std::unique_ptr<Point10V2> m_p10v2;
    std::unique_ptr<GpsTime11V2> m_gpsv2;
    std::unique_ptr<Rgb12V2> m_rgbv2;
    std::unique_ptr<ByteV2> m_bytev2;
};

class PointwiseDecoder final : public ChunkDecoder {
public:
    PointwiseDecoder(const LaszipVlr& vlr, const std::string& path) : m_items(vlr, path, false) {}

    void decodeChunk(const uint8_t* data, std::size_t size, uint64_t pointCount, uint8_t* out) override {
        m_consumed = 0;
        if (pointCount == 0) return;
        const uint32_t len = m_items.recordLength();
        if (size < len) throw ChunkDataError(size, "chunk of " + std::to_string(size) + " bytes ends inside its first (raw) point");
        // The first point is stored raw and seeds every item's predictors.
        std::memcpy(out, data, len);
        m_items.init(out);
        ArithmeticDecoder dec(data + len, size - len);
        uint8_t* rec = out + len;
        for (uint64_t i = 1; i < pointCount; ++i, rec += len) {
            m_items.decode(dec, rec);
            if (dec.overran())
                throw ChunkDataError(size, "chunk data ends inside point " + std::to_string(i) + " of " + std::to_string(pointCount));
        }
        m_consumed = len + dec.consumed();
    }
    uint64_t lastChunkBytes() const override { return m_consumed; }

private:
    PointwiseItems m_items;
    uint64_t m_consumed = 0;
};

class PointwiseEncoder final : public ChunkEncoder {
public:
    PointwiseEncoder(const LaszipVlr& vlr, const std::string& path) : m_items(vlr, path, true) {}

    void encodeChunk(const uint8_t* records, uint64_t pointCount, std::vector<uint8_t>& out) override {
        if (pointCount == 0) return;
        const uint32_t len = m_items.recordLength();
        out.insert(out.end(), records, records + len);
        m_items.init(records);
        m_enc.restart();
        const uint8_t* rec = records + len;
        for (uint64_t i = 1; i < pointCount; ++i, rec += len) m_items.encode(m_enc, rec);
        m_enc.done();
        out.insert(out.end(), m_enc.bytes().begin(), m_enc.bytes().end());
    }

private:
    PointwiseItems m_items;
    ArithmeticEncoder m_enc;
};

}  // namespace

std::unique_ptr<ChunkDecoder> makePointwiseChunkDecoder(const LaszipVlr& vlr, const std::string& path) {
    return std::make_unique<PointwiseDecoder>(vlr, path);
}

std::unique_ptr<ChunkEncoder> makePointwiseChunkEncoder(const LaszipVlr& vlr, const std::string& path) {
    return std::make_unique<PointwiseEncoder>(vlr, path);
}

}  // namespace fenestra::laz
