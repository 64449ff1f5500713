#pragma once
// Compressor 3 ("layered chunked", item version 3): how LASzip 3.x stores the LAS 1.4 point formats
// 6–10. A chunk is the first point raw, then its point count, then the byte size of every layer,
// then the layers. Each layer is its own arithmetic-coded stream, so a reader can skip the layers it
// does not need (e.g. a COPC query that only needs positions and colours never decodes GPS times,
// classifications or flags): the skipped fields keep the value of the chunk's first point.
//
// Layers, in file order:
//   POINT14:      XY + returns + scanner channel (always decoded), Z, classification, flags,
//                 intensity, scan angle, user data, point source ID, GPS time
//   RGB14:        RGB            RGBNIR14: RGB, NIR
//   WAVEPACKET14: wave packet    BYTE14:   one layer per extra byte
// Predictions are kept per scanner channel (4 contexts): a point is predicted from the last point of
// the same channel, which is what keeps multi-channel scanners (e.g. Riegl VQ-1560) compressible.
//
// The factory makeLayeredChunkDecoder / makeLayeredChunkEncoder (laz_format.h) returns these codecs;
// this header adds the layer-selective decoder. Encoding covers POINT14, RGB14, RGBNIR14, BYTE14
// and WAVEPACKET14 (formats 6–10).
//
// Errors: decodeChunk throws ChunkDataError (offset inside the chunk) for a chunk whose point count,
// layer sizes or layer streams are inconsistent; the factories throw UnsupportedError naming `path`
// for item lists that are not compressor 3 / item version 3.

#include "io/laz/laz_format.h"

#include <cstdint>
#include <memory>
#include <string>

namespace fenestra::laz {

/// Layers a reader can ask for (bit mask). The XY layer is always decoded: every other layer's
/// contexts depend on the return numbers and scanner channel stored in it.
enum LayerBits : uint32_t {
    kLayerZ = 1u << 0,
    kLayerClassification = 1u << 1,
    kLayerFlags = 1u << 2,  // classification flags, scan direction, edge of flight line
    kLayerIntensity = 1u << 3,
    kLayerScanAngle = 1u << 4,
    kLayerUserData = 1u << 5,
    kLayerPointSource = 1u << 6,
    kLayerGpsTime = 1u << 7,
    kLayerRgb = 1u << 8,
    kLayerNir = 1u << 9,
    kLayerWavepacket = 1u << 10,
    kLayerExtraBytes = 1u << 11,
    kAllLayers = (1u << 12) - 1,
};

/// Bytes of layer data a decoder went through since construction (or resetStats()).
struct LayerByteStats {
    uint64_t decoded = 0;  // layer bytes handed to an arithmetic decoder
    uint64_t skipped = 0;  // layer bytes of layers not requested (never looked at)
};

/// A compressor-3 chunk decoder whose set of decoded layers can be chosen.
class LayeredChunkDecoder : public ChunkDecoder {
public:
    /// Decode only the layers in `layers` (LayerBits); fields of the other layers keep the value of
    /// the chunk's first point in every record.
    virtual void setLayers(uint32_t layers) = 0;
    virtual const LayerByteStats& stats() const = 0;
    virtual void resetStats() = 0;
};

/// Like makeLayeredChunkDecoder, with a layer selection. Throws UnsupportedError naming `path`.
std::unique_ptr<LayeredChunkDecoder> makeSelectiveLayeredDecoder(const LaszipVlr& vlr, const std::string& path,
                                                                  uint32_t layers = kAllLayers);

}  // namespace fenestra::laz
