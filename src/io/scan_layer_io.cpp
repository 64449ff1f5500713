#include "io/scan_layer_io.h"

#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/error.h"

#include <filesystem>
#include <memory>

namespace fenestra {

std::vector<std::string> resolveScanLayers(Document& doc) {
    std::vector<std::string> problems;
    std::vector<ScanLayerRef> stillPending;
    bool added = false;
    for (const ScanLayerRef& ref : doc.scans().pending()) {
        try {
            ScanLayer layer;
            layer.name = ref.name.empty() ? std::filesystem::path(ref.sourcePath).filename().string() : ref.name;
            layer.sourcePath = ref.sourcePath;
            if (ref.mesh)
                layer.mesh = std::make_shared<const Mesh>(readMeshLayerFile(ref.sourcePath));
            else
                layer.cloud = std::make_shared<const PointCloud>(readPointCloud(ref.sourcePath));
            applyScanLayerRef(layer, ref);
            layer.id = doc.scans().allocateId();
            doc.scans().add(std::move(layer));
            added = true;
        } catch (const Error& e) {
            problems.push_back(e.what());
            stillPending.push_back(ref);
        }
    }
    doc.scans().pending() = std::move(stillPending);
    if (added) doc.touch();
    return problems;
}

std::string cityBuildingSource(const std::string& tilePath, const std::string& buildingId) { return tilePath + "#" + buildingId; }

Mesh cityBuildingMesh(const CityModel& model, const std::string& id) { return mergeCoplanarFaces(cityObjectMesh(model, id)); }

namespace {

// "TILE#ID" split into the tile and the id when it names a building of a city model file that
// exists under that name (a real file whose name contains '#' is a file).
bool splitCitySource(const std::string& source, std::string& tile, std::string& id) {
    const auto hash = source.rfind('#');
    std::error_code ec;
    if (hash == std::string::npos || std::filesystem::exists(source, ec)) return false;
    tile = source.substr(0, hash);
    id = source.substr(hash + 1);
    return isCityModelFile(tile);
}

}  // namespace

CityModel singleBuildingModel(const std::string& id, const Mesh& coarse) {
    CityObject b;
    b.id = id;
    if (!coarse.faces.empty()) {
        CityGeometry g;
        g.type = "Solid";
        g.lod = "2";
        g.mesh = coarse;
        b.geometries.push_back(std::move(g));
    }
    CityModel model;
    model.objects.push_back(std::move(b));
    return model;
}

void writeDetailedModel(const std::string& path, const Mesh& detailed, const std::string& coarseSource, const Mesh& coarse) {
    if (!isCityModelOutput(path)) {
        writeMesh(path, detailed);
        return;
    }
    std::string tile, id;
    CityModel model;
    if (splitCitySource(coarseSource, tile, id)) {
        model = readCityModel(tile);
    } else {
        id = std::filesystem::path(path).stem().string();
        if (const auto dot = id.find('.'); dot != std::string::npos) id.resize(dot);  // X.city.json -> X
        model = singleBuildingModel(id, coarse);
    }
    setLod3Solid(model, id, detailed);
    writeCityModel(model, path);
}

Mesh readMeshLayerFile(const std::string& source) {
    std::string tile, id;
    if (!splitCitySource(source, tile, id)) return readMesh(source);
    const CityModel model = readCityModel(tile);
    try {
        return cityBuildingMesh(model, id);
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(tile + ": building " + id + ": " + e.what());
    }
}

}  // namespace fenestra
