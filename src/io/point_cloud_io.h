#pragma once
// Point-cloud files. Formats are chosen by extension (case-insensitive):
//   .ply (ASCII, binary little/big endian), .xyz .txt .pts .csv (ASCII columns, detected),
//   .las (1.0–1.4 uncompressed, point formats 0–10), .laz (LASzip compressors 1–3, item versions
//   1–3; version 4 is refused), .pcd (ASCII, binary). PCD binary_compressed is refused with
//   UnsupportedError. docs/formats.md describes every rule.
// Coordinates keep full precision through PointCloud::origin (the global shift, see point_cloud.h):
// a file whose first point (LAS: bounding-box minimum) lies 10 km or more from 0 on some axis gets
// that point rounded to whole metres as origin; files in a local frame keep origin 0.
// Points with a NaN or infinite coordinate are dropped and counted in PointCloudFileInfo::droppedPoints
// (organised PCD files and some exports use NaN for "no return"); NaN in other attributes is kept.
//
// Errors: IoError (missing/unreadable/unwritable file), ParseError (malformed or truncated: the
// message names the file and the line or byte, e.g. "x.ply: byte 1048576: file ends inside vertex
// 43690 of 100000"; a damaged LAZ names the chunk and byte), UnsupportedError (LAZ item versions or
// compressors not implemented, compressed PCD, unknown extension).
// A failed read returns nothing and leaves no partial state anywhere.

#include "model/point_cloud.h"

#include <cstddef>
#include <string>
#include <vector>

namespace fenestra {

enum class PointCloudFormat { Ply, Xyz, Las, Pcd };

struct PointCloudFileInfo {
    std::string format;                   // e.g. "PLY binary_little_endian 1.0", "LAS 1.4 format 6"
    std::vector<std::string> properties;  // per-point properties found in the file, in file order
    std::size_t droppedPoints = 0;        // points skipped because a coordinate was NaN or infinite
};

/// Throws as described above.
PointCloud readPointCloud(const std::string& path, PointCloudFileInfo* info = nullptr);

/// Writes by extension, in world coordinates (origin added back). Atomic. Throws IoError or
/// UnsupportedError (any other extension).
///  .ply: binary little endian with every attribute: x y z (double when origin != 0, else float),
///        nx ny nz float, red green blue uchar, intensity float, one float property per scalar field.
///  .xyz/.txt: ASCII, a "//x y z ..." header line naming the columns, then one point per line
///        (x y z [nx ny nz] [r g b] [intensity] [scalars…]); readPointCloud reads it back exactly.
///  .laz: LAZ 1.2, point format 0–3 (colours, gps_time), millimetre coordinates; normals and other
///        scalars as float extra bytes (laz/laz_point_cloud.h). InvalidArgumentError beyond 2000 km.
void writePointCloud(const std::string& path, const PointCloud& cloud);

}  // namespace fenestra
