// fenestra-cli info FILE [--json]: what a point-cloud or mesh file holds, in the file's own (world)
// coordinates. With --json the last line of stdout is one JSON object, for scripts and tests.

#include "cli/cli_command.h"
#include "io/file_format.h"
#include "io/laz/copc.h"
#include "io/laz/laz_point_cloud.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>

namespace fenestra::cli {
namespace {

struct InfoOptions {
    std::string file;
    bool json = false;
};

std::string vec3Text(const glm::dvec3& v) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f", v.x, v.y, v.z);
    return buf;
}

nlohmann::json bboxJson(bool any, const glm::dvec3& lo, const glm::dvec3& hi) {
    if (!any) return nullptr;
    return nlohmann::json::array({lo.x, lo.y, lo.z, hi.x, hi.y, hi.z});
}

/// COPC: the octree as the hierarchy describes it (all pages read; no points decoded).
nlohmann::json copcJson(const std::string& file) {
    laz::CopcReader r(file);
    const auto& nodes = r.allNodes();
    const int depth = r.maxDepth();
    uint64_t points = 0;
    for (const auto& n : nodes) points += n.pointCount;
    const laz::CopcBox cube = r.rootCube();
    const laz::LasHeader& h = r.header();
    std::cout << "copc:         " << nodes.size() << " nodes, depth 0-" << depth << ", " << r.pagesLoaded() << " hierarchy page(s), spacing "
              << r.info().spacing << "\n"
              << "copc bounds:  " << vec3Text({h.minXYZ[0], h.minXYZ[1], h.minXYZ[2]}) << " .. " << vec3Text({h.maxXYZ[0], h.maxXYZ[1], h.maxXYZ[2]})
              << "\n"
              << "copc cube:    " << vec3Text(cube.lo) << " .. " << vec3Text(cube.hi) << "\n";
    nlohmann::json c;
    c["bounds"] = {h.minXYZ[0], h.minXYZ[1], h.minXYZ[2], h.maxXYZ[0], h.maxXYZ[1], h.maxXYZ[2]};
    c["cube"] = {cube.lo.x, cube.lo.y, cube.lo.z, cube.hi.x, cube.hi.y, cube.hi.z};
    c["center"] = {r.info().center.x, r.info().center.y, r.info().center.z};
    c["halfsize"] = r.info().halfSize;
    c["spacing"] = r.info().spacing;
    c["depth"] = depth;
    c["nodes"] = nodes.size();
    c["hierarchy_pages"] = r.pagesLoaded();
    c["points"] = points;
    c["gps_time"] = {r.info().gpsMin, r.info().gpsMax};
    return c;
}

int runInfo(const InfoOptions& o) {
    const FileKind kind = detectFileKind(o.file);
    nlohmann::json j;
    j["file"] = o.file;
    if (kind == FileKind::PointCloud && laz::isLazFile(o.file)) {
        // Streamed chunk by chunk (memory: one chunk, whatever the file size); a damaged file
        // reports how many points decoded instead of failing.
        const laz::LazSummary s = laz::summarizeLaz(o.file);
        const glm::dvec3 lo(s.min[0], s.min[1], s.min[2]), hi(s.max[0], s.max[1], s.max[2]);
        std::cout << "file:         " << o.file << "\n"
                  << "kind:         point cloud\n"
                  << "format:       " << s.format << "\n"
                  << "points:       " << s.readPoints << "\n";
        if (!s.damage.empty())
            std::cout << "damaged:      " << s.readPoints << " of " << s.headerPoints << " points readable: " << s.damage << "\n";
        if (s.any) std::cout << "bbox min:     " << vec3Text(lo) << "\nbbox max:     " << vec3Text(hi) << "\n";
        std::cout << "properties:  ";
        for (const auto& p : s.properties) std::cout << " " << p;
        std::cout << "\n";
        j["kind"] = "point_cloud";
        j["format"] = s.format;
        j["points"] = s.readPoints;
        j["header_points"] = s.headerPoints;
        j["damage"] = s.damage;
        j["bbox"] = bboxJson(s.any, lo, hi);
        j["properties"] = s.properties;
        if (laz::CopcReader::isCopc(o.file)) j["copc"] = copcJson(o.file);
    } else if (kind == FileKind::PointCloud) {
        PointCloudFileInfo info;
        const PointCloud c = readPointCloud(o.file, &info);
        glm::dvec3 lo(INFINITY), hi(-INFINITY);
        for (std::size_t i = 0; i < c.size(); ++i) {
            const glm::dvec3 w = c.world(i);
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
        std::cout << "file:         " << o.file << "\n"
                  << "kind:         point cloud\n"
                  << "format:       " << info.format << "\n"
                  << "points:       " << c.size() << "\n";
        if (info.droppedPoints) std::cout << "dropped:      " << info.droppedPoints << " points with NaN/infinite coordinates\n";
        if (!c.empty()) std::cout << "bbox min:     " << vec3Text(lo) << "\nbbox max:     " << vec3Text(hi) << "\n";
        std::cout << "global shift: " << vec3Text(c.origin) << "\nproperties:  ";
        for (const auto& p : info.properties) std::cout << " " << p;
        std::cout << "\n";
        j["kind"] = "point_cloud";
        j["format"] = info.format;
        j["points"] = c.size();
        j["dropped_points"] = info.droppedPoints;
        j["bbox"] = bboxJson(!c.empty(), lo, hi);
        j["origin"] = {c.origin.x, c.origin.y, c.origin.z};
        j["properties"] = info.properties;
        j["has_normals"] = c.hasNormals();
        j["has_colors"] = c.hasColors();
        j["has_intensity"] = c.hasIntensity();
    } else if (kind == FileKind::Mesh) {
        MeshFileInfo info;
        const Mesh m = readMesh(o.file, &info);
        glm::dvec3 lo(INFINITY), hi(-INFINITY);
        for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
            lo = glm::min(lo, m.world(v));
            hi = glm::max(hi, m.world(v));
        }
        std::map<std::string, int> labels;
        for (const auto& l : m.faceLabels) ++labels[l];
        std::cout << "file:         " << o.file << "\n"
                  << "kind:         mesh\n"
                  << "format:       " << info.format << "\n"
                  << "faces:        " << m.faces.size() << "\n"
                  << "vertices:     " << m.vertices.size() << "\n";
        if (!m.vertices.empty()) std::cout << "bbox min:     " << vec3Text(lo) << "\nbbox max:     " << vec3Text(hi) << "\n";
        std::cout << "global shift: " << vec3Text(m.origin) << "\n";
        if (!info.crs.empty()) std::cout << "crs:          " << info.crs << "\n";
        for (const auto& [l, n] : labels) std::cout << "label:        " << l << " " << n << "\n";
        for (const auto& n : info.notes) std::cout << "note:         " << n << "\n";
        std::vector<std::string> props{"vertices", "faces"};
        if (!m.faceLabels.empty()) props.push_back("face_labels");
        j["kind"] = "mesh";
        j["format"] = info.format;
        j["faces"] = m.faces.size();
        j["vertices"] = m.vertices.size();
        j["bbox"] = bboxJson(!m.vertices.empty(), lo, hi);
        j["origin"] = {m.origin.x, m.origin.y, m.origin.z};
        j["properties"] = props;
        j["labels"] = labels;
        j["crs"] = info.crs;
        j["notes"] = info.notes;
    } else {
        throw UnsupportedError(o.file, "unknown file type '" + lowerExtension(o.file) +
                                           "' (point clouds: .ply .xyz .txt .pts .csv .las .laz .pcd; meshes: .obj .off .ply .gml .xml .json)");
    }
    if (o.json) std::cout << j.dump() << std::endl;
    return 0;
}

RunFunction setupInfo(CLI::App& sub) {
    auto o = std::make_shared<InfoOptions>();
    sub.add_option("file", o->file, "Point-cloud or mesh file")->required();
    sub.add_flag("--json", o->json, "Also print one JSON object as the last line");
    return [o] { return runInfo(*o); };
}

const CliCommandRegistrar reg{"info", "Describe a point-cloud or mesh file (format, count, bounding box, shift)", &setupInfo};

}  // namespace
}  // namespace fenestra::cli
