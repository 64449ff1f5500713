// fenestra-cli convert IN OUT: point clouds to point formats, meshes to mesh formats, by extension.

#include "cli/cli_command.h"
#include "io/file_format.h"
#include "io/mesh_io.h"
#include "io/point_cloud_io.h"
#include "model/error.h"

#include <iostream>
#include <memory>

namespace fenestra::cli {
namespace {

struct ConvertOptions {
    std::string in, out;
    bool mergeCoplanar = false;
    double angle = 1.0, distance = 1e-3;
};

int runConvert(const ConvertOptions& o) {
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
        const PointCloud c = readPointCloud(o.in, &info);
        writePointCloud(o.out, c);
        std::cout << "wrote " << o.out << ": " << c.size() << " points";
        if (info.droppedPoints) std::cout << " (" << info.droppedPoints << " with NaN coordinates dropped)";
        std::cout << "\n";
    } else if (kind == FileKind::Mesh) {
        if (!outMesh)
            throw InvalidArgumentError(o.out + ": cannot write a mesh as '." + outExt + "' (mesh outputs: .obj .off .ply)");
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
    sub.add_option("out", o->out, "Output file (.ply .xyz .txt .laz for clouds; .obj .off .ply for meshes)")->required();
    sub.add_flag("--merge-coplanar", o->mergeCoplanar, "Merge edge-connected coplanar mesh faces into polygons");
    sub.add_option("--angle", o->angle, "Coplanarity angle tolerance in degrees (with --merge-coplanar)")->capture_default_str();
    sub.add_option("--distance", o->distance, "Coplanarity distance tolerance in metres (with --merge-coplanar)")->capture_default_str();
    return [o] { return runConvert(*o); };
}

const CliCommandRegistrar reg{"convert", "Convert a point cloud or mesh between file formats", &setupConvert};

}  // namespace
}  // namespace fenestra::cli
