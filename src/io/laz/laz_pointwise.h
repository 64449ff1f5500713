#pragma once
// Internal: the chunk codecs of compressor 1 (pointwise, item version 1, one "chunk" that holds the
// whole point data) and compressor 2 (pointwise chunked, item version 2 plus WAVEPACKET13 v1). In
// both, one arithmetic coder is shared by all items of a point and items are coded in VLR order;
// the first point of a chunk is stored raw.

#include "io/laz/laz_format.h"

#include <memory>
#include <string>

namespace fenestra::laz {

/// Throws UnsupportedError naming `path` for item lists these compressors do not define.
std::unique_ptr<ChunkDecoder> makePointwiseChunkDecoder(const LaszipVlr& vlr, const std::string& path);
/// Compressor 2 only (we never write compressor 1).
std::unique_ptr<ChunkEncoder> makePointwiseChunkEncoder(const LaszipVlr& vlr, const std::string& path);

}  // namespace fenestra::laz
