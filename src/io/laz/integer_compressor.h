#pragma once
// LASzip's IntegerCompressor: codes an integer as its difference to a prediction. The difference
// is split into k, the number of bits it needs (coded with an adaptive symbol model per context),
// and the difference's value within the 2^k band (coded with a corrector model per k: a bit model
// for k = 0, a symbol model of up to 2^bitsHigh symbols for small k, and for large k the top
// bitsHigh bits through the model plus the remaining low bits raw).
//
// Parameters as in LASzip (they define the bit stream):
//   bits      width of the coded values (16 for intensities, 32 for coordinates);
//   contexts  independent sets of k models (e.g. one per return count);
//   bitsHigh  how many top bits of a corrector go through a model (8 everywhere in LAZ);
//   range     if non-zero, values live in [0, range) and differences wrap around it.
//
// The models live here, the coder is passed in, so one compressor can be driven by either an
// ArithmeticEncoder or an ArithmeticDecoder (compressor 3 uses one decoder per layer). Models are
// allocated by the constructor and reset (not reallocated) by reset() at every chunk.

#include "arithmetic_coder.h"

#include <cstdint>
#include <vector>

namespace fenestra::laz {

class IntegerCompressor {
public:
    explicit IntegerCompressor(uint32_t bits = 16, uint32_t contexts = 1, uint32_t bitsHigh = 8, uint32_t range = 0);

    /// Back to the initial models (LASzip's initCompressor / initDecompressor).
    void reset();

    FENESTRA_LAZ_HOT void compress(ArithmeticEncoder& enc, int32_t pred, int32_t real, uint32_t context = 0);
    FENESTRA_LAZ_HOT int32_t decompress(ArithmeticDecoder& dec, int32_t pred, uint32_t context = 0);

    /// The k (bit band) of the last coded difference; some item codecs use it as a context.
    uint32_t k() const { return m_k; }

private:
    FENESTRA_LAZ_HOT void writeCorrector(ArithmeticEncoder& enc, int32_t c, SymbolModel& kModel);
    FENESTRA_LAZ_HOT int32_t readCorrector(ArithmeticDecoder& dec, SymbolModel& kModel);

    uint32_t m_bitsHigh;
    uint32_t m_corrBits = 0, m_corrRange = 0;
    int32_t m_corrMin = 0, m_corrMax = 0;
    uint32_t m_k = 0;
    std::vector<SymbolModel> m_kModels;     // one per context: which band k the corrector is in
    BitModel m_corrector0;                  // corrector for k = 0 (difference 0 or 1)
    std::vector<SymbolModel> m_correctors;  // index k-1 for k = 1 .. corrBits
};

// ---- inline hot paths -------------------------------------------------------------------------

inline IntegerCompressor::IntegerCompressor(uint32_t bits, uint32_t contexts, uint32_t bitsHigh, uint32_t range)
    : m_bitsHigh(bitsHigh) {
    if (range) {
        // Values in [0, range): the corrector needs ceil(log2(range)) bits and wraps around range.
        m_corrBits = 0;
        m_corrRange = range;
        while (range) {
            range >>= 1;
            ++m_corrBits;
        }
        if (m_corrRange == (1u << (m_corrBits - 1))) --m_corrBits;
        m_corrMin = -int32_t(m_corrRange / 2);
        m_corrMax = int32_t(int64_t(m_corrMin) + m_corrRange - 1);
    } else if (bits && bits < 32) {
        m_corrBits = bits;
        m_corrRange = 1u << bits;
        m_corrMin = -int32_t(m_corrRange / 2);
        m_corrMax = int32_t(int64_t(m_corrMin) + m_corrRange - 1);
    } else {
        m_corrBits = 32;
        m_corrRange = 0;  // full 32-bit: differences wrap naturally
        m_corrMin = INT32_MIN;
        m_corrMax = INT32_MAX;
    }
    m_kModels.assign(contexts, SymbolModel(m_corrBits + 1));
    m_correctors.reserve(m_corrBits);
    for (uint32_t i = 1; i <= m_corrBits; ++i) m_correctors.emplace_back(1u << (i <= bitsHigh ? i : bitsHigh));
}

inline void IntegerCompressor::reset() {
    for (SymbolModel& m : m_kModels) m.reset();
    m_corrector0.reset();
    for (SymbolModel& m : m_correctors) m.reset();
    m_k = 0;
}

FENESTRA_LAZ_HOT void IntegerCompressor::compress(ArithmeticEncoder& enc, int32_t pred, int32_t real, uint32_t context) {
    // Difference folded into [corrMin, corrMax] (wrap-around arithmetic, as LASzip's I32 maths).
    int32_t corr = int32_t(uint32_t(real) - uint32_t(pred));
    if (corr < m_corrMin)
        corr = int32_t(uint32_t(corr) + m_corrRange);
    else if (corr > m_corrMax)
        corr = int32_t(uint32_t(corr) - m_corrRange);
    writeCorrector(enc, corr, m_kModels[context]);
}

FENESTRA_LAZ_HOT int32_t IntegerCompressor::decompress(ArithmeticDecoder& dec, int32_t pred, uint32_t context) {
    // Folded back into [0, corrRange) (a no-op for 32-bit values, whose corrRange is 0). Selects,
    // not branches: the sign of a sum is data.
    const uint32_t real = uint32_t(pred) + uint32_t(readCorrector(dec, m_kModels[context]));
    const uint32_t up = real + m_corrRange, down = real - m_corrRange;
    return int32_t(int32_t(real) < 0 ? up : (real >= m_corrRange ? down : real));
}

FENESTRA_LAZ_HOT void IntegerCompressor::writeCorrector(ArithmeticEncoder& enc, int32_t c, SymbolModel& kModel) {
    // k: the smallest band [-(2^k - 1), 2^k] containing c.
    // k is the bit length of c1: counted, not found by a shift loop (whose exit is data).
    const uint32_t c1 = c <= 0 ? uint32_t(0) - uint32_t(c) : uint32_t(c) - 1;
    const uint32_t k = c1 ? 32u - uint32_t(__builtin_clz(c1)) : 0u;
    m_k = k;
    enc.encodeSymbol(kModel, k);
    if (k == 0) {
        enc.encodeBit(m_corrector0, uint32_t(c));  // c is 0 or 1
        return;
    }
    if (k >= 32) return;  // c == INT32_MIN: the k symbol says it all (see readCorrector)
    // Position of c inside its band as a k-bit number: negatives map to the lower half.
    const uint32_t mask = k < 32 ? (1u << k) - 1 : 0u;  // LASzip's (1<<32)-1 is 0 on x86
    uint32_t v = c < 0 ? uint32_t(c) + mask : uint32_t(c) - 1;
    if (k <= m_bitsHigh) {
        enc.encodeSymbol(m_correctors[k - 1], v);
    } else {
        // Top bitsHigh bits through the model, the low k - bitsHigh bits raw.
        const uint32_t k1 = k - m_bitsHigh;
        const uint32_t low = v & ((1u << k1) - 1);
        enc.encodeSymbol(m_correctors[k - 1], v >> k1);
        enc.writeBits(k1, low);
    }
}

FENESTRA_LAZ_HOT int32_t IntegerCompressor::readCorrector(ArithmeticDecoder& dec, SymbolModel& kModel) {
    const uint32_t k = dec.decodeSymbol(kModel);
    m_k = k;
    if (k == 0) return int32_t(dec.decodeBit(m_corrector0));
    // k == 32 (only c == INT32_MIN of a 32-bit compressor) is the k symbol alone in LASzip 3.x,
    // laz-perf and laz-rs ("if (k < 32) ... else c = corr_min"): nothing follows it.
    if (k >= 32) return m_corrMin;
    uint32_t v;
    if (k <= m_bitsHigh) {
        v = dec.decodeSymbol(m_correctors[k - 1]);
    } else {
        const uint32_t k1 = k - m_bitsHigh;
        v = dec.decodeSymbol(m_correctors[k - 1]);
        v = (v << k1) | dec.readBits(k1);
    }
    // Back from the k-bit position to the signed band (k < 32 here).
    const uint32_t positive = v + 1, negative = v - ((1u << k) - 1);
    return int32_t(v >= (1u << (k - 1)) ? positive : negative);
}

}  // namespace fenestra::laz
