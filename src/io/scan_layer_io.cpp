#include "io/scan_layer_io.h"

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
                layer.mesh = std::make_shared<const Mesh>(readMesh(ref.sourcePath));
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

}  // namespace fenestra
