#include "app/scan_actions.h"

#include "model/commands/point_commands.h"
#include "model/error.h"
#include "io/file_format.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "algo/scan_tools.h"

#include <filesystem>
#include <memory>
#include <sstream>

namespace fenestra {

ScanLayerId targetCloudLayer(const Session& s, const ActionArgs& args) {
    const ScanLayers& scans = s.document().scans();
    if (args.has("layer")) {
        const auto id = static_cast<ScanLayerId>(args.integer("layer"));
        const ScanLayer& l = scans.get(id);
        if (!l.isCloud()) throw InvalidArgumentError("scan layer " + std::to_string(id) + " is a mesh, not a point cloud");
        return id;
    }
    for (auto it = scans.all().rbegin(); it != scans.all().rend(); ++it)
        if (it->isCloud()) return it->id;
    throw InvalidStateError("no point cloud is open (open-scan PATH)");
}

ScanLayerId openScanFile(Session& s, const std::string& path, bool asMesh) {
    ScanLayer layer;
    layer.name = std::filesystem::path(path).filename().string();
    layer.sourcePath = path;
    if (asMesh)
        layer.mesh = std::make_shared<const Mesh>(readMesh(path));
    else
        layer.cloud = std::make_shared<const PointCloud>(readPointCloud(path));
    if (layer.cloud && layer.cloud->empty()) throw ParseError(path, "", "the file holds no points");
    if (layer.mesh && layer.mesh->empty()) throw ParseError(path, "", "the file holds no faces");
    auto cmd = std::make_unique<AddScanLayer>(std::move(layer));
    AddScanLayer* raw = cmd.get();
    s.undoStack().push(std::move(cmd));
    return raw->id();
}

ScanLayerId openScanOrMesh(Session& s, const std::string& path) {
    switch (detectFileKind(path)) {
        case FileKind::PointCloud: return openScanFile(s, path, false);
        case FileKind::Mesh: return openScanFile(s, path, true);
        case FileKind::Unknown: break;
    }
    throw UnsupportedError(path, "not a point cloud or mesh format Fenestra reads");
}

bool isScanExtension(const std::string& extension) {
    std::string e = extension;
    if (!e.empty() && e[0] == '.') e = e.substr(1);
    for (const char* x : {"ply", "obj", "off", "gml", "xml", "json", "city.json", "xyz", "txt", "pts", "csv", "las", "laz", "pcd"})
        if (e == x) return true;
    return false;
}

namespace {

glm::dvec3 vec3Arg(const ActionArgs& a, const std::string& key) {
    const std::vector<double> v = a.numbers(key);
    if (v.size() != 3) throw InvalidArgumentError(key + " needs three numbers X,Y,Z");
    return {v[0], v[1], v[2]};
}

void pushStates(Session& s, ScanLayerId id, std::uint8_t where, PointStateChange change, const std::string& label) {
    s.undoStack().push(SetPointStates::forAll(id, where, change, label));
}

bool hasCloud(const Session& s) {
    for (const auto& l : s.document().scans().all())
        if (l.isCloud()) return true;
    return false;
}

}  // namespace

void registerScanActions(ActionRegistry& r) {
    r.add({"open-scan", "Open scan…", "open-scan PATH", "Reads a point cloud file as a new scan layer.", "",
           OpCategory::None, nullptr, [](Session& s, const ActionArgs& a) {
               openScanFile(s, a.filePath(a.word(0, "path")), false);
           }});
    r.add({"open-mesh", "Open mesh…", "open-mesh PATH", "Reads a mesh file (OBJ, OFF, PLY, CityGML, CityJSON) as a new scan layer.", "",
           OpCategory::None, nullptr, [](Session& s, const ActionArgs& a) {
               openScanFile(s, a.filePath(a.word(0, "path")), true);
           }});
    r.add({"scan-close", "Close scan layer", "scan-close [layer=ID]", "Removes a scan layer (undoable).", "",
           OpCategory::None, [](const Session& s) { return !s.document().scans().empty(); },
           [](Session& s, const ActionArgs& a) {
               const ScanLayers& scans = s.document().scans();
               if (scans.empty()) throw InvalidStateError("no scan layer is open");
               const ScanLayerId id = a.has("layer") ? static_cast<ScanLayerId>(a.integer("layer")) : scans.all().back().id;
               s.undoStack().push(std::make_unique<RemoveScanLayer>(id));
           }});
    r.add({"scan-select-all", "Select all points", "scan-select-all [layer=ID]", "Selects every visible point.", "",
           OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               const ScanLayerId id = targetCloudLayer(s, a);
               const ScanLayer& l = s.document().scans().get(id);
               std::vector<std::uint32_t> idx;
               for (std::size_t i = 0; i < l.pointCount(); ++i)
                   if (l.pointVisible(i)) idx.push_back(static_cast<std::uint32_t>(i));
               s.undoStack().push(std::make_unique<SetPointStates>(id, std::move(idx), PointStateChange{kPointSelected, 0}, "Select all points"));
           }});
    r.add({"scan-clear-selection", "Clear point selection", "scan-clear-selection [layer=ID]", "Deselects every point.", "",
           OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               pushStates(s, targetCloudLayer(s, a), kPointSelected, {0, kPointSelected}, "Clear point selection");
           }});
    r.add({"scan-hide-selected", "Hide selected points", "scan-hide-selected [layer=ID]", "Hides the selected points.", "",
           OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               pushStates(s, targetCloudLayer(s, a), kPointSelected, {kPointHidden, kPointSelected}, "Hide selected points");
           }});
    r.add({"scan-delete-selected", "Delete selected points", "scan-delete-selected [layer=ID]",
           "Deletes the selected points (undoable; dropped on export).", "", OpCategory::None, hasCloud,
           [](Session& s, const ActionArgs& a) {
               pushStates(s, targetCloudLayer(s, a), kPointSelected, {kPointDeleted, kPointSelected}, "Delete selected points");
           }});
    r.add({"scan-export", "Export points", "scan-export PATH [layer=ID]",
           "Writes the cloud without its deleted points (PLY binary, XYZ …, by extension; world coordinates).", "",
           OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               const ScanLayer& l = s.document().scans().get(targetCloudLayer(s, a));
               writePointCloud(a.filePath(a.word(0, "output path")), pointsWithoutDeleted(l));
           }});
    r.add({"scan-show-all", "Show hidden points", "scan-show-all [layer=ID]", "Shows every hidden (not deleted) point.", "",
           OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               pushStates(s, targetCloudLayer(s, a), kPointHidden, {0, kPointHidden}, "Show hidden points");
           }});
    r.add({"scan-crop", "Crop box", "scan-crop min=X,Y,Z max=X,Y,Z [layer=ID] [mode=keep|delete]",
           "keep: hides the points outside the world box; delete: deletes the points inside it.", "", OpCategory::None,
           hasCloud, [](Session& s, const ActionArgs& a) {
               const ScanLayerId id = targetCloudLayer(s, a);
               const glm::dvec3 lo = vec3Arg(a, "min"), hi = vec3Arg(a, "max");
               const std::string mode = a.stringOr("mode", "keep");
               if (mode != "keep" && mode != "delete") throw InvalidArgumentError("mode must be keep or delete, not '" + mode + "'");
               const ScanLayer& l = s.document().scans().get(id);
               std::vector<std::uint32_t> inside = pointsInBox(l, lo, hi);
               if (mode == "delete") {
                   s.undoStack().push(std::make_unique<SetPointStates>(id, std::move(inside), PointStateChange{kPointDeleted, kPointSelected}, "Crop: delete inside box"));
                   return;
               }
               std::vector<char> in(l.pointCount(), 0);
               for (std::uint32_t i : inside) in[i] = 1;
               std::vector<std::uint32_t> outside;
               for (std::size_t i = 0; i < l.pointCount(); ++i)
                   if (!in[i] && l.pointVisible(i)) outside.push_back(static_cast<std::uint32_t>(i));
               s.undoStack().push(std::make_unique<SetPointStates>(id, std::move(outside), PointStateChange{kPointHidden, kPointSelected}, "Crop: keep box"));
           }});
}

}  // namespace fenestra
