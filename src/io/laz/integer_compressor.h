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

    void compress(ArithmeticEncoder& enc, int32_t pred, int32_t real, uint32_t context = 0);
    int32_t decompress(ArithmeticDecoder& dec, int32_t pred, uint32_t context = 0);

    /// The k (bit band) of the last coded difference; some item codecs use it as a context.
    uint32_t k() const { return m_k; }

private:
    void writeCorrector(ArithmeticEncoder& enc, int32_t c, SymbolModel& kModel);
    int32_t readCorrector(ArithmeticDecoder& dec, SymbolModel& kModel);

    uint32_t m_bits, m_contexts, m_bitsHigh, m_range;
    uint32_t m_corrBits = 0, m_corrRange = 0;
    int32_t m_corrMin = 0, m_corrMax = 0;
    uint32_t m_k = 0;
    std::vector<SymbolModel> m_kModels;     // one per context: which band k the corrector is in
    BitModel m_corrector0;                  // corrector for k = 0 (difference 0 or 1)
    std::vector<SymbolModel> m_correctors;  // index k-1 for k = 1 .. corrBits
};

}  // namespace fenestra::laz
