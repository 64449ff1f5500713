#pragma once
// A façade of the document: one rectified image (a photo, or the raster of a LiDAR wall) and the
// root of its shape tree. Shape coordinates are the image's pixels (origin top-left, y down).

#include "model/shape.h"

#include <glm/glm.hpp>

#include <optional>
#include <string>

namespace fenestra {

/// Where a LiDAR wall's raster sits in the scan (Peethambaran & Wang 2017, Section 4.1): pixel (px, py)
/// of the raster is the 3-D point origin + (px * metresPerPixel) * u + (heightMetres - py * metresPerPixel) * v.
struct WallFrame {
    glm::dvec3 origin{0.0};  // lower-left corner of the wall, scan coordinates, metres
    glm::dvec3 u{1.0, 0.0, 0.0};  // along the wall
    glm::dvec3 v{0.0, 0.0, 1.0};  // up
    glm::dvec3 normal{0.0, -1.0, 0.0};  // outward
    double heightMetres = 0.0;
    friend bool operator==(const WallFrame&, const WallFrame&) = default;
};

struct Facade {
    std::string name;
    /// Absolute path in memory; stored relative to the project file on save.
    std::string imagePath;
    int imageWidth = 0;
    int imageHeight = 0;
    NodeId root = kNoNode;
    /// Metres per façade unit (pixel), used by 3-D export. Photos have no scale of their own:
    /// the default 0.01 makes a 1000-pixel façade 10 m wide.
    double metresPerUnit = 0.01;
    std::optional<WallFrame> wallFrame;
    friend bool operator==(const Facade&, const Facade&) = default;
};

}  // namespace fenestra
