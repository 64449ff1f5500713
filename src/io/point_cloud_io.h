#pragma once
// Point-cloud files. Formats are chosen by extension (case-insensitive):
//   .ply (ASCII, binary little/big endian), .xyz .txt .pts .csv (ASCII columns, detected),
//   .las (1.2–1.4 uncompressed), .pcd (ASCII, binary). .laz is refused with UnsupportedError.
// Coordinates keep full precision through PointCloud::origin (the global shift, see point_cloud.h).
//
// Errors: IoError (missing/unreadable/unwritable file), ParseError (malformed or truncated: the
// message names the line or byte), UnsupportedError (LAZ, compressed PCD, unknown extension).
// A failed read returns nothing and leaves no partial state anywhere.

#include "model/point_cloud.h"

#include <string>
#include <vector>

namespace fenestra {

enum class PointCloudFormat { Ply, Xyz, Las, Pcd };

struct PointCloudFileInfo {
    std::string format;                   // e.g. "PLY binary_little_endian 1.0", "LAS 1.4 format 6"
    std::vector<std::string> properties;  // per-point properties found in the file
};

/// Throws as described above.
PointCloud readPointCloud(const std::string& path, PointCloudFileInfo* info = nullptr);

/// Writes by extension: .ply (binary little endian, every attribute), .xyz (ASCII "x y z [r g b]"),
/// world coordinates (origin added back). Atomic. Throws IoError or UnsupportedError.
void writePointCloud(const std::string& path, const PointCloud& cloud);

}  // namespace fenestra
