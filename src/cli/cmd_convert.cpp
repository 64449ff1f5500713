// fenestra-cli convert IN OUT: point clouds to point formats, meshes to mesh formats, city models
// to city-model formats (CityGML 2.0, CityJSON 2.0, CityJSONSeq, glTF binary), by extension.
// --crop x0,y0,z0,x1,y1,z1 keeps the points inside a box (world coordinates, faces included); on a
// COPC file only the octree nodes that meet the box are read, and --depth D stops at level D. A point
// cloud written to NAME.copc.laz becomes a COPC file.

#include "cli/cli_command.h"
#include "io/city_model_io.h"
#include "io/file_format.h"
#include "io/laz/copc.h"
#include "io/laz/laz_point_cloud.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/error.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

namespace fenestra::cli {
namespace {

struct ConvertOptions {
    std::string in, out;
    std::vector<std::string> buildings;  // city models: the selection (empty = everything)
    bool mergeCoplanar = false;
    double angle = 1.0, distance = 1e-3;
    std::string crop;  // "x0,y0,z0,x1,y1,z1", empty: no crop
    int depth = -1;    // COPC levels to read with --crop (-1: all)
    bool depthGiven = false;
};

/// Parses --crop; throws InvalidArgumentError naming what is wrong.
laz::CopcBox parseCrop(const std::string& text) {
    std::vector<double> v;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ',')) {
        double x = 0;
        const char* b = part.data();
        const char* e = b + part.size();
        while (b < e && *b == ' ') ++b;
        if (b < e && *b == '+') ++b;
        const auto r = std::from_chars(b, e, x);
        if (r.ec != std::errc() || r.ptr != e || !std::isfinite(x))
            throw InvalidArgumentError("--crop " + text + ": '" + part + "' is not a finite number (expected x0,y0,z0,x1,y1,z1)");
        v.push_back(x);
    }
    if (v.size() != 6 || (!text.empty() && text.back() == ','))
        throw InvalidArgumentError("--crop " + text + ": expected 6 numbers x0,y0,z0,x1,y1,z1, got " + std::to_string(v.size()));
    laz::CopcBox box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    for (int a = 0; a < 3; ++a)
        if (box.lo[a] > box.hi[a])
            throw InvalidArgumentError("--crop " + text + ": the box's minimum exceeds its maximum on " + std::string(1, char('x' + a)));
    return box;
}

/// The points of `c` inside `box`, every attribute kept.
PointCloud cropCloud(const PointCloud& c, const laz::CopcBox& box) {
    PointCloud out;
    out.origin = c.origin;
    for (const auto& s : c.scalars) out.scalars.push_back({s.name, {}});
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (!box.contains(c.world(i))) continue;
        out.positions.push_back(c.positions[i]);
        if (c.hasNormals()) out.normals.push_back(c.normals[i]);
        if (c.hasColors()) out.colors.push_back(c.colors[i]);
        if (c.hasIntensity()) out.intensity.push_back(c.intensity[i]);
        for (std::size_t k = 0; k < c.scalars.size(); ++k) out.scalars[k].values.push_back(c.scalars[k].values[i]);
    }
    return out;
}

/// A point cloud to OUT by its extension; a name ending in .copc.laz is written as COPC (an octree
/// of chunks that box queries — `convert --crop`, `city plan` — read node by node).
bool isCopcName(const std::string& path) {
    const std::string tail = ".copc.laz";
    if (path.size() < tail.size()) return false;
    std::string end = path.substr(path.size() - tail.size());
    for (char& c : end) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return end == tail;
}

void writeCloudOut(const std::string& path, const PointCloud& cloud) {
    if (isCopcName(path)) laz::writeCopcPointCloud(path, cloud);
    else writePointCloud(path, cloud);
}

/// City model to city model (CityGML, CityJSON, CityJSONSeq in; those and glTF out): every
/// object, id, attribute and semantic surface is kept; a selection keeps the chosen buildings with
/// their parts and installations.
int convertCityModel(const ConvertOptions& o) {
    if (o.mergeCoplanar) throw InvalidArgumentError(o.in + ": --merge-coplanar applies to mesh outputs (.obj .off .ply) only");
    CityModel model = readCityModel(o.in);
    if (!o.buildings.empty()) model = model.subset(model.selectBuildings(o.buildings));
    std::vector<std::string> notes = model.notes;
    writeCityModel(model, o.out, &notes);
    std::size_t geometries = 0;
    for (const auto& c : model.objects) geometries += c.geometries.size();
    std::cout << "wrote " << o.out << ": " << model.buildingIds().size() << " buildings, " << model.objects.size() << " city objects, "
              << geometries << " geometries\n";
    for (const auto& n : notes) std::cout << "note: " << n << "\n";
    return 0;
}

int runConvert(const ConvertOptions& o) {
    if (isCityModelFile(o.in) && isCityModelOutput(o.out)) return convertCityModel(o);
    if (!o.buildings.empty()) throw InvalidArgumentError("--building applies to city model files (.gml .xml .json .city.json .jsonl) only");
    const FileKind kind = detectFileKind(o.in);
    const std::string outExt = lowerExtension(o.out);
    const bool outPoints = outExt == "ply" || outExt == "xyz" || outExt == "txt" || outExt == "laz";
    const bool outMesh = outExt == "ply" || outExt == "obj" || outExt == "off";
    if (kind == FileKind::PointCloud) {
        if (!outPoints)
            throw InvalidArgumentError(o.out + ": cannot write a point cloud as '." + outExt +
                                       "' (point-cloud outputs: .ply .xyz .txt .laz; point clouds are not converted to meshes)");
        if (o.mergeCoplanar) throw InvalidArgumentError(o.in + ": --merge-coplanar applies to meshes only");
        PointCloudFileInfo info;
        if (!o.crop.empty()) {
            const laz::CopcBox box = parseCrop(o.crop);
            if (o.depthGiven && o.depth < 0) throw InvalidArgumentError("--depth " + std::to_string(o.depth) + ": a depth is 0 or more");
            if (laz::CopcReader::isCopc(o.in)) {
                laz::CopcReader copc(o.in);
                const PointCloud c = copc.toCloud(copc.query(box, o.depth), &info);
                writeCloudOut(o.out, c);
                const laz::CopcReadStats& st = copc.stats();
                std::cout << "wrote " << o.out << ": " << c.size() << " points (COPC: " << st.nodesDecoded << " nodes decoded, "
                          << st.totalBytes() << " of " << copc.fileSize() << " bytes read)\n";
                return 0;
            }
            if (o.depthGiven) throw InvalidArgumentError(o.in + ": --depth needs a COPC file (only COPC has octree levels)");
            const PointCloud c = cropCloud(readPointCloud(o.in, &info), box);
            writeCloudOut(o.out, c);
            std::cout << "wrote " << o.out << ": " << c.size() << " points inside the crop box\n";
            return 0;
        }
        if (o.depthGiven) throw InvalidArgumentError("--depth applies with --crop only");
        const PointCloud c = readPointCloud(o.in, &info);
        writeCloudOut(o.out, c);
        std::cout << "wrote " << o.out << ": " << c.size() << " points";
        if (info.droppedPoints) std::cout << " (" << info.droppedPoints << " with NaN coordinates dropped)";
        std::cout << "\n";
    } else if (kind == FileKind::Mesh) {
        if (!o.crop.empty() || o.depthGiven) throw InvalidArgumentError(o.in + ": --crop and --depth apply to point clouds only");
        if (!outMesh)
            throw InvalidArgumentError(o.out + ": cannot write a mesh as '." + outExt +
                                       "' (mesh outputs: .obj .off .ply; city model inputs also .city.json .jsonl .gml .glb)");
        Mesh m = readMesh(o.in);
        if (o.mergeCoplanar) m = mergeCoplanarFaces(m, o.angle, o.distance);
        writeMesh(o.out, m);
        std::cout << "wrote " << o.out << ": " << m.faces.size() << " faces, " << m.vertices.size() << " vertices\n";
    } else {
        throw UnsupportedError(o.in, "unknown file type '" + lowerExtension(o.in) + "'");
    }
    return 0;
}

RunFunction setupConvert(CLI::App& sub) {
    auto o = std::make_shared<ConvertOptions>();
    sub.add_option("in", o->in, "Input point cloud or mesh")->required();
    sub.add_option("out", o->out, "Output file (.ply .xyz .txt .laz .copc.laz for clouds; .obj .off .ply for meshes; .city.json .jsonl .gml .glb for city models)")
        ->required();
    sub.add_option("--building", o->buildings, "City models: convert only these buildings (ids, repeatable; 'all')");
    sub.add_flag("--merge-coplanar", o->mergeCoplanar, "Merge edge-connected coplanar mesh faces into polygons");
    sub.add_option("--angle", o->angle, "Coplanarity angle tolerance in degrees (with --merge-coplanar)")->capture_default_str();
    sub.add_option("--distance", o->distance, "Coplanarity distance tolerance in metres (with --merge-coplanar)")->capture_default_str();
    sub.add_option("--crop", o->crop, "Keep the points inside the box x0,y0,z0,x1,y1,z1 (world coordinates; COPC reads only the nodes it needs)");
    sub.add_option_function<int>(
        "--depth",
        [o](int d) {
            o->depth = d;
            o->depthGiven = true;
        },
        "With --crop on a COPC file: read octree levels 0..D only (coarser, fewer bytes)");
    return [o] { return runConvert(*o); };
}

const CliCommandRegistrar reg{"convert", "Convert a point cloud or mesh between file formats", &setupConvert};

}  // namespace
}  // namespace fenestra::cli
