#pragma once
// Internal: the per-format readers and writers behind point_cloud_io.h and mesh_io.h. Each throws
// as its public counterpart documents; `info` is always filled (format, properties).

#include "io/mesh_io.h"
#include "io/point_cloud_io.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fenestra::io_detail {

PointCloud readPlyPoints(const std::string& path, PointCloudFileInfo& info);
PointCloud readAsciiPoints(const std::string& path, PointCloudFileInfo& info);
PointCloud readLasPoints(const std::string& path, PointCloudFileInfo& info);
/// readLasPoints' conversion on its own: `d[0, size)` is the file from its first byte at least
/// through the VLRs (header, extra-bytes VLR); `records` holds `recordCount` already decoded point
/// records (e.g. a COPC query's), or is null to take the header's count from the offset to point
/// data (decoding LAZ first). Throws as readLasPoints.
PointCloud lasRecordsToCloud(const std::string& path, const char* d, std::size_t size, const std::uint8_t* records,
                             std::uint64_t recordCount, PointCloudFileInfo& info);
PointCloud readPcdPoints(const std::string& path, PointCloudFileInfo& info);

void writePlyPoints(const std::string& path, const PointCloud& cloud);
void writeXyzPoints(const std::string& path, const PointCloud& cloud);

/// True when the PLY file's header declares a non-empty face element (a mesh, not a cloud).
bool plyHasFaces(const std::string& path);

Mesh readPlyMesh(const std::string& path, MeshFileInfo& info);
Mesh readObjMesh(const std::string& path, MeshFileInfo& info);
Mesh readOffMesh(const std::string& path, MeshFileInfo& info);
/// Defined in citygml_io.cpp, which is built into the CityGML module only: host code reaches it
/// through cityGmlModule(path).readMesh (citygml_io.h).
Mesh readCityGmlMesh(const std::string& path, MeshFileInfo& info);
Mesh readCityJsonMesh(const std::string& path, MeshFileInfo& info);

void writePlyMesh(const std::string& path, const Mesh& mesh);
void writeObjMesh(const std::string& path, const Mesh& mesh);
void writeOffMesh(const std::string& path, const Mesh& mesh);

/// Joins the inner rings `holes` to the ring `outer` (indices into `points`, one planar polygon) by
/// zero-width bridges and returns the single "keyhole" loop. Holes are reoriented opposite to the
/// outline; a bridge never crosses an edge unless the input leaves no other choice.
std::vector<std::size_t> bridgeHoles(const std::vector<glm::dvec3>& points, const std::vector<std::size_t>& outer,
                                     std::vector<std::vector<std::size_t>> holes);

/// Moves a mesh read in world coordinates into the global-shift convention (origin chosen from the
/// bounding-box minimum by chooseOrigin, vertices made relative to it).
void applyMeshOrigin(Mesh& mesh);

}  // namespace fenestra::io_detail
