#include "app/scan_actions.h"

#include "app/copc_streaming.h"

#include "model/commands/point_commands.h"
#include "model/commands/scan_transform.h"
#include "model/error.h"
#include "io/file_format.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "algo/lidar/wall_mapping.h"
#include "algo/scan_tools.h"
#include "render/embree_picking.h"

#include <chrono>
#include <cmath>
#include <cstdio>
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
    else if (isCopcFile(path))  // the root node now; the scan view streams the rest (app/copc_streaming.h)
        layer.cloud = std::make_shared<const PointCloud>(copcRootCloud(path));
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

std::function<void(const std::string&)>& logSink() {
    static std::function<void(const std::string&)> sink;
    return sink;
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
glm::dvec3 closestOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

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

ScanLayerId registrationLayer(const Session& s, const ActionArgs& args) {
    if (!args.has("scan")) return targetCloudLayer(s, args);
    const std::string key = args.string("scan");
    for (const ScanLayer& l : s.document().scans().all())
        if (l.isCloud() && (l.name == key || std::to_string(l.id) == key)) return l.id;
    throw InvalidArgumentError("scan=" + key + ": no point-cloud layer with this name or id");
}

ScanToMeshFit scanToMeshFit(const PointCloud& cloud, const Mesh& mesh, double maxDistance, std::size_t maxPoints) {
    if (cloud.empty() || mesh.empty()) throw InvalidArgumentError("scan-to-model distance needs a non-empty scan and model");
    const glm::dvec3 shift = mesh.origin - cloud.origin;
    std::vector<glm::dvec3> tri;  // flattened triangles in the cloud's frame
    for (const auto& face : mesh.faces) {
        std::vector<glm::dvec3> poly;
        for (std::uint32_t v : face)
            if (v < mesh.vertices.size()) poly.push_back(mesh.vertices[v] + shift);
        if (poly.size() < 3 || poly.size() != face.size()) continue;
        for (std::uint32_t t : render::triangulatePolygon(poly)) tri.push_back(poly[t]);
    }
    if (tri.empty()) throw InvalidArgumentError("scan-to-model distance: the model has no proper face");
    ScanToMeshFit fit;
    const std::size_t stride = std::max<std::size_t>(1, cloud.size() / std::max<std::size_t>(1, maxPoints));
    double sum = 0.0;
    for (std::size_t i = 0; i < cloud.size(); i += stride) {
        const glm::dvec3 p(cloud.positions[i]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        ++fit.samples;
        double best = maxDistance * maxDistance;
        bool any = false;
        for (std::size_t t = 0; t + 2 < tri.size(); t += 3) {
            const glm::dvec3 q = closestOnTriangle(p, tri[t], tri[t + 1], tri[t + 2]);
            const double d2 = glm::dot(p - q, p - q);
            if (d2 < best) best = d2, any = true;
        }
        if (!any) continue;
        sum += best;
        ++fit.inliers;
    }
    fit.rms = fit.inliers ? std::sqrt(sum / static_cast<double>(fit.inliers)) : 0.0;
    return fit;
}

void setScanActionLog(std::function<void(const std::string&)> sink) { logSink() = std::move(sink); }
const std::function<void(const std::string&)>& scanActionLog() { return logSink(); }

namespace {

void report(const std::string& line) {
    if (logSink()) logSink()(line);
    else std::fprintf(stderr, "fenestra: %s\n", line.c_str());
}

const ScanLayer& meshLayerFor(const Session& s, const ActionArgs& a) {
    const ScanLayer* found = nullptr;
    for (const ScanLayer& l : s.document().scans().all())
        if (l.isMesh() && (!a.has("mesh") || l.name == a.string("mesh") || std::to_string(l.id) == a.string("mesh"))) found = &l;
    if (found) return *found;
    if (a.has("mesh")) throw InvalidArgumentError("mesh=" + a.string("mesh") + ": no mesh layer with this name or id");
    throw InvalidStateError("scan-icp needs a mesh layer (open-mesh PATH)");
}

// Centre of the layer's bounding box as registered now (the pivot of a yaw nudge).
glm::dvec3 layerCentre(const ScanLayer& l) {
    glm::dvec3 lo(1e300), hi(-1e300);
    const std::size_t step = std::max<std::size_t>(1, l.pointCount() / 100000);
    for (std::size_t i = 0; i < l.pointCount(); i += step) {
        const glm::dvec3 p(l.cloud->positions[i]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const glm::dvec3 c = lo.x <= hi.x ? l.cloud->origin + 0.5 * (lo + hi) : l.cloud->origin;
    return glm::dvec3(l.transform * glm::dvec4(c, 1.0));
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, f, a, b, c, d);
    return buf;
}

// scan-crop's box is in document world coordinates: a registered layer is tested as it is shown.
std::vector<std::uint32_t> pointsInWorldBox(const ScanLayer& l, const glm::dvec3& lo, const glm::dvec3& hi) {
    if (!l.hasTransform()) return pointsInBox(l, lo, hi);
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < l.pointCount(); ++i) {
        if (!l.pointVisible(i)) continue;
        const glm::dvec3 p = l.transformedWorld(i);
        if (p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z) out.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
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
    r.add({"scan-load-full", "Load every point of a COPC scan", "scan-load-full [layer=ID]",
           "Replaces a streamed COPC layer's points (coarse levels within the view's budget) by every point of its file, "
           "for facade-split, scan-icp and export. Not an undo step; refused once points were selected, hidden or deleted.",
           "", OpCategory::None, nullptr, [](Session& s, const ActionArgs& a) {
               const ScanLayerId id = targetCloudLayer(s, a);
               const std::size_t n = loadFullCopc(s.document(), id);
               report(s.document().scans().get(id).name + ": all " + std::to_string(n) + " points loaded");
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
               std::vector<std::uint32_t> inside = pointsInWorldBox(l, lo, hi);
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
    r.add({"scan-icp", "Register scan to model (ICP)", "scan-icp [scan=NAME|ID] [mesh=NAME|ID] [iterations=20] [max-distance=1]",
           "Point-to-plane ICP (yaw + translation) of the scan against the mesh layer, as one undoable step; logs the RMS before and after.",
           "", OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               const ScanLayerId id = registrationLayer(s, a);
               const ScanLayer& scan = s.document().scans().get(id);
               const ScanLayer& meshLayer = meshLayerFor(s, a);
               const int iterations = a.integerOr("iterations", 20);
               const double maxDistance = a.numberOr("max-distance", 1.0);
               if (iterations < 1 || iterations > 1000) throw InvalidArgumentError("iterations must be 1 … 1000");
               if (!(maxDistance > 0) || !std::isfinite(maxDistance)) throw InvalidArgumentError("max-distance must be a positive number of metres");
               const auto t0 = std::chrono::steady_clock::now();
               const PointCloud cloud = transformedPoints(scan, true);
               if (cloud.empty()) throw InvalidStateError("scan-icp: layer '" + scan.name + "' has no visible points");
               const Mesh mesh = transformedMesh(meshLayer);
               const ScanToMeshFit before = scanToMeshFit(cloud, mesh, maxDistance);
               // registerToMesh works on positions relative to the cloud's origin; as a world transform
               // it is that matrix conjugated by the origin, applied after the current registration.
               const glm::dmat4 local = lidar::registerToMesh(cloud, mesh, iterations, maxDistance);
               const glm::dmat4 next = transformAbout(local, -cloud.origin) * scan.transform;
               PointCloud moved;
               moved.origin = cloud.origin;
               moved.positions.reserve(cloud.size());
               for (const auto& p : cloud.positions) moved.positions.push_back(glm::vec3(local * glm::dvec4(glm::dvec3(p), 1.0)));
               const ScanToMeshFit after = scanToMeshFit(moved, mesh, maxDistance);
               const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
               const double yaw = std::atan2(local[0][1], local[0][0]) * 180.0 / 3.14159265358979323846;
               const std::string name = scan.name;
               const std::string label = "ICP " + name + fmt(": RMS %.3f → %.3f m", before.rms, after.rms);
               s.undoStack().push(std::make_unique<SetScanTransform>(id, next, label));
               report(label + " (" + std::to_string(before.inliers) + " → " + std::to_string(after.inliers) + " of " +
                      std::to_string(after.samples) + " sampled points within " + fmt("%g m", maxDistance) + fmt("; moved %.3f %.3f %.3f m", local[3][0], local[3][1], local[3][2]) +
                      fmt(", yaw %.3f°; %.0f ms)", yaw, ms));
           }});
    r.add({"scan-nudge", "Nudge scan", "scan-nudge [scan=NAME|ID] [dx=0] [dy=0] [dz=0] [yaw=0]",
           "Moves the scan by dx, dy, dz metres and turns it by yaw degrees about its vertical centre line (one undoable step).", "",
           OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               const ScanLayerId id = registrationLayer(s, a);
               const ScanLayer& l = s.document().scans().get(id);
               const glm::dvec3 d(a.numberOr("dx", 0.0), a.numberOr("dy", 0.0), a.numberOr("dz", 0.0));
               const double yaw = a.numberOr("yaw", 0.0);
               if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || !std::isfinite(yaw))
                   throw InvalidArgumentError("scan-nudge: dx, dy, dz and yaw must be finite numbers");
               if (d == glm::dvec3(0.0) && yaw == 0.0) throw InvalidArgumentError("scan-nudge: give dx=, dy=, dz= (metres) or yaw= (degrees)");
               const glm::dmat4 next = yawAndTranslate(yaw, d, layerCentre(l)) * l.transform;
               s.undoStack().push(std::make_unique<SetScanTransform>(id, next, "Nudge " + l.name + fmt(" by %g, %g, %g m, %g°", d.x, d.y, d.z, yaw)));
           }});
    r.add({"scan-reset-transform", "Reset scan registration", "scan-reset-transform [scan=NAME|ID]",
           "Puts the scan back at its file's coordinates (undoable).", "", OpCategory::None, hasCloud, [](Session& s, const ActionArgs& a) {
               const ScanLayerId id = registrationLayer(s, a);
               const ScanLayer& l = s.document().scans().get(id);
               if (!l.hasTransform()) throw InvalidStateError("scan layer '" + l.name + "' is not registered (its transform is the identity)");
               s.undoStack().push(std::make_unique<SetScanTransform>(id, glm::dmat4(1.0), "Reset registration of " + l.name));
           }});
}

}  // namespace fenestra
