#pragma once
// COPC 1.0 writer: point records of format 6, 7 or 8 into an octree whose nodes are compressor-3
// chunks, with the `copc` info VLR first, the LASzip VLR, the chunk table and one hierarchy page
// (EVLR `copc` / 1000). Readers (ours, PDAL, laz-perf, QGIS) can then answer box queries reading only
// the nodes they need.
//
// The octree: the root cube is the points' bounding box made cubic. A node keeps an evenly spread
// subsample of its points (every k-th, at most `samplePerNode`) and passes the rest to its eight
// children, until a node has at most `leafCapacity` points or `maxDepth` is reached; so every point
// lies in its node's cube and coarse levels are thinned copies of the whole cloud (what a viewer
// shows first).
//
// Memory: the records, one index per point and one chunk at a time. The file is written beside the
// target and renamed into place. Errors: IoError (cannot write), InvalidArgumentError (format not 6–8,
// record length too short, records not a whole number).

#include "io/laz/laz_format.h"

#include <cstdint>
#include <string>

namespace fenestra::laz {

struct CopcWriteOptions {
    uint32_t leafCapacity = 10000;   // a node with at most this many points is a leaf
    uint32_t samplePerNode = 4000;   // points an inner node keeps
    int maxDepth = 12;
};

struct CopcWriteResult {
    uint64_t nodes = 0;
    int depth = 0;
    uint64_t bytes = 0;
};

/// Writes `count` records (header.recordLength bytes each) of point format header.pdrf (6–8) with
/// the header's scale and offset. Bounds, counts and GPS range are computed from the records.
CopcWriteResult writeCopc(const std::string& path, const LasHeader& header, const uint8_t* records, uint64_t count,
                          const CopcWriteOptions& options = {});

}  // namespace fenestra::laz
