// Compressor 3 item codecs (POINT14, RGB14, RGBNIR14, WAVEPACKET14, BYTE14, all item version 3),
// written from LASzip's description of the format (lasreaditemcompressed_v3 / laswriteitemcompressed_v3
// are the reference for the bit stream). What must match LASzip bit for bit is noted where it is
// not obvious; everything else (structure, names, the lazy model handling) is our own.

#include "io/laz/laz_items_v3.h"

#include "io/laz/arithmetic_coder.h"
#include "io/laz/integer_compressor.h"
#include "io/laz/streaming_median.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

namespace fenestra::laz {
namespace {

// ---- little helpers --------------------------------------------------------------------------

inline uint16_t ld16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
inline uint32_t ld32(const uint8_t* p) { return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24); }
inline uint64_t ld64(const uint8_t* p) { return uint64_t(ld32(p)) | (uint64_t(ld32(p + 4)) << 32); }
inline void st16(uint8_t* p, uint16_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
}
inline void st32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (8 * i));
}
inline void st64(uint8_t* p, uint64_t v) {
    st32(p, uint32_t(v));
    st32(p + 4, uint32_t(v >> 32));
}
inline void put32(std::vector<uint8_t>& out, uint32_t v) {
    const size_t at = out.size();
    out.resize(at + 4);
    st32(out.data() + at, v);
}
inline uint8_t clampU8(int v) { return uint8_t(v <= 0 ? 0 : (v >= 255 ? 255 : v)); }

/// Symbol models LASzip creates only when a context value first occurs (e.g. one classification
/// model per previous class). A model first used in a chunk starts fresh, exactly as LASzip's
/// create-then-init does; the epoch avoids resetting all 64 models of a context at every chunk.
class LazyModels {
public:
    LazyModels(size_t count, uint32_t symbols) : m_models(count), m_epoch(count, 0), m_symbols(symbols) {}
    void newChunk() { ++m_current; }
    SymbolModel& operator[](size_t i) {
        auto& m = m_models[i];
        if (!m) {
            m = std::make_unique<SymbolModel>(m_symbols);
        } else if (m_epoch[i] != m_current) {
            m->reset();
        }
        m_epoch[i] = m_current;
        return *m;
    }

private:
    std::vector<std::unique_ptr<SymbolModel>> m_models;
    std::vector<uint32_t> m_epoch;
    uint32_t m_symbols;
    uint32_t m_current = 1;
};

// LASzip's context of (number of returns, return number) for the X/Y predictors: 6 classes that
// separate single, first, last and intermediate returns (table from the format; rows n, columns r).
constexpr uint8_t kReturnMap6[16][16] = {
    {0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5}, {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
    {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3}, {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4}, {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4}, {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5}, {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};

/// The Z predictor's context: how deep a return lies in its pulse, |n - r| capped at 7 (LASzip's
/// number_return_level_8ctx is exactly this).
inline uint32_t returnLevel(uint32_t n, uint32_t r) { return std::min<uint32_t>(n > r ? n - r : r - n, 7); }

// GPS time coding constants of LASzip (multipliers of the last difference that get their own symbol).
constexpr int32_t kGpsMulti = 500;
constexpr int32_t kGpsMultiMinus = -10;
constexpr uint32_t kGpsMultiCodeFull = uint32_t(kGpsMulti - kGpsMultiMinus + 1);  // 511
constexpr uint32_t kGpsMultiTotal = uint32_t(kGpsMulti - kGpsMultiMinus + 5);     // 515

inline bool fitsI32(int64_t v) { return v == int64_t(int32_t(v)); }
inline int32_t wrapMul(int32_t a, int32_t b) { return int32_t(uint32_t(int64_t(a) * int64_t(b))); }

// ---- the POINT14 record ----------------------------------------------------------------------

/// The 30 bytes of a format 6–10 record, unpacked.
struct Point14 {
    int32_t x = 0, y = 0, z = 0;
    uint16_t intensity = 0;
    uint8_t returnNumber = 0, numberOfReturns = 0;  // 4 bits each
    uint8_t classFlags = 0, scannerChannel = 0, scanDirection = 0, edgeOfFlightLine = 0;
    uint8_t classification = 0, userData = 0;
    int16_t scanAngle = 0;
    uint16_t pointSource = 0;
    uint64_t gps = 0;             // the double's bits: LASzip predicts GPS times as 64-bit integers
    bool gpsChanged = false;      // did this point's GPS time differ from its predecessor's (a context)

    void unpack(const uint8_t* p) {
        x = int32_t(ld32(p));
        y = int32_t(ld32(p + 4));
        z = int32_t(ld32(p + 8));
        intensity = ld16(p + 12);
        returnNumber = p[14] & 15;
        numberOfReturns = p[14] >> 4;
        classFlags = p[15] & 15;
        scannerChannel = (p[15] >> 4) & 3;
        scanDirection = (p[15] >> 6) & 1;
        edgeOfFlightLine = p[15] >> 7;
        classification = p[16];
        userData = p[17];
        scanAngle = int16_t(ld16(p + 18));
        pointSource = ld16(p + 20);
        gps = ld64(p + 22);
    }
    void pack(uint8_t* p) const {
        st32(p, uint32_t(x));
        st32(p + 4, uint32_t(y));
        st32(p + 8, uint32_t(z));
        st16(p + 12, intensity);
        p[14] = uint8_t(returnNumber | (numberOfReturns << 4));
        p[15] = uint8_t(classFlags | (scannerChannel << 4) | (scanDirection << 6) | (edgeOfFlightLine << 7));
        p[16] = classification;
        p[17] = userData;
        st16(p + 18, uint16_t(scanAngle));
        st16(p + 20, pointSource);
        st64(p + 22, gps);
    }
    uint32_t flagsSymbol() const { return uint32_t(edgeOfFlightLine << 5) | uint32_t(scanDirection << 4) | classFlags; }
};

// ---- layers ----------------------------------------------------------------------------------

/// One layer of a chunk as the decoder sees it.
struct InLayer {
    uint32_t bit = 0;        // LayerBits it belongs to (0: the mandatory XY layer)
    const char* name = "";   // for messages
    uint32_t size = 0;       // bytes in this chunk
    uint64_t offset = 0;     // where it starts inside the chunk
    bool active = false;     // requested and non-empty: its fields are decoded
    ArithmeticDecoder dec;
};

/// One layer as the encoder builds it.
struct OutLayer {
    ArithmeticEncoder enc;
    bool changed = false;  // a value differed from its prediction's source somewhere in the chunk
};

// ---- item readers ----------------------------------------------------------------------------

class ItemReader {
public:
    virtual ~ItemReader() = default;
    std::vector<InLayer>& layers() { return m_layers; }
    /// Starts a chunk from the raw first item; POINT14 sets `context` (the scanner channel).
    virtual void init(const uint8_t* raw, uint32_t& context) = 0;
    virtual void read(uint8_t* out, uint32_t& context) = 0;

protected:
    void addLayer(uint32_t bit, const char* name) {
        m_layers.emplace_back();
        m_layers.back().bit = bit;
        m_layers.back().name = name;
    }
    std::vector<InLayer> m_layers;
};

class ItemWriter {
public:
    virtual ~ItemWriter() = default;
    std::vector<OutLayer>& layers() { return m_layers; }
    virtual void init(const uint8_t* raw, uint32_t& context) = 0;
    virtual void write(const uint8_t* item, uint32_t& context) = 0;

protected:
    std::vector<OutLayer> m_layers;
};

// ---- POINT14 ---------------------------------------------------------------------------------

/// Everything POINT14 predicts from, for one scanner channel.
struct Point14Context {
    bool unused = true;
    Point14 last;
    std::vector<SymbolModel> changedValues = std::vector<SymbolModel>(8, SymbolModel(128));
    SymbolModel scannerChannel{3};
    LazyModels numberOfReturns{16, 16}, returnNumber{16, 16};
    SymbolModel returnNumberGpsSame{13};
    IntegerCompressor icDx{32, 2}, icDy{32, 22}, icZ{32, 20};
    LazyModels classification{64, 256}, flags{64, 64}, userData{64, 256};
    IntegerCompressor icIntensity{16, 4}, icScanAngle{16, 2}, icPointSource{16, 1};
    SymbolModel gpsMulti{kGpsMultiTotal}, gps0Diff{5};
    IntegerCompressor icGps{32, 9};
    Median5 xDiff[12], yDiff[12];
    int32_t lastZ[8] = {};
    uint16_t lastIntensity[8] = {};
    // Up to four interleaved GPS time sequences (e.g. several flight lines' pulses).
    uint32_t gpsLast = 0, gpsNext = 0;
    uint64_t lastGps[4] = {};
    int32_t lastGpsDiff[4] = {};
    int32_t multiExtreme[4] = {};

    /// LASzip's createAndInit: fresh models, predictors seeded from `seed`.
    void start(const Point14& seed) {
        for (auto& m : changedValues) m.reset();
        scannerChannel.reset();
        numberOfReturns.newChunk();
        returnNumber.newChunk();
        returnNumberGpsSame.reset();
        icDx.reset();
        icDy.reset();
        icZ.reset();
        classification.newChunk();
        flags.newChunk();
        userData.newChunk();
        icIntensity.reset();
        icScanAngle.reset();
        icPointSource.reset();
        gpsMulti.reset();
        gps0Diff.reset();
        icGps.reset();
        for (auto& m : xDiff) m.reset();
        for (auto& m : yDiff) m.reset();
        std::fill(std::begin(lastZ), std::end(lastZ), seed.z);
        std::fill(std::begin(lastIntensity), std::end(lastIntensity), seed.intensity);
        gpsLast = gpsNext = 0;
        std::fill(std::begin(lastGpsDiff), std::end(lastGpsDiff), 0);
        std::fill(std::begin(multiExtreme), std::end(multiExtreme), 0);
        lastGps[0] = seed.gps;
        lastGps[1] = lastGps[2] = lastGps[3] = 0;
        last = seed;
        last.gpsChanged = false;
        unused = false;
    }
};

/// The four channel contexts of one POINT14 codec.
class Point14Contexts {
public:
    Point14Context& get(uint32_t c) { return *m_ctx[c]; }
    bool unused(uint32_t c) const { return !m_ctx[c] || m_ctx[c]->unused; }
    void markAllUnused() {
        for (auto& c : m_ctx)
            if (c) c->unused = true;
    }
    void start(uint32_t c, const Point14& seed) {
        if (!m_ctx[c]) m_ctx[c] = std::make_unique<Point14Context>();
        m_ctx[c]->start(seed);
    }
    /// Moves from channel `current` to `channel` (both set, with the items' `context`); a channel
    /// without a last point in this chunk starts from the current channel's last point.
    Point14Context& switchTo(uint32_t& current, uint32_t channel, uint32_t& context) {
        if (unused(channel)) {
            const Point14 seed = get(current).last;
            start(channel, seed);
        }
        current = channel;
        context = channel;
        return get(channel);
    }

private:
    std::array<std::unique_ptr<Point14Context>, 4> m_ctx;
};

enum Point14Layer { kXY, kZ, kClass, kFlags, kIntensity, kScanAngle, kUserData, kPointSource, kGps, kPoint14Layers };

class Point14Reader final : public ItemReader {
public:
    Point14Reader() {
        addLayer(0, "XY/returns");
        addLayer(kLayerZ, "Z");
        addLayer(kLayerClassification, "classification");
        addLayer(kLayerFlags, "flags");
        addLayer(kLayerIntensity, "intensity");
        addLayer(kLayerScanAngle, "scan angle");
        addLayer(kLayerUserData, "user data");
        addLayer(kLayerPointSource, "point source");
        addLayer(kLayerGpsTime, "GPS time");
    }

    void init(const uint8_t* raw, uint32_t& context) override {
        Point14 p;
        p.unpack(raw);
        m_ctx.markAllUnused();
        m_current = p.scannerChannel;
        context = m_current;
        m_ctx.start(m_current, p);
    }

    void read(uint8_t* out, uint32_t& context) override {
        Point14Context* c = &m_ctx.get(m_current);
        ArithmeticDecoder& xy = m_layers[kXY].dec;

        // The change mask is coded in the context of the previous point's return type and
        // whether its GPS time had changed.
        const Point14& prev = c->last;
        const uint32_t lpr = (prev.returnNumber == 1 ? 1u : 0u) + (prev.returnNumber >= prev.numberOfReturns ? 2u : 0u) +
                             (prev.gpsChanged ? 4u : 0u);
        const uint32_t changed = xy.decodeSymbol(c->changedValues[lpr]);
        if (changed & (1u << 6)) {
            // Another scanner channel: from here on predict from that channel's last point; a
            // channel seen first in this chunk starts from the current channel's last point.
            const uint32_t channel = (m_current + xy.decodeSymbol(c->scannerChannel) + 1) & 3;
            c = &m_ctx.switchTo(m_current, channel, context);
            c->last.scannerChannel = uint8_t(channel);
        }
        Point14& p = c->last;
        const bool pointSourceChange = changed & (1u << 5);
        const bool gpsChange = changed & (1u << 4);
        const bool scanAngleChange = changed & (1u << 3);

        const uint32_t lastN = p.numberOfReturns, lastR = p.returnNumber;
        uint32_t n = lastN;
        if (changed & (1u << 2)) {
            n = xy.decodeSymbol(c->numberOfReturns[lastN]);
            p.numberOfReturns = uint8_t(n);
        }
        uint32_t r = lastR;
        switch (changed & 3) {
            case 0: break;
            case 1: r = (lastR + 1) & 15; break;
            case 2: r = (lastR + 15) & 15; break;
            default:
                if (gpsChange)
                    r = xy.decodeSymbol(c->returnNumber[lastR]);
                else
                    r = (lastR + xy.decodeSymbol(c->returnNumberGpsSame) + 2) & 15;
        }
        p.returnNumber = uint8_t(r);

        const uint32_t m = kReturnMap6[n][r];
        const uint32_t l = returnLevel(n, r);
        const uint32_t cpr = (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u);
        const uint32_t single = n == 1 ? 1u : 0u;
        const uint32_t mg = (m << 1) | (gpsChange ? 1u : 0u);

        int32_t diff = c->icDx.decompress(xy, c->xDiff[mg].get(), single);
        p.x = int32_t(uint32_t(p.x) + uint32_t(diff));
        c->xDiff[mg].add(diff);
        uint32_t kBits = c->icDx.k();
        diff = c->icDy.decompress(xy, c->yDiff[mg].get(), single + (kBits < 20 ? (kBits & ~1u) : 20));
        p.y = int32_t(uint32_t(p.y) + uint32_t(diff));
        c->yDiff[mg].add(diff);

        if (m_layers[kZ].active) {
            kBits = (c->icDx.k() + c->icDy.k()) / 2;
            p.z = c->icZ.decompress(m_layers[kZ].dec, c->lastZ[l], single + (kBits < 18 ? (kBits & ~1u) : 18));
            c->lastZ[l] = p.z;
        }
        if (m_layers[kClass].active) {
            const uint32_t ctx = ((p.classification & 0x1Fu) << 1) + (cpr == 3 ? 1u : 0u);
            p.classification = uint8_t(m_layers[kClass].dec.decodeSymbol(c->classification[ctx]));
        }
        if (m_layers[kFlags].active) {
            const uint32_t f = m_layers[kFlags].dec.decodeSymbol(c->flags[p.flagsSymbol()]);
            p.edgeOfFlightLine = uint8_t((f >> 5) & 1);
            p.scanDirection = uint8_t((f >> 4) & 1);
            p.classFlags = uint8_t(f & 15);
        }
        if (m_layers[kIntensity].active) {
            const uint32_t ctx = (cpr << 1) | (gpsChange ? 1u : 0u);
            p.intensity = uint16_t(c->icIntensity.decompress(m_layers[kIntensity].dec, c->lastIntensity[ctx], cpr));
            c->lastIntensity[ctx] = p.intensity;
        }
        if (m_layers[kScanAngle].active && scanAngleChange)
            p.scanAngle = int16_t(c->icScanAngle.decompress(m_layers[kScanAngle].dec, p.scanAngle, gpsChange ? 1u : 0u));
        if (m_layers[kUserData].active)
            p.userData = uint8_t(m_layers[kUserData].dec.decodeSymbol(c->userData[p.userData / 4]));
        if (m_layers[kPointSource].active && pointSourceChange)
            p.pointSource = uint16_t(c->icPointSource.decompress(m_layers[kPointSource].dec, p.pointSource));
        if (m_layers[kGps].active && gpsChange) {
            readGps(*c, m_layers[kGps].dec);
            p.gps = c->lastGps[c->gpsLast];
        }
        p.pack(out);
        p.gpsChanged = gpsChange;
    }

private:
    // LASzip keeps four GPS sequences; a code can switch to another one, after which the time is
    // coded again relative to that sequence. A valid stream switches at most once per point, so a
    // second switch means garbage (and would otherwise recurse without bound).
    static void readGps(Point14Context& c, ArithmeticDecoder& dec) {
        for (int switches = 0; switches < 3; ++switches) {
            uint32_t& last = c.gpsLast;
            if (c.lastGpsDiff[last] == 0) {
                const uint32_t multi = dec.decodeSymbol(c.gps0Diff);
                if (multi == 0) {
                    c.lastGpsDiff[last] = c.icGps.decompress(dec, 0, 0);
                    c.lastGps[last] += uint64_t(int64_t(c.lastGpsDiff[last]));
                    c.multiExtreme[last] = 0;
                    return;
                }
                if (multi == 1) {
                    startSequence(c, dec);
                    return;
                }
                last = (last + multi - 1) & 3;
                continue;
            }
            const uint32_t multi = dec.decodeSymbol(c.gpsMulti);
            if (multi == 1) {
                c.lastGps[last] += uint64_t(int64_t(c.icGps.decompress(dec, c.lastGpsDiff[last], 1)));
                c.multiExtreme[last] = 0;
                return;
            }
            if (multi < kGpsMultiCodeFull) {
                int32_t diff;
                const int32_t lastDiff = c.lastGpsDiff[last];
                if (multi == 0) {
                    diff = c.icGps.decompress(dec, 0, 7);
                    noteExtreme(c, diff);
                } else if (multi < uint32_t(kGpsMulti)) {
                    diff = c.icGps.decompress(dec, wrapMul(int32_t(multi), lastDiff), multi < 10 ? 2 : 3);
                } else if (multi == uint32_t(kGpsMulti)) {
                    diff = c.icGps.decompress(dec, wrapMul(kGpsMulti, lastDiff), 4);
                    noteExtreme(c, diff);
                } else {
                    const int32_t neg = kGpsMulti - int32_t(multi);
                    if (neg > kGpsMultiMinus) {
                        diff = c.icGps.decompress(dec, wrapMul(neg, lastDiff), 5);
                    } else {
                        diff = c.icGps.decompress(dec, wrapMul(kGpsMultiMinus, lastDiff), 6);
                        noteExtreme(c, diff);
                    }
                }
                c.lastGps[last] += uint64_t(int64_t(diff));
                return;
            }
            if (multi == kGpsMultiCodeFull) {
                startSequence(c, dec);
                return;
            }
            last = (last + multi - kGpsMultiCodeFull) & 3;
        }
        throw ChunkDataError(dec.consumed(), "GPS time layer switches time sequences without end");
    }
    // An extreme multiplier seen more than three times in a row becomes the new difference.
    static void noteExtreme(Point14Context& c, int32_t diff) {
        if (++c.multiExtreme[c.gpsLast] > 3) {
            c.lastGpsDiff[c.gpsLast] = diff;
            c.multiExtreme[c.gpsLast] = 0;
        }
    }
    // A time far from every known sequence: its upper 32 bits predicted from the current
    // sequence's, the lower 32 raw.
    static void startSequence(Point14Context& c, ArithmeticDecoder& dec) {
        c.gpsNext = (c.gpsNext + 1) & 3;
        const uint32_t high = uint32_t(c.icGps.decompress(dec, int32_t(uint32_t(c.lastGps[c.gpsLast] >> 32)), 8));
        c.lastGps[c.gpsNext] = (uint64_t(high) << 32) | dec.readInt();
        c.gpsLast = c.gpsNext;
        c.lastGpsDiff[c.gpsLast] = 0;
        c.multiExtreme[c.gpsLast] = 0;
    }

    Point14Contexts m_ctx;
    uint32_t m_current = 0;
};

class Point14Writer final : public ItemWriter {
public:
    Point14Writer() { m_layers.resize(kPoint14Layers); }

    void init(const uint8_t* raw, uint32_t& context) override {
        Point14 p;
        p.unpack(raw);
        for (auto& l : m_layers) {
            l.enc.restart();
            l.changed = false;
        }
        // The decoder always reads the XY and Z layers (LASzip writes them unconditionally).
        m_layers[kXY].changed = m_layers[kZ].changed = true;
        m_ctx.markAllUnused();
        m_current = p.scannerChannel;
        context = m_current;
        m_ctx.start(m_current, p);
    }

    void write(const uint8_t* item, uint32_t& context) override {
        Point14 cur;
        cur.unpack(item);
        Point14Context* c = &m_ctx.get(m_current);
        ArithmeticEncoder& xy = m_layers[kXY].enc;

        const Point14& prev = c->last;
        const uint32_t lpr = (prev.returnNumber == 1 ? 1u : 0u) + (prev.returnNumber >= prev.numberOfReturns ? 2u : 0u) +
                             (prev.gpsChanged ? 4u : 0u);
        const uint32_t channel = cur.scannerChannel;
        // Changes are measured against the last point of the point's own channel when that channel
        // already has one in this chunk, else against the current channel's (its future seed).
        const Point14* ref = &c->last;
        if (channel != m_current && !m_ctx.unused(channel)) ref = &m_ctx.get(channel).last;

        const bool pointSourceChange = cur.pointSource != ref->pointSource;
        // Bits, not doubles, are compared so that -0.0 and NaN payloads survive the round trip.
        const bool gpsChange = cur.gps != ref->gps;
        const bool scanAngleChange = cur.scanAngle != ref->scanAngle;
        const uint32_t lastN = ref->numberOfReturns, lastR = ref->returnNumber;
        const uint32_t n = cur.numberOfReturns, r = cur.returnNumber;

        uint32_t changed = (channel != m_current ? 1u << 6 : 0u) | (pointSourceChange ? 1u << 5 : 0u) |
                           (gpsChange ? 1u << 4 : 0u) | (scanAngleChange ? 1u << 3 : 0u) | (n != lastN ? 1u << 2 : 0u);
        if (r != lastR) changed |= r == ((lastR + 1) & 15) ? 1u : (r == ((lastR + 15) & 15) ? 2u : 3u);
        xy.encodeSymbol(c->changedValues[lpr], changed);

        if (changed & (1u << 6)) {
            const int diff = int(channel) - int(m_current);
            xy.encodeSymbol(c->scannerChannel, uint32_t(diff > 0 ? diff - 1 : diff + 3));
            c = &m_ctx.switchTo(m_current, channel, context);
        }
        Point14& last = c->last;

        if (changed & (1u << 2)) xy.encodeSymbol(c->numberOfReturns[lastN], n);
        if ((changed & 3) == 3) {
            if (gpsChange) {
                xy.encodeSymbol(c->returnNumber[lastR], r);
            } else {
                const int diff = int(r) - int(lastR);
                xy.encodeSymbol(c->returnNumberGpsSame, uint32_t(diff > 1 ? diff - 2 : diff + 14));
            }
        }

        const uint32_t m = kReturnMap6[n][r];
        const uint32_t l = returnLevel(n, r);
        const uint32_t cpr = (r == 1 ? 1u : 0u) + (r >= n ? 2u : 0u);
        const uint32_t single = n == 1 ? 1u : 0u;
        const uint32_t mg = (m << 1) | (gpsChange ? 1u : 0u);

        int32_t diff = int32_t(uint32_t(cur.x) - uint32_t(last.x));
        c->icDx.compress(xy, c->xDiff[mg].get(), diff, single);
        c->xDiff[mg].add(diff);
        uint32_t kBits = c->icDx.k();
        diff = int32_t(uint32_t(cur.y) - uint32_t(last.y));
        c->icDy.compress(xy, c->yDiff[mg].get(), diff, single + (kBits < 20 ? (kBits & ~1u) : 20));
        c->yDiff[mg].add(diff);

        kBits = (c->icDx.k() + c->icDy.k()) / 2;
        c->icZ.compress(m_layers[kZ].enc, c->lastZ[l], cur.z, single + (kBits < 18 ? (kBits & ~1u) : 18));
        c->lastZ[l] = cur.z;

        if (cur.classification != last.classification) m_layers[kClass].changed = true;
        const uint32_t classCtx = ((last.classification & 0x1Fu) << 1) + (cpr == 3 ? 1u : 0u);
        m_layers[kClass].enc.encodeSymbol(c->classification[classCtx], cur.classification);

        if (cur.flagsSymbol() != last.flagsSymbol()) m_layers[kFlags].changed = true;
        m_layers[kFlags].enc.encodeSymbol(c->flags[last.flagsSymbol()], cur.flagsSymbol());

        if (cur.intensity != last.intensity) m_layers[kIntensity].changed = true;
        const uint32_t intCtx = (cpr << 1) | (gpsChange ? 1u : 0u);
        c->icIntensity.compress(m_layers[kIntensity].enc, c->lastIntensity[intCtx], cur.intensity, cpr);
        c->lastIntensity[intCtx] = cur.intensity;

        if (scanAngleChange) {
            m_layers[kScanAngle].changed = true;
            c->icScanAngle.compress(m_layers[kScanAngle].enc, last.scanAngle, cur.scanAngle, gpsChange ? 1u : 0u);
        }

        if (cur.userData != last.userData) m_layers[kUserData].changed = true;
        m_layers[kUserData].enc.encodeSymbol(c->userData[last.userData / 4], cur.userData);

        if (pointSourceChange) {
            m_layers[kPointSource].changed = true;
            c->icPointSource.compress(m_layers[kPointSource].enc, last.pointSource, cur.pointSource);
        }
        if (gpsChange) {
            m_layers[kGps].changed = true;
            writeGps(*c, m_layers[kGps].enc, cur.gps);
        }
        last = cur;
        last.gpsChanged = gpsChange;
    }

private:
    static bool fitsAgainst(uint64_t gps, uint64_t base, int32_t& diff) {
        const int64_t d = int64_t(gps - base);
        diff = int32_t(d);
        return fitsI32(d);
    }

    // Mirrors readGps: difference to the current sequence when it fits in 32 bits (as a multiple of
    // the last difference where that is close), else a switch to a sequence it fits, else a new one.
    static void writeGps(Point14Context& c, ArithmeticEncoder& enc, uint64_t gps) {
        for (;;) {
            uint32_t& last = c.gpsLast;
            int32_t diff;
            const bool fits = fitsAgainst(gps, c.lastGps[last], diff);
            if (fits) {
                if (c.lastGpsDiff[last] == 0) {
                    enc.encodeSymbol(c.gps0Diff, 0);
                    c.icGps.compress(enc, 0, diff, 0);
                    c.lastGpsDiff[last] = diff;
                    c.multiExtreme[last] = 0;
                } else {
                    const int32_t lastDiff = c.lastGpsDiff[last];
                    // LASzip quantises the ratio in float; the clamp only avoids undefined
                    // conversions of huge ratios, which land in the same branch either way.
                    float ratio = float(diff) / float(lastDiff);
                    ratio = std::clamp(ratio, -1.0e9f, 1.0e9f);
                    const int32_t multi = ratio >= 0 ? int32_t(ratio + 0.5f) : int32_t(ratio - 0.5f);
                    if (multi == 1) {
                        enc.encodeSymbol(c.gpsMulti, 1);
                        c.icGps.compress(enc, lastDiff, diff, 1);
                        c.multiExtreme[last] = 0;
                    } else if (multi > 0) {
                        if (multi < kGpsMulti) {
                            enc.encodeSymbol(c.gpsMulti, uint32_t(multi));
                            c.icGps.compress(enc, wrapMul(multi, lastDiff), diff, multi < 10 ? 2 : 3);
                        } else {
                            enc.encodeSymbol(c.gpsMulti, uint32_t(kGpsMulti));
                            c.icGps.compress(enc, wrapMul(kGpsMulti, lastDiff), diff, 4);
                            noteExtreme(c, diff);
                        }
                    } else if (multi < 0) {
                        if (multi > kGpsMultiMinus) {
                            enc.encodeSymbol(c.gpsMulti, uint32_t(kGpsMulti - multi));
                            c.icGps.compress(enc, wrapMul(multi, lastDiff), diff, 5);
                        } else {
                            enc.encodeSymbol(c.gpsMulti, uint32_t(kGpsMulti - kGpsMultiMinus));
                            c.icGps.compress(enc, wrapMul(kGpsMultiMinus, lastDiff), diff, 6);
                            noteExtreme(c, diff);
                        }
                    } else {
                        enc.encodeSymbol(c.gpsMulti, 0);
                        c.icGps.compress(enc, 0, diff, 7);
                        noteExtreme(c, diff);
                    }
                }
                c.lastGps[last] = gps;
                return;
            }
            // Does it continue one of the other sequences?
            bool switched = false;
            for (uint32_t i = 1; i < 4; ++i) {
                int32_t other;
                if (fitsAgainst(gps, c.lastGps[(last + i) & 3], other)) {
                    enc.encodeSymbol(c.lastGpsDiff[last] == 0 ? c.gps0Diff : c.gpsMulti,
                                     c.lastGpsDiff[last] == 0 ? i + 1 : kGpsMultiCodeFull + i);
                    last = (last + i) & 3;
                    switched = true;
                    break;
                }
            }
            if (switched) continue;
            enc.encodeSymbol(c.lastGpsDiff[last] == 0 ? c.gps0Diff : c.gpsMulti, c.lastGpsDiff[last] == 0 ? 1 : kGpsMultiCodeFull);
            c.icGps.compress(enc, int32_t(uint32_t(c.lastGps[last] >> 32)), int32_t(uint32_t(gps >> 32)), 8);
            enc.writeInt(uint32_t(gps));
            c.gpsNext = (c.gpsNext + 1) & 3;
            c.gpsLast = c.gpsNext;
            c.lastGpsDiff[c.gpsLast] = 0;
            c.multiExtreme[c.gpsLast] = 0;
            c.lastGps[c.gpsLast] = gps;
            return;
        }
    }
    static void noteExtreme(Point14Context& c, int32_t diff) {
        if (++c.multiExtreme[c.gpsLast] > 3) {
            c.lastGpsDiff[c.gpsLast] = diff;
            c.multiExtreme[c.gpsLast] = 0;
        }
    }

    Point14Contexts m_ctx;
    uint32_t m_current = 0;
};

// ---- RGB14 / RGBNIR14 ------------------------------------------------------------------------

struct RgbModels {
    SymbolModel used{128};
    std::vector<SymbolModel> diff = std::vector<SymbolModel>(6, SymbolModel(256));
    void reset() {
        used.reset();
        for (auto& m : diff) m.reset();
    }
};
struct NirModels {
    SymbolModel used{4};
    SymbolModel diff0{256}, diff1{256};
    void reset() {
        used.reset();
        diff0.reset();
        diff1.reset();
    }
};

struct ColorContext {
    bool unused = true;
    uint16_t last[4] = {};  // R, G, B, NIR
    RgbModels rgb;
    NirModels nir;
    void start(const uint16_t* seed) {
        rgb.reset();
        nir.reset();
        std::copy(seed, seed + 4, last);
        unused = false;
    }
};

// RGB as LASzip codes it: which of the six bytes changed (bit 6: the colour is not grey), then the
// low and high bytes of red, and green/blue predicted from red's change.
void decodeRgb(ArithmeticDecoder& dec, RgbModels& m, const uint16_t* last, uint16_t* out) {
    const uint32_t sym = dec.decodeSymbol(m.used);
    uint32_t r = (sym & 1) ? uint8_t(dec.decodeSymbol(m.diff[0]) + (last[0] & 255)) : (last[0] & 255);
    r |= (sym & 2) ? uint32_t(uint8_t(dec.decodeSymbol(m.diff[1]) + (last[0] >> 8))) << 8 : (last[0] & 0xFF00);
    out[0] = uint16_t(r);
    if (sym & (1 << 6)) {
        int diff = int(r & 255) - int(last[0] & 255);
        uint32_t g = (sym & 4) ? uint8_t(dec.decodeSymbol(m.diff[2]) + clampU8(diff + (last[1] & 255))) : (last[1] & 255);
        uint32_t b;
        if (sym & 16) {
            diff = (diff + int(g & 255) - int(last[1] & 255)) / 2;
            b = uint8_t(dec.decodeSymbol(m.diff[4]) + clampU8(diff + (last[2] & 255)));
        } else {
            b = last[2] & 255;
        }
        diff = int(r >> 8) - int(last[0] >> 8);
        g |= (sym & 8) ? uint32_t(uint8_t(dec.decodeSymbol(m.diff[3]) + clampU8(diff + (last[1] >> 8)))) << 8 : (last[1] & 0xFF00);
        if (sym & 32) {
            diff = (diff + int(g >> 8) - int(last[1] >> 8)) / 2;
            b |= uint32_t(uint8_t(dec.decodeSymbol(m.diff[5]) + clampU8(diff + (last[2] >> 8)))) << 8;
        } else {
            b |= last[2] & 0xFF00;
        }
        out[1] = uint16_t(g);
        out[2] = uint16_t(b);
    } else {
        out[1] = out[2] = out[0];
    }
}

/// Returns whether anything changed (LASzip's changed_RGB).
bool encodeRgb(ArithmeticEncoder& enc, RgbModels& m, const uint16_t* last, const uint16_t* cur) {
    uint32_t sym = 0;
    if ((last[0] & 0x00FF) != (cur[0] & 0x00FF)) sym |= 1;
    if ((last[0] & 0xFF00) != (cur[0] & 0xFF00)) sym |= 2;
    if ((last[1] & 0x00FF) != (cur[1] & 0x00FF)) sym |= 4;
    if ((last[1] & 0xFF00) != (cur[1] & 0xFF00)) sym |= 8;
    if ((last[2] & 0x00FF) != (cur[2] & 0x00FF)) sym |= 16;
    if ((last[2] & 0xFF00) != (cur[2] & 0xFF00)) sym |= 32;
    if (cur[0] != cur[1] || cur[0] != cur[2]) sym |= 64;
    enc.encodeSymbol(m.used, sym);
    int diffL = 0, diffH = 0;
    if (sym & 1) {
        diffL = int(cur[0] & 255) - int(last[0] & 255);
        enc.encodeSymbol(m.diff[0], uint8_t(diffL));
    }
    if (sym & 2) {
        diffH = int(cur[0] >> 8) - int(last[0] >> 8);
        enc.encodeSymbol(m.diff[1], uint8_t(diffH));
    }
    if (sym & 64) {
        if (sym & 4) enc.encodeSymbol(m.diff[2], uint8_t(int(cur[1] & 255) - clampU8(diffL + (last[1] & 255))));
        if (sym & 16) {
            diffL = (diffL + int(cur[1] & 255) - int(last[1] & 255)) / 2;
            enc.encodeSymbol(m.diff[4], uint8_t(int(cur[2] & 255) - clampU8(diffL + (last[2] & 255))));
        }
        if (sym & 8) enc.encodeSymbol(m.diff[3], uint8_t(int(cur[1] >> 8) - clampU8(diffH + (last[1] >> 8))));
        if (sym & 32) {
            diffH = (diffH + int(cur[1] >> 8) - int(last[1] >> 8)) / 2;
            enc.encodeSymbol(m.diff[5], uint8_t(int(cur[2] >> 8) - clampU8(diffH + (last[2] >> 8))));
        }
    }
    return sym != 0;
}

/// Contexts of the items that follow POINT14: they switch with its scanner channel.
///
/// LASzip quirk, kept because it is part of the bit stream: when the channel switches to one that
/// already has a last item, the *previous* channel's last item stays the prediction (and is the one
/// updated); only a channel seen first in the chunk gets its own (a copy). The encoder does the same,
/// so files stay compatible with LASzip and laz-perf.
template <class Ctx>
class FollowerContexts {
public:
    Ctx& get(uint32_t c) { return *m_ctx[c]; }
    void markAllUnused() {
        for (auto& c : m_ctx)
            if (c) c->unused = true;
    }
    template <class Start>
    void startChunk(uint32_t context, Start&& start) {
        markAllUnused();
        m_current = context;
        ensure(context);
        start(*m_ctx[context], nullptr);
    }
    /// Switches to `context`; returns the context whose models to use and sets `last` to the
    /// prediction item (see the quirk above).
    template <class Start>
    Ctx& follow(uint32_t context, Ctx*& lastOwner, Start&& start) {
        lastOwner = m_ctx[m_current].get();
        if (m_current != context) {
            m_current = context;
            ensure(context);
            if (m_ctx[context]->unused) {
                start(*m_ctx[context], lastOwner);
                lastOwner = m_ctx[context].get();
            }
        }
        return *m_ctx[m_current];
    }

private:
    void ensure(uint32_t c) {
        if (!m_ctx[c]) m_ctx[c] = std::make_unique<Ctx>();
    }
    std::array<std::unique_ptr<Ctx>, 4> m_ctx;
    uint32_t m_current = 0;
};

class ColorReader final : public ItemReader {
public:
    explicit ColorReader(bool nir) : m_nir(nir) {
        addLayer(kLayerRgb, "RGB");
        if (nir) addLayer(kLayerNir, "NIR");
    }
    void init(const uint8_t* raw, uint32_t& context) override {
        uint16_t seed[4] = {ld16(raw), ld16(raw + 2), ld16(raw + 4), uint16_t(m_nir ? ld16(raw + 6) : 0)};
        m_ctx.startChunk(context, [&](ColorContext& c, ColorContext*) { c.start(seed); });
    }
    void read(uint8_t* out, uint32_t& context) override {
        ColorContext* owner = nullptr;
        ColorContext& c = m_ctx.follow(context, owner, [](ColorContext& fresh, ColorContext* from) { fresh.start(from->last); });
        uint16_t* last = owner->last;
        uint16_t v[4];
        if (m_layers[0].active) {
            decodeRgb(m_layers[0].dec, c.rgb, last, v);
            std::copy(v, v + 3, last);
        } else {
            std::copy(last, last + 3, v);
        }
        if (m_nir) {
            if (m_layers[1].active) {
                ArithmeticDecoder& dec = m_layers[1].dec;
                const uint32_t sym = dec.decodeSymbol(c.nir.used);
                uint32_t nir = (sym & 1) ? uint8_t(dec.decodeSymbol(c.nir.diff0) + (last[3] & 255)) : (last[3] & 255);
                nir |= (sym & 2) ? uint32_t(uint8_t(dec.decodeSymbol(c.nir.diff1) + (last[3] >> 8))) << 8 : (last[3] & 0xFF00);
                last[3] = uint16_t(nir);
            }
            v[3] = last[3];
        }
        for (int i = 0; i < (m_nir ? 4 : 3); ++i) st16(out + 2 * i, v[i]);
    }

private:
    bool m_nir;
    FollowerContexts<ColorContext> m_ctx;
};

class ColorWriter final : public ItemWriter {
public:
    explicit ColorWriter(bool nir) : m_nir(nir) { m_layers.resize(nir ? 2 : 1); }
    void init(const uint8_t* raw, uint32_t& context) override {
        for (auto& l : m_layers) {
            l.enc.restart();
            l.changed = false;
        }
        uint16_t seed[4] = {ld16(raw), ld16(raw + 2), ld16(raw + 4), uint16_t(m_nir ? ld16(raw + 6) : 0)};
        m_ctx.startChunk(context, [&](ColorContext& c, ColorContext*) { c.start(seed); });
    }
    void write(const uint8_t* item, uint32_t& context) override {
        ColorContext* owner = nullptr;
        ColorContext& c = m_ctx.follow(context, owner, [](ColorContext& fresh, ColorContext* from) { fresh.start(from->last); });
        uint16_t* last = owner->last;
        const uint16_t cur[4] = {ld16(item), ld16(item + 2), ld16(item + 4), uint16_t(m_nir ? ld16(item + 6) : 0)};
        if (encodeRgb(m_layers[0].enc, c.rgb, last, cur)) m_layers[0].changed = true;
        if (m_nir) {
            ArithmeticEncoder& enc = m_layers[1].enc;
            uint32_t sym = ((last[3] & 0x00FF) != (cur[3] & 0x00FF) ? 1u : 0u) | ((last[3] & 0xFF00) != (cur[3] & 0xFF00) ? 2u : 0u);
            enc.encodeSymbol(c.nir.used, sym);
            if (sym & 1) enc.encodeSymbol(c.nir.diff0, uint8_t(int(cur[3] & 255) - int(last[3] & 255)));
            if (sym & 2) enc.encodeSymbol(c.nir.diff1, uint8_t(int(cur[3] >> 8) - int(last[3] >> 8)));
            if (sym) m_layers[1].changed = true;
        }
        std::copy(cur, cur + 4, last);
    }

private:
    bool m_nir;
    FollowerContexts<ColorContext> m_ctx;
};

// ---- BYTE14 ----------------------------------------------------------------------------------

struct BytesContext {
    bool unused = true;
    std::vector<uint8_t> last;
    std::vector<SymbolModel> models;  // one per byte
    void start(const uint8_t* seed, uint32_t count) {
        if (models.empty()) models.assign(count, SymbolModel(256));
        for (auto& m : models) m.reset();
        last.assign(seed, seed + count);
        unused = false;
    }
};

class BytesReader final : public ItemReader {
public:
    explicit BytesReader(uint32_t count) : m_count(count) {
        for (uint32_t i = 0; i < count; ++i) addLayer(kLayerExtraBytes, "extra bytes");
    }
    void init(const uint8_t* raw, uint32_t& context) override {
        m_ctx.startChunk(context, [&](BytesContext& c, BytesContext*) { c.start(raw, m_count); });
    }
    void read(uint8_t* out, uint32_t& context) override {
        BytesContext* owner = nullptr;
        BytesContext& c = m_ctx.follow(context, owner, [&](BytesContext& fresh, BytesContext* from) { fresh.start(from->last.data(), m_count); });
        uint8_t* last = owner->last.data();
        for (uint32_t i = 0; i < m_count; ++i) {
            if (m_layers[i].active) last[i] = uint8_t(last[i] + m_layers[i].dec.decodeSymbol(c.models[i]));
            out[i] = last[i];
        }
    }

private:
    uint32_t m_count;
    FollowerContexts<BytesContext> m_ctx;
};

class BytesWriter final : public ItemWriter {
public:
    explicit BytesWriter(uint32_t count) : m_count(count) { m_layers.resize(count); }
    void init(const uint8_t* raw, uint32_t& context) override {
        for (auto& l : m_layers) {
            l.enc.restart();
            l.changed = false;
        }
        m_ctx.startChunk(context, [&](BytesContext& c, BytesContext*) { c.start(raw, m_count); });
    }
    void write(const uint8_t* item, uint32_t& context) override {
        BytesContext* owner = nullptr;
        BytesContext& c = m_ctx.follow(context, owner, [&](BytesContext& fresh, BytesContext* from) { fresh.start(from->last.data(), m_count); });
        uint8_t* last = owner->last.data();
        for (uint32_t i = 0; i < m_count; ++i) {
            const uint8_t d = uint8_t(item[i] - last[i]);
            m_layers[i].enc.encodeSymbol(c.models[i], d);
            if (d) {
                m_layers[i].changed = true;
                last[i] = item[i];
            }
        }
    }

private:
    uint32_t m_count;
    FollowerContexts<BytesContext> m_ctx;
};

// ---- WAVEPACKET14 ----------------------------------------------------------------------------

/// The 29-byte wave packet: descriptor index, then offset (u64), size (u32), return point and the
/// x/y/z step (f32 each, predicted by their bit patterns as integers).
struct WaveContext {
    bool unused = true;
    uint8_t last[29] = {};
    SymbolModel packetIndex{256};
    std::vector<SymbolModel> offsetDiff = std::vector<SymbolModel>(4, SymbolModel(4));
    IntegerCompressor icOffsetDiff{32}, icPacketSize{32}, icReturnPoint{32}, icXyz{32, 3};
    int32_t lastDiff32 = 0;
    uint32_t symLastOffsetDiff = 0;
    void start(const uint8_t* seed) {
        packetIndex.reset();
        for (auto& m : offsetDiff) m.reset();
        icOffsetDiff.reset();
        icPacketSize.reset();
        icReturnPoint.reset();
        icXyz.reset();
        lastDiff32 = 0;
        symLastOffsetDiff = 0;
        std::memcpy(last, seed, 29);
        unused = false;
    }
};

class WaveReader final : public ItemReader {
public:
    WaveReader() { addLayer(kLayerWavepacket, "wave packet"); }
    void init(const uint8_t* raw, uint32_t& context) override {
        m_ctx.startChunk(context, [&](WaveContext& c, WaveContext*) { c.start(raw); });
    }
    void read(uint8_t* out, uint32_t& context) override {
        WaveContext* owner = nullptr;
        WaveContext& c = m_ctx.follow(context, owner, [&](WaveContext& fresh, WaveContext* from) { fresh.start(from->last); });
        uint8_t* last = owner->last;
        if (m_layers[0].active) {
            ArithmeticDecoder& dec = m_layers[0].dec;
            uint8_t v[29];
            v[0] = uint8_t(dec.decodeSymbol(c.packetIndex));
            const uint64_t lastOffset = ld64(last + 1);
            const uint32_t lastSize = ld32(last + 9);
            c.symLastOffsetDiff = dec.decodeSymbol(c.offsetDiff[c.symLastOffsetDiff]);
            uint64_t offset;
            switch (c.symLastOffsetDiff) {
                case 0: offset = lastOffset; break;
                case 1: offset = lastOffset + lastSize; break;
                case 2:
                    c.lastDiff32 = c.icOffsetDiff.decompress(dec, c.lastDiff32);
                    offset = lastOffset + uint64_t(int64_t(c.lastDiff32));
                    break;
                default: offset = dec.readInt64();
            }
            st64(v + 1, offset);
            st32(v + 9, uint32_t(c.icPacketSize.decompress(dec, int32_t(lastSize))));
            st32(v + 13, uint32_t(c.icReturnPoint.decompress(dec, int32_t(ld32(last + 13)))));
            for (uint32_t k = 0; k < 3; ++k) st32(v + 17 + 4 * k, uint32_t(c.icXyz.decompress(dec, int32_t(ld32(last + 17 + 4 * k)), k)));
            std::memcpy(last, v, 29);
        }
        std::memcpy(out, last, 29);
    }

private:
    FollowerContexts<WaveContext> m_ctx;
};

class WaveWriter final : public ItemWriter {
public:
    WaveWriter() { m_layers.resize(1); }
    void init(const uint8_t* raw, uint32_t& context) override {
        m_layers[0].enc.restart();
        m_layers[0].changed = false;
        m_ctx.startChunk(context, [&](WaveContext& c, WaveContext*) { c.start(raw); });
    }
    void write(const uint8_t* item, uint32_t& context) override {
        WaveContext* owner = nullptr;
        WaveContext& c = m_ctx.follow(context, owner, [&](WaveContext& fresh, WaveContext* from) { fresh.start(from->last); });
        uint8_t* last = owner->last;
        if (std::memcmp(item, last, 29) != 0) m_layers[0].changed = true;
        ArithmeticEncoder& enc = m_layers[0].enc;
        enc.encodeSymbol(c.packetIndex, item[0]);
        const uint64_t offset = ld64(item + 1), lastOffset = ld64(last + 1);
        const uint32_t lastSize = ld32(last + 9);
        const int64_t diff64 = int64_t(offset - lastOffset);
        const int32_t diff32 = int32_t(diff64);
        uint32_t sym;
        if (!fitsI32(diff64))
            sym = 3;
        else if (diff32 == 0)
            sym = 0;
        else if (diff32 == int32_t(lastSize))
            sym = 1;
        else
            sym = 2;
        enc.encodeSymbol(c.offsetDiff[c.symLastOffsetDiff], sym);
        c.symLastOffsetDiff = sym;
        if (sym == 2) {
            c.icOffsetDiff.compress(enc, c.lastDiff32, diff32);
            c.lastDiff32 = diff32;
        } else if (sym == 3) {
            enc.writeInt64(offset);
        }
        c.icPacketSize.compress(enc, int32_t(lastSize), int32_t(ld32(item + 9)));
        c.icReturnPoint.compress(enc, int32_t(ld32(last + 13)), int32_t(ld32(item + 13)));
        for (uint32_t k = 0; k < 3; ++k) c.icXyz.compress(enc, int32_t(ld32(last + 17 + 4 * k)), int32_t(ld32(item + 17 + 4 * k)), k);
        std::memcpy(last, item, 29);
    }

private:
    FollowerContexts<WaveContext> m_ctx;
};

// ---- chunk level -----------------------------------------------------------------------------

struct ItemSlot {
    uint32_t offset;  // inside the record
    uint32_t size;
};

std::vector<ItemSlot> itemSlots(const LaszipVlr& vlr) {
    std::vector<ItemSlot> slots;
    uint32_t at = 0;
    for (const auto& it : vlr.items) {
        slots.push_back({at, it.size});
        at += it.size;
    }
    return slots;
}

void checkItems(const LaszipVlr& vlr, const std::string& path) {
    if (vlr.items.empty() || vlr.items[0].type != uint16_t(ItemType::Point14))
        throw UnsupportedError(path, "compressor 3 needs POINT14 as the first item");
    for (const auto& it : vlr.items) {
        const auto t = ItemType(it.type);
        const bool known = (t == ItemType::Point14 && it.size == 30) || (t == ItemType::Rgb14 && it.size == 6) ||
                           (t == ItemType::RgbNir14 && it.size == 8) || (t == ItemType::Wavepacket14 && it.size == 29) ||
                           (t == ItemType::Byte14 && it.size > 0);
        if (!known) throw UnsupportedError(path, "compressor 3 cannot code item " + itemTypeName(it.type) + " of " + std::to_string(it.size) + " bytes");
        if (it.version != 3)
            throw UnsupportedError(path, "item " + itemTypeName(it.type) + " version " + std::to_string(it.version) +
                                             " is not supported by compressor 3 (version 3 is; version 4 is LASzip 3.5's)");
    }
}

class LayeredDecoderImpl final : public LayeredChunkDecoder {
public:
    LayeredDecoderImpl(const LaszipVlr& vlr, uint32_t layers) : m_slots(itemSlots(vlr)), m_recordLength(vlr.recordLength()), m_mask(layers) {
        for (const auto& it : vlr.items) {
            switch (ItemType(it.type)) {
                case ItemType::Point14: m_items.push_back(std::make_unique<Point14Reader>()); break;
                case ItemType::Rgb14: m_items.push_back(std::make_unique<ColorReader>(false)); break;
                case ItemType::RgbNir14: m_items.push_back(std::make_unique<ColorReader>(true)); break;
                case ItemType::Wavepacket14: m_items.push_back(std::make_unique<WaveReader>()); break;
                default: m_items.push_back(std::make_unique<BytesReader>(it.size)); break;
            }
        }
    }

    void setLayers(uint32_t layers) override { m_mask = layers; }
    const LayerByteStats& stats() const override { return m_stats; }
    void resetStats() override { m_stats = {}; }

    void decodeChunk(const uint8_t* data, std::size_t size, uint64_t pointCount, uint8_t* out) override {
        if (pointCount == 0) return;
        if (size < m_recordLength)
            throw ChunkDataError(size, "chunk of " + std::to_string(size) + " bytes is shorter than its first point (" + std::to_string(m_recordLength) + " bytes)");
        std::memcpy(out, data, m_recordLength);
        // A one-point chunk is its raw point; what follows (count, empty layers) carries nothing.
        if (pointCount == 1) return;
        uint64_t pos = m_recordLength;
        auto need = [&](uint64_t bytes, const char* what) {
            if (pos + bytes > size)
                throw ChunkDataError(size, std::string("chunk ends inside ") + what + " (" + std::to_string(size) + " bytes)");
        };
        need(4, "its point count");
        const uint32_t count = ld32(data + pos);
        if (count != pointCount)
            throw ChunkDataError(pos, "chunk says it holds " + std::to_string(count) + " points, the chunk table " + std::to_string(pointCount));
        pos += 4;
        for (auto& item : m_items)
            for (auto& l : item->layers()) {
                need(4, "its layer sizes");
                l.size = ld32(data + pos);
                pos += 4;
            }
        for (auto& item : m_items)
            for (auto& l : item->layers()) {
                if (pos + l.size > size)
                    throw ChunkDataError(pos, std::string("layer '") + l.name + "' of " + std::to_string(l.size) + " bytes runs past the chunk's end (" +
                                                  std::to_string(size - pos) + " bytes left)");
                l.offset = pos;
                const bool requested = l.bit == 0 || (m_mask & l.bit);
                l.active = requested && l.size > 0;
                if (l.active) {
                    l.dec.start(data + pos, l.size);
                    m_stats.decoded += l.size;
                } else if (!requested) {
                    m_stats.skipped += l.size;
                }
                pos += l.size;
            }
        // The XY layer holds every point's return numbers and channel: without it there is nothing.
        if (!m_items[0]->layers()[0].active) throw ChunkDataError(m_recordLength + 4, "the XY layer of a chunk of several points is empty");

        uint32_t context = 0;
        for (size_t k = 0; k < m_items.size(); ++k) m_items[k]->init(data + m_slots[k].offset, context);
        uint8_t* rec = out + m_recordLength;
        for (uint64_t i = 1; i < pointCount; ++i, rec += m_recordLength) {
            // LASzip hands the items after POINT14 a context that is 0 unless POINT14 switched the
            // scanner channel at this very point (a per-point variable in LASreadPoint). Files from
            // multi-channel scanners depend on it, so it is reproduced here and in the encoder.
            context = 0;
            for (size_t k = 0; k < m_items.size(); ++k) m_items[k]->read(rec + m_slots[k].offset, context);
        }

        for (auto& item : m_items)
            for (auto& l : item->layers())
                if (l.active && l.dec.overran())
                    throw ChunkDataError(l.offset + l.size, std::string("layer '") + l.name + "' is truncated or corrupt (its decoder needed more than its " +
                                                                std::to_string(l.size) + " bytes)");
    }

private:
    std::vector<std::unique_ptr<ItemReader>> m_items;
    std::vector<ItemSlot> m_slots;
    uint32_t m_recordLength;
    uint32_t m_mask;
    LayerByteStats m_stats;
};

class LayeredEncoderImpl final : public ChunkEncoder {
public:
    explicit LayeredEncoderImpl(const LaszipVlr& vlr) : m_slots(itemSlots(vlr)), m_recordLength(vlr.recordLength()) {
        for (const auto& it : vlr.items) {
            switch (ItemType(it.type)) {
                case ItemType::Point14: m_items.push_back(std::make_unique<Point14Writer>()); break;
                case ItemType::Rgb14: m_items.push_back(std::make_unique<ColorWriter>(false)); break;
                case ItemType::RgbNir14: m_items.push_back(std::make_unique<ColorWriter>(true)); break;
                case ItemType::Wavepacket14: m_items.push_back(std::make_unique<WaveWriter>()); break;
                default: m_items.push_back(std::make_unique<BytesWriter>(it.size)); break;
            }
        }
    }

    void encodeChunk(const uint8_t* records, uint64_t pointCount, std::vector<uint8_t>& out) override {
        if (pointCount == 0) return;
        if (pointCount > 0xFFFFFFFFull) throw std::length_error("compressor 3 chunks hold at most 2^32-1 points");
        out.insert(out.end(), records, records + m_recordLength);
        uint32_t context = 0;
        for (size_t k = 0; k < m_items.size(); ++k) m_items[k]->init(records + m_slots[k].offset, context);
        const uint8_t* rec = records + m_recordLength;
        for (uint64_t i = 1; i < pointCount; ++i, rec += m_recordLength) {
            context = 0;  // as in the decoder: non-zero only when POINT14 switches channel here
            for (size_t k = 0; k < m_items.size(); ++k) m_items[k]->write(rec + m_slots[k].offset, context);
        }

        // Point count, then every layer's size (0 for a layer whose values never changed: the
        // decoder then repeats the first point's), then the layers.
        put32(out, uint32_t(pointCount));
        for (auto& item : m_items)
            for (auto& l : item->layers()) {
                l.enc.done();
                put32(out, l.changed ? uint32_t(l.enc.bytes().size()) : 0u);
            }
        for (auto& item : m_items)
            for (auto& l : item->layers())
                if (l.changed) out.insert(out.end(), l.enc.bytes().begin(), l.enc.bytes().end());
    }

private:
    std::vector<std::unique_ptr<ItemWriter>> m_items;
    std::vector<ItemSlot> m_slots;
    uint32_t m_recordLength;
};

}  // namespace

std::unique_ptr<LayeredChunkDecoder> makeSelectiveLayeredDecoder(const LaszipVlr& vlr, const std::string& path, uint32_t layers) {
    checkItems(vlr, path);
    return std::make_unique<LayeredDecoderImpl>(vlr, layers);
}

std::unique_ptr<ChunkDecoder> makeLayeredChunkDecoder(const LaszipVlr& vlr, const std::string& path) {
    return makeSelectiveLayeredDecoder(vlr, path, kAllLayers);
}

std::unique_ptr<ChunkEncoder> makeLayeredChunkEncoder(const LaszipVlr& vlr, const std::string& path) {
    checkItems(vlr, path);
    return std::make_unique<LayeredEncoderImpl>(vlr);
}

}  // namespace fenestra::laz
