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
/// Unknown for extensions Fenestra does not read, and for .offc templates (see isCodedMeshFile).
FileKind detectFileKind(const std::string& path);

/// True for a coded-planar-mesh template file (.offc, io/offc_io.h), by extension. Templates are
/// neither scans nor meshes to open as a layer, so detectFileKind keeps them out of FileKind.
bool isCodedMeshFile(const std::string& path);

}  // namespace fenestra
