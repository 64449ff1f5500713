#pragma once
// The bridge between LAZ files and Fenestra's PointCloud: writing a cloud as LAZ, and a streaming
// summary of a LAZ file (for `info`: counts, bounds, properties) that holds one chunk at a time.
// Reading a LAZ into a PointCloud goes through readPointCloud (las_io.cpp), like uncompressed LAS.

#include "io/laz/copc_writer.h"
#include "model/point_cloud.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::laz {

/// Writes `cloud` as LAZ (compressor 2): point format 0–3 by what the cloud has (colours → RGB,
/// a "gps_time" scalar → GPS time), millimetre coordinates, intensity, return_number,
/// number_of_returns and classification from the scalars of those names, normals and every other
/// scalar as float extra bytes (described by an extra-bytes VLR, so readers get them back by name).
/// Throws IoError, InvalidArgumentError (coordinates beyond ±2^31 mm of the offset).
void writeLazPointCloud(const std::string& path, const PointCloud& cloud);

/// Writes `cloud` as COPC (copc_writer.h: an octree of compressor-3 chunks that box queries read
/// node by node): point format 6 (7 with colours), millimetre coordinates, intensity,
/// return_number, number_of_returns, classification and gps_time from the scalars of those names.
/// Normals and other scalars are not kept (COPC readers expect no extra bytes). Throws as
/// writeLazPointCloud and writeCopc.
void writeCopcPointCloud(const std::string& path, const PointCloud& cloud, const CopcWriteOptions& options = {});

struct LazSummary {
    std::string format;             // e.g. "LAZ 1.2 format 3 (compressor 2, 50000-point chunks)"
    uint64_t headerPoints = 0;      // what the header says
    uint64_t readPoints = 0;        // what decoded
    std::string damage;             // empty when every point decoded
    bool any = false;               // bounds valid
    double min[3] = {0, 0, 0}, max[3] = {0, 0, 0};  // world coordinates of the decoded points
    std::vector<std::string> properties;
};

/// True when `path` starts like a LAS file whose point format byte carries the LAZ mark (bit 7 or
/// 6). Throws nothing (unreadable: false).
bool isLazFile(const std::string& path);

/// Streams through the file (memory: one chunk). Damage does not throw: it is reported in
/// `damage` and `readPoints`. Throws IoError/ParseError/UnsupportedError when the file cannot be
/// opened as LAZ at all (header, VLRs, unknown compressor).
LazSummary summarizeLaz(const std::string& path);

}  // namespace fenestra::laz
