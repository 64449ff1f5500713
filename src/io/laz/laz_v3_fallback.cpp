// Temporary: weak definitions of the compressor-3 factories so the tree links while
// laz_items_v3.cpp (compressor 3, another change) is not committed yet. The strong definitions
// there take precedence; this file is removed once they are in.

#include "io/laz/laz_format.h"

namespace fenestra::laz {

__attribute__((weak)) std::unique_ptr<ChunkDecoder> makeLayeredChunkDecoder(const LaszipVlr&, const std::string& path) {
    throw UnsupportedError(path, "LAZ compressor 3 (layered chunked, LAS 1.4 formats 6-10) is not built in");
}

__attribute__((weak)) std::unique_ptr<ChunkEncoder> makeLayeredChunkEncoder(const LaszipVlr&, const std::string& path) {
    throw UnsupportedError(path, "LAZ compressor 3 (layered chunked, LAS 1.4 formats 6-10) is not built in");
}

}  // namespace fenestra::laz
