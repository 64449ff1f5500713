#pragma once
// Helpers shared by the format readers and writers, and by the CLI to tell meshes from clouds.

#include <string>

namespace fenestra {

/// The extension of `path` in lower case without the dot ("ply", "las"); "city.json" for CityJSON
/// files named *.city.json. Empty when there is none.
std::string lowerExtension(const std::string& path);

enum class FileKind { PointCloud, Mesh, Unknown };

/// What a file holds, by extension; a .ply is a mesh when its header declares a non-empty face
/// element (this reads the header, so it throws IoError/ParseError like readPointCloud for .ply).
/// Unknown for extensions Fenestra does not read.
FileKind detectFileKind(const std::string& path);

}  // namespace fenestra
