#include "io/point_cloud_io.h"

#include "io/file_format.h"
#include "io/formats.h"
#include "io/laz/laz_point_cloud.h"
#include "model/error.h"

namespace fenestra {

PointCloud readPointCloud(const std::string& path, PointCloudFileInfo* info) {
    PointCloudFileInfo local;
    PointCloudFileInfo& out = info ? *info : local;
    const std::string ext = lowerExtension(path);
    PointCloudFileInfo fresh;
    PointCloud cloud;
    if (ext == "ply")
        cloud = io_detail::readPlyPoints(path, fresh);
    else if (ext == "xyz" || ext == "txt" || ext == "pts" || ext == "csv")
        cloud = io_detail::readAsciiPoints(path, fresh);
    else if (ext == "las" || ext == "laz")  // the LAS reader decodes LAZ records through src/io/laz
        cloud = io_detail::readLasPoints(path, fresh);
    else if (ext == "pcd")
        cloud = io_detail::readPcdPoints(path, fresh);
    else
        throw UnsupportedError(path, "unknown point-cloud extension '" + ext +
                                         "' (readable: .ply .xyz .txt .pts .csv .las .laz .pcd)");
    out = std::move(fresh);  // only on success: a failed read leaves *info untouched
    return cloud;
}

void writePointCloud(const std::string& path, const PointCloud& cloud) {
    const std::string ext = lowerExtension(path);
    if (ext == "ply")
        io_detail::writePlyPoints(path, cloud);
    else if (ext == "xyz" || ext == "txt")
        io_detail::writeXyzPoints(path, cloud);
    else if (ext == "laz")
        laz::writeLazPointCloud(path, cloud);
    else
        throw UnsupportedError(path, "cannot write point clouds as '" + ext + "' (writable: .ply .xyz .txt .laz)");
}

}  // namespace fenestra
