// Model adaptation and the encoder's final flush (the rare paths; the per-symbol paths are inline in
// the header). The update rules are LASzip's: they decide the bit stream, so they are reproduced
// exactly, including the integer rounding.

#include "io/laz/arithmetic_coder.h"

#include <cstring>
#include <stdexcept>

namespace fenestra::laz {

void BitModel::reset() {
    // Equiprobable start, re-estimated after 4 bits at first.
    bit0Count = 1;
    bitCount = 2;
    bit0Prob = 1u << (kBmLengthShift - 1);
    updateCycle = bitsUntilUpdate = 4;
}

void BitModel::update() {
    // Halve the counts when they reach the limit, so the model keeps adapting.
    if ((bitCount += updateCycle) > kBmMaxCount) {
        bitCount = (bitCount + 1) >> 1;
        bit0Count = (bit0Count + 1) >> 1;
        if (bit0Count == bitCount) ++bitCount;
    }
    const uint32_t scale = 0x80000000u / bitCount;
    bit0Prob = (bit0Count * scale) >> (31 - kBmLengthShift);
    // Updates become rarer (x 1.25 each time) up to every 64 bits.
    updateCycle = (5 * updateCycle) >> 2;
    if (updateCycle > 64) updateCycle = 64;
    bitsUntilUpdate = updateCycle;
}

SymbolModel::SymbolModel(uint32_t symbols) : m_symbols(symbols) {
    if (symbols < 2 || symbols > 2048) throw std::invalid_argument("laz::SymbolModel: 2..2048 symbols");
    {
        // Decoder lookup table of 2^bits entries, about 4 entries per symbol: a frequent symbol
        // covers many entries, so most lookups land on an entry holding one symbol and need no
        // bisection (whose data-dependent loop mispredicts). The table only speeds up the search;
        // the coded bits do not depend on it.
        uint32_t tableBits = 3;
        while (symbols > (1u << (tableBits - 2))) ++tableBits;
        tableSize = 1u << tableBits;
        tableShift = kDmLengthShift - tableBits;
    }
    allocate();
    reset();
}

void SymbolModel::allocate() {
    const std::size_t words = 2 * std::size_t(m_symbols) + (tableSize ? tableSize + 2 : 0);
    m_storage.reset(new uint32_t[words]());
    distribution = m_storage.get();
    symbolCount = distribution + m_symbols;
    decoderTable = tableSize ? symbolCount + m_symbols : nullptr;
}

SymbolModel::SymbolModel(const SymbolModel& o)
    : totalCount(o.totalCount), updateCycle(o.updateCycle), symbolsUntilUpdate(o.symbolsUntilUpdate), lastSymbol(o.lastSymbol),
      tableSize(o.tableSize), tableShift(o.tableShift), m_symbols(o.m_symbols) {
    allocate();
    std::memcpy(m_storage.get(), o.m_storage.get(), sizeof(uint32_t) * (2 * std::size_t(m_symbols) + (tableSize ? tableSize + 2 : 0)));
}

SymbolModel& SymbolModel::operator=(const SymbolModel& o) {
    if (this != &o) {
        SymbolModel copy(o);
        *this = std::move(copy);
    }
    return *this;
}

SymbolModel::SymbolModel(SymbolModel&& o) noexcept
    : distribution(o.distribution), symbolCount(o.symbolCount), decoderTable(o.decoderTable), totalCount(o.totalCount),
      updateCycle(o.updateCycle), symbolsUntilUpdate(o.symbolsUntilUpdate), lastSymbol(o.lastSymbol), tableSize(o.tableSize),
      tableShift(o.tableShift), m_symbols(o.m_symbols), m_storage(std::move(o.m_storage)) {
    o.distribution = o.symbolCount = o.decoderTable = nullptr;
}

SymbolModel& SymbolModel::operator=(SymbolModel&& o) noexcept {
    distribution = o.distribution;
    symbolCount = o.symbolCount;
    decoderTable = o.decoderTable;
    totalCount = o.totalCount;
    updateCycle = o.updateCycle;
    symbolsUntilUpdate = o.symbolsUntilUpdate;
    lastSymbol = o.lastSymbol;
    tableSize = o.tableSize;
    tableShift = o.tableShift;
    m_symbols = o.m_symbols;
    m_storage = std::move(o.m_storage);
    o.distribution = o.symbolCount = o.decoderTable = nullptr;
    return *this;
}

void SymbolModel::reset() {
    lastSymbol = m_symbols - 1;
    totalCount = 0;
    updateCycle = m_symbols;
    for (uint32_t k = 0; k < m_symbols; ++k) symbolCount[k] = 1;
    update();
    symbolsUntilUpdate = updateCycle = (m_symbols + 6) >> 1;
}

void SymbolModel::update(bool buildTable) {
    if ((totalCount += updateCycle) > kDmMaxCount) {
        totalCount = 0;
        for (uint32_t n = 0; n < m_symbols; ++n) totalCount += (symbolCount[n] = (symbolCount[n] + 1) >> 1);
    }
    // Cumulative distribution scaled to 2^15, and (decoders) the table of first symbols per slot.
    uint32_t sum = 0, s = 0;
    const uint32_t scale = 0x80000000u / totalCount;
    if (tableSize == 0 || !buildTable) {
        for (uint32_t k = 0; k < m_symbols; ++k) {
            distribution[k] = (scale * sum) >> (31 - kDmLengthShift);
            sum += symbolCount[k];
        }
    } else {
        for (uint32_t k = 0; k < m_symbols; ++k) {
            distribution[k] = (scale * sum) >> (31 - kDmLengthShift);
            sum += symbolCount[k];
            const uint32_t w = distribution[k] >> tableShift;
            while (s < w) decoderTable[++s] = k - 1;
        }
        decoderTable[0] = 0;
        while (s <= tableSize) decoderTable[++s] = m_symbols - 1;
    }
    updateCycle = (5 * updateCycle) >> 2;
    const uint32_t maxCycle = (m_symbols + 6) << 3;
    if (updateCycle > maxCycle) updateCycle = maxCycle;
    symbolsUntilUpdate = updateCycle;
}

void ArithmeticEncoder::done() {
    // Move base into the interval so that the bytes written identify it, then emit the remaining
    // bytes: one more when the interval is wide, two when it is narrow. The zero bytes after them
    // are what the decoder reads ahead on its last renormalisation (LASzip writes the same).
    const uint32_t initBase = m_base;
    bool anotherByte = true;
    if (m_length > 2 * kAcMinLength) {
        m_base += kAcMinLength;
        m_length = kAcMinLength >> 1;
    } else {
        m_base += kAcMinLength >> 1;
        m_length = kAcMinLength >> 9;
        anotherByte = false;
    }
    if (initBase > m_base) propagateCarry();
    renormalize();
    const std::size_t zeros = anotherByte ? 3 : 2;
    if (m_out.size() < m_size + zeros) m_out.resize(m_size + zeros);
    std::memset(m_out.data() + m_size, 0, zeros);
    m_out.resize(m_size + zeros);
    rebind();
    m_size += zeros;
}

}  // namespace fenestra::laz
