#pragma once
// LASzip's adaptive arithmetic (range) coder, written from the format's description: a 32-bit
// range coder with byte-wise renormalisation, adaptive multi-symbol models (with a lookup table
// for fast decoding) and adaptive bit models. Every LAZ item codec (compressor 1, 2 and 3) is
// built on these, so the bit-exact behaviour of LASzip's ArithmeticDecoder / ArithmeticEncoder /
// ArithmeticModel / ArithmeticBitModel is the contract here: the same models updated at the same
// moments, the same renormalisation, the same final bytes.
//
// The decoder reads from a memory span (a chunk, or one layer of a compressor-3 chunk). Reading
// past the end of the span never touches memory outside it: the decoder feeds zero bytes and
// remembers that it overran (overran()); a caller checks that after a chunk and reports the chunk
// as corrupt/truncated. Every decode call does bounded work, so garbage input cannot loop forever.
//
// The encoder appends to a std::vector<uint8_t> it owns; done() flushes the final bytes exactly as
// LASzip does (so decoders that read a few bytes ahead stay in sync) and bytes() hands them out.
//
// Hot paths are inline (header-only) because item codecs call them several times per field.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

namespace fenestra::laz {

// The per-symbol paths below are forced inline: GCC otherwise keeps normalize() and decodeSymbol()
// out of line (an item codec has dozens of call sites), and every call then stores the coder state
// to memory and loads it back, on the serial chain from one symbol to the next.
#define FENESTRA_LAZ_HOT inline __attribute__((always_inline))

// Constants of LASzip's coder (they define the bit stream; do not change).
inline constexpr uint32_t kAcBufferSize = 1024;
inline constexpr uint32_t kAcMinLength = 0x01000000u;  // renormalise when length drops below 2^24
inline constexpr uint32_t kAcMaxLength = 0xFFFFFFFFu;
inline constexpr uint32_t kBmLengthShift = 13;  // bit model probabilities have 13 bits
inline constexpr uint32_t kBmMaxCount = 1u << kBmLengthShift;
inline constexpr uint32_t kDmLengthShift = 15;  // symbol model probabilities have 15 bits
inline constexpr uint32_t kDmMaxCount = 1u << kDmLengthShift;

/// Adaptive model of a binary event (LASzip's ArithmeticBitModel). Starts at probability 1/2 and
/// re-estimates the probability of a 0 after a growing number of coded bits (4, 6, 9, ... up to 64).
class BitModel {
public:
    BitModel() { reset(); }
    /// Back to the initial state (LASzip's init()); item codecs reset models at every chunk.
    void reset();

    // State, public for the coder (the coder and the model form one algorithm).
    uint32_t bit0Count, bitCount, bit0Prob, bitsUntilUpdate, updateCycle;
    void update();
};

/// Adaptive model of `symbols` events, 2..2048 (LASzip's ArithmeticModel). Decoders find a symbol
/// through a lookup table of 2^k entries (about 4 per symbol) and a short bisection.
class SymbolModel {
public:
    explicit SymbolModel(uint32_t symbols = 2);
    SymbolModel(const SymbolModel& other);
    SymbolModel& operator=(const SymbolModel& other);
    SymbolModel(SymbolModel&& other) noexcept;
    SymbolModel& operator=(SymbolModel&& other) noexcept;
    ~SymbolModel() = default;

    /// Back to uniform counts (LASzip's init(0)); called at the start of every chunk.
    void reset();
    uint32_t symbols() const { return m_symbols; }

    // State used by the coder. The three arrays live in one allocation (distribution, counts,
    // lookup table) so a decode touches few cache lines.
    uint32_t* distribution = nullptr;
    uint32_t* symbolCount = nullptr;
    uint32_t* decoderTable = nullptr;
    uint32_t totalCount = 0, updateCycle = 0, symbolsUntilUpdate = 0, lastSymbol = 0;
    uint32_t tableSize = 0, tableShift = 0;
    /// Re-estimates the distribution; `decoderTable` false skips rebuilding the decoder's lookup
    /// table (the encoder never reads it; reset() always rebuilds it).
    void update(bool decoderTable = true);

private:
    void allocate();
    uint32_t m_symbols;
    std::unique_ptr<uint32_t[]> m_storage;
};

/// Decoder over a byte span. init() reads the first 4 bytes (LASzip's init(instream)).
class ArithmeticDecoder {
public:
    ArithmeticDecoder() = default;
    ArithmeticDecoder(const uint8_t* data, size_t size) { start(data, size); }
    /// Points the decoder at `data` and reads the initial 4 bytes (fewer available: zero-filled and
    /// overran() becomes true).
    void start(const uint8_t* data, size_t size) {
        m_data = data;
        m_end = data + size;
        m_cur = data;
        m_overran = false;
        m_length = kAcMaxLength;
        m_value = (uint32_t(nextByte()) << 24);
        m_value |= (uint32_t(nextByte()) << 16);
        m_value |= (uint32_t(nextByte()) << 8);
        m_value |= uint32_t(nextByte());
    }

    /// True when the decoder needed bytes beyond the end of its span: the data was cut or corrupt.
    bool overran() const { return m_overran; }
    /// Bytes consumed so far from the span (position of the next byte to read).
    size_t consumed() const { return size_t(m_cur - m_data); }

    FENESTRA_LAZ_HOT uint32_t decodeBit(BitModel& m) {
        uint32_t x = m.bit0Prob * (m_length >> kBmLengthShift);
        uint32_t sym = (m_value >= x);
        if (sym == 0) {
            m_length = x;
            ++m.bit0Count;
        } else {
            m_value -= x;
            m_length -= x;
        }
        normalize();
        if (--m.bitsUntilUpdate == 0) m.update();
        return sym;
    }

    FENESTRA_LAZ_HOT uint32_t decodeSymbol(SymbolModel& m);

    /// Raw bits without a model, 1..32 bits (LASzip's readBits; more than 19 bits split in two).
    FENESTRA_LAZ_HOT uint32_t readBits(uint32_t bits) {
        if (bits > 19) {
            const uint32_t lower = readShort();
            return (readRaw(bits - 16) << 16) | lower;
        }
        return readRaw(bits);
    }
    uint32_t readBit() { return readRaw(1); }
    FENESTRA_LAZ_HOT uint32_t readShort() { return readRaw(16) & 0xFFFFu; }  // corrupt input can make it exceed 16 bits
    uint32_t readInt() {
        uint32_t lower = readShort();
        uint32_t upper = readShort();
        return (upper << 16) | lower;
    }
    uint64_t readInt64() {
        uint64_t lower = readInt();
        uint64_t upper = readInt();
        return (upper << 32) | lower;
    }
    float readFloat() {
        uint32_t u = readInt();
        float f;
        std::memcpy(&f, &u, 4);
        return f;
    }
    double readDouble() {
        uint64_t u = readInt64();
        double d;
        std::memcpy(&d, &u, 8);
        return d;
    }

private:
    // `bits` (<= 19) raw bits: the interval is split into 2^bits equal parts.
    FENESTRA_LAZ_HOT uint32_t readRaw(uint32_t bits) {
        m_length >>= bits;
        const uint32_t sym = m_value / m_length;
        m_value -= m_length * sym;
        normalize();
        return sym;
    }
    FENESTRA_LAZ_HOT uint8_t nextByte() {
        if (m_cur < m_end) return *m_cur++;
        m_overran = true;
        return 0;
    }
    // After every decode: shift in as many bytes as the interval needs (0..3) without a branch on
    // how many — whether a symbol renormalises is a coin flip the branch predictor loses half the
    // time. Near the end of the span (and for a zero length, corrupt input) the byte-wise path.
    FENESTRA_LAZ_HOT void normalize() {
        if (m_end - m_cur >= 4 && m_length != 0) [[likely]] {
            const uint32_t n = uint32_t(__builtin_clz(m_length)) >> 3;  // bytes until length >= 2^24
            uint32_t word;
            std::memcpy(&word, m_cur, 4);
            word = __builtin_bswap32(word);  // the next 4 bytes, first byte on top
            m_value = uint32_t(((uint64_t(m_value) << 32) | word) >> (32 - 8 * n));
            m_length <<= 8 * n;
            m_cur += n;
        } else if (m_length < kAcMinLength) {
            renormalize();
        }
    }
    FENESTRA_LAZ_HOT void renormalize() {
        if (m_length == 0) {  // impossible for valid streams; corrupt ones must not loop forever
            m_overran = true;
            m_length = kAcMaxLength;
            return;
        }
        do {
            m_value = (m_value << 8) | nextByte();
        } while ((m_length <<= 8) < kAcMinLength);
    }

    const uint8_t* m_data = nullptr;
    const uint8_t* m_cur = nullptr;
    const uint8_t* m_end = nullptr;
    uint32_t m_value = 0, m_length = kAcMaxLength;
    bool m_overran = false;
};

/// Encoder appending to its own byte vector. Call done() once at the end of a chunk (or layer).
class ArithmeticEncoder {
public:
    ArithmeticEncoder() { restart(); }
    // Copies and moves point m_buf at their own buffer.
    ArithmeticEncoder(const ArithmeticEncoder& o) : m_out(o.m_out), m_size(o.m_size), m_base(o.m_base), m_length(o.m_length) { rebind(); }
    ArithmeticEncoder(ArithmeticEncoder&& o) noexcept : m_out(std::move(o.m_out)), m_size(o.m_size), m_base(o.m_base), m_length(o.m_length) {
        rebind();
        o.rebind();
    }
    ArithmeticEncoder& operator=(ArithmeticEncoder o) noexcept {
        m_out.swap(o.m_out);
        m_size = o.m_size;
        m_base = o.m_base;
        m_length = o.m_length;
        rebind();
        return *this;
    }
    ~ArithmeticEncoder() = default;
    /// Empties the output and resets the interval (start of a new chunk/layer).
    void restart() {
        m_size = 0;
        m_base = 0;
        m_length = kAcMaxLength;
    }

    FENESTRA_LAZ_HOT void encodeBit(BitModel& m, uint32_t bit) {
        uint32_t x = m.bit0Prob * (m_length >> kBmLengthShift);
        if (bit == 0) {
            m_length = x;
            ++m.bit0Count;
        } else {
            uint32_t initBase = m_base;
            m_base += x;
            m_length -= x;
            if (initBase > m_base) propagateCarry();
        }
        normalize();
        if (--m.bitsUntilUpdate == 0) m.update();
    }

    FENESTRA_LAZ_HOT void encodeSymbol(SymbolModel& m, uint32_t sym);

    FENESTRA_LAZ_HOT void writeBits(uint32_t bits, uint32_t value) {
        if (bits > 19) {
            writeShort(value & 0xFFFFu);
            value >>= 16;
            bits -= 16;
        }
        uint32_t initBase = m_base;
        m_length >>= bits;
        m_base += value * m_length;
        if (initBase > m_base) propagateCarry();
        normalize();
    }
    void writeBit(uint32_t bit) { writeBits(1, bit); }
    void writeShort(uint32_t value) { writeBits(16, value); }
    void writeInt(uint32_t value) {
        writeShort(value & 0xFFFFu);
        writeShort(value >> 16);
    }
    void writeInt64(uint64_t value) {
        writeInt(uint32_t(value));
        writeInt(uint32_t(value >> 32));
    }
    void writeFloat(float f) {
        uint32_t u;
        std::memcpy(&u, &f, 4);
        writeInt(u);
    }
    void writeDouble(double d) {
        uint64_t u;
        std::memcpy(&u, &d, 8);
        writeInt64(u);
    }

    /// Flushes the interval: after this, bytes() is the complete coded stream (before it, bytes()
    /// is a scratch buffer).
    void done();
    const std::vector<uint8_t>& bytes() const { return m_out; }
    std::vector<uint8_t>& bytes() { return m_out; }

private:
    void propagateCarry() {
        // A carry out of base adds one to the bytes already written: 0xFF bytes become 0 and
        // carry on to the previous byte.
        for (size_t i = m_size; i-- > 0;) {
            if (m_buf[i] == 0xFF) {
                m_buf[i] = 0;
            } else {
                ++m_buf[i];
                return;
            }
        }
    }
    // After every code step: emit as many top bytes of base as the interval needs (0..3) without
    // a branch on whether it needs any (a coin flip per symbol). The 4-byte store may write past
    // the bytes kept; the buffer always has room for it.
    FENESTRA_LAZ_HOT void normalize() {
        if (m_cap - m_size < 4) [[unlikely]]
            grow();
        const uint32_t n = uint32_t(__builtin_clz(m_length | 1u)) >> 3;  // bytes until length >= 2^24
        const uint32_t top = __builtin_bswap32(m_base);
        std::memcpy(m_buf + m_size, &top, 4);
        m_size += n;
        m_base = uint32_t(uint64_t(m_base) << (8 * n));
        m_length <<= 8 * n;
    }
    void renormalize() { normalize(); }  // only called when length < 2^24: emits 1..3 bytes

    void rebind() {
        m_buf = m_out.data();
        m_cap = m_out.size();
    }
    // Room for the 4-byte store of normalize() (the cold path).
    void grow() {
        m_out.resize(m_out.size() < 1024 ? 4096 : 2 * m_out.size());
        rebind();
    }

    std::vector<uint8_t> m_out;  // m_size bytes coded, the rest scratch (trimmed by done())
    // m_out's data and size beside the coder state: the per-symbol path then needs no load of the
    // vector's pointers (reloaded after every byte store otherwise, as a byte store may alias them).
    uint8_t* m_buf = nullptr;
    std::size_t m_cap = 0;
    std::size_t m_size = 0;
    uint32_t m_base = 0, m_length = kAcMaxLength;
};

// ---- inline hot paths -------------------------------------------------------------------------

FENESTRA_LAZ_HOT uint32_t ArithmeticDecoder::decodeSymbol(SymbolModel& m) {
    // Table lookup narrows the search (usually to one symbol), bisection finishes it.
    const uint32_t* dist = m.distribution;
    uint32_t y = m_length;
    m_length >>= kDmLengthShift;
    const uint32_t dv = m_value / m_length;
    uint32_t t = dv >> m.tableShift;
    t = t > m.tableSize ? m.tableSize : t;  // only corrupt input gets here (value >= length)
    uint32_t sym = m.decoderTable[t];
    uint32_t n = m.decoderTable[t + 1] + 1;
    while (n > sym + 1) {
        const uint32_t k = (sym + n) >> 1;
        // Selects through a mask: the comparison is data-dependent, a mispredicted branch costs
        // more than both sides.
        const uint32_t below = 0u - uint32_t(dist[k] <= dv);  // all ones: the symbol is >= k
        sym = (k & below) | (sym & ~below);
        n = (n & below) | (k & ~below);
    }
    const uint32_t x = dist[sym] * m_length;
    const uint32_t yNext = dist[sym + 1] * m_length;  // past the last symbol: symbolCount[0], unused
    y = sym != m.lastSymbol ? yNext : y;
    m_value -= x;
    m_length = y - x;
    normalize();
    ++m.symbolCount[sym];
    if (--m.symbolsUntilUpdate == 0) m.update();
    return sym;
}

FENESTRA_LAZ_HOT void ArithmeticEncoder::encodeSymbol(SymbolModel& m, uint32_t sym) {
    uint32_t x, initBase = m_base;
    if (sym == m.lastSymbol) {
        // The last symbol's interval ends at the top: no second product needed.
        x = m.distribution[sym] * (m_length >> kDmLengthShift);
        m_base += x;
        m_length -= x;
    } else {
        m_length >>= kDmLengthShift;
        x = m.distribution[sym] * m_length;
        m_base += x;
        m_length = m.distribution[sym + 1] * m_length - x;
    }
    if (initBase > m_base) propagateCarry();
    normalize();
    ++m.symbolCount[sym];
    if (--m.symbolsUntilUpdate == 0) m.update(false);
}

}  // namespace fenestra::laz
