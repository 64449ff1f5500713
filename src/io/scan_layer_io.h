#pragma once
// Loads the scan layers a project file names (ScanLayerRef, model/scan_layer.h): the model reads
// projects without touching point-cloud files, and whoever can read them (the studio) calls this.

#include "model/city_model.h"
#include "model/document.h"

#include <string>
#include <vector>

namespace fenestra {

/// Reads every pending reference of `doc` into a scan layer with its saved point states. A file
/// that cannot be read stays pending (and is saved back as it was); its error message is returned.
/// Does not touch the undo stack: this is part of opening the project.
std::vector<std::string> resolveScanLayers(Document& doc);

/// The file a mesh layer holding one building of a city model names: "TILE#ID" (the studio's
/// City view makes such layers, app/city_tile.h).
std::string cityBuildingSource(const std::string& tilePath, const std::string& buildingId);

/// The coarse model of building `id` of `model`: it and its parts at their highest LoD
/// (cityObjectMesh), coplanar faces merged, faceLabels kept — what `enhance --mesh TILE --building
/// ID` sculpts. Throws InvalidArgumentError for an unknown id or a building without faces.
Mesh cityBuildingMesh(const CityModel& model, const std::string& id);

/// The mesh of a mesh layer's file: readMesh(source), or, when no file has that name and it reads
/// "TILE#ID" with TILE a city model file, cityBuildingMesh of building ID. Throws what those throw
/// (an unknown id as InvalidArgumentError naming the tile).
Mesh readMeshLayerFile(const std::string& source);

/// A city model of one Building `id` whose LoD2 Solid is `coarse` (none when it is empty): what a
/// detailed model made without a city model input is written into.
CityModel singleBuildingModel(const std::string& id, const Mesh& coarse);

/// Writes a sculpted model chosen by `path`'s extension: a mesh (.obj .ply .off, writeMesh) or a
/// city model (isCityModelOutput: .city.json .json .jsonl .gml .xml .glb) whose LoD3 solid is
/// `detailed` with its semantic faceLabels (setLod3Solid). For a city model, when `coarseSource` is
/// a building of a tile ("TILE#ID", the studio's City view) the whole tile is written with that
/// building's LoD3 set, so every id, attribute and the CRS of the tile are kept; otherwise the model
/// holds one Building named after the output's stem, with `coarse` as its LoD2 solid unless empty.
/// Throws what readCityModel/writeCityModel/writeMesh throw.
void writeDetailedModel(const std::string& path, const Mesh& detailed, const std::string& coarseSource = "", const Mesh& coarse = Mesh{});

}  // namespace fenestra
