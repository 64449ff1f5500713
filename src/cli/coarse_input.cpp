#include "cli/coarse_input.h"

#include "io/city_model_io.h"
#include "io/mesh_io.h"
#include "model/error.h"

#include <algorithm>

namespace fenestra::cli {

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos <= s.size()) {
        const std::size_t c = s.find(',', pos);
        std::string item = s.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
        if (!item.empty()) out.push_back(std::move(item));
        if (c == std::string::npos) break;
        pos = c + 1;
    }
    return out;
}

CoarseInput readCoarseInput(const std::string& path, const std::string& building) {
    CoarseInput in;
    in.path = path;
    if (!isCityModelFile(path)) {
        if (!building.empty()) throw InvalidArgumentError("--building " + building + ": " + path + " is a mesh, not a city model");
        return in;
    }
    in.model = readCityModel(path);
    try {
        in.buildings = in.model->selectBuildings(splitList(building));
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(path + ": " + e.what());
    }
    if (in.buildings.empty()) throw InvalidArgumentError(path + ": the city model has no buildings");
    return in;
}

Mesh buildingMesh(const CoarseInput& input, const std::string& id) {
    try {
        return mergeCoplanarFaces(cityObjectMesh(*input.model, id));
    } catch (const InvalidArgumentError& e) {
        throw InvalidArgumentError(input.path + ": building " + id + ": " + e.what());
    }
}

PointCloud cropToFootprint(const PointCloud& cloud, const Mesh& mesh, double margin) {
    glm::dvec2 lo(1e300), hi(-1e300);
    for (std::uint32_t v = 0; v < mesh.vertices.size(); ++v) {
        const glm::dvec3 w = mesh.world(v);
        lo = glm::min(lo, glm::dvec2(w));
        hi = glm::max(hi, glm::dvec2(w));
    }
    lo -= margin;
    hi += margin;
    PointCloud out;
    out.origin = cloud.origin;
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const glm::dvec3 w = cloud.world(i);
        if (w.x >= lo.x && w.x <= hi.x && w.y >= lo.y && w.y <= hi.y) keep.push_back(i);
    }
    out.positions.reserve(keep.size());
    for (auto i : keep) out.positions.push_back(cloud.positions[i]);
    if (cloud.hasNormals())
        for (auto i : keep) out.normals.push_back(cloud.normals[i]);
    if (cloud.hasColors())
        for (auto i : keep) out.colors.push_back(cloud.colors[i]);
    if (cloud.hasIntensity())
        for (auto i : keep) out.intensity.push_back(cloud.intensity[i]);
    for (const auto& s : cloud.scalars) {
        ScalarField f;
        f.name = s.name;
        if (s.values.size() == cloud.size())
            for (auto i : keep) f.values.push_back(s.values[i]);
        out.scalars.push_back(std::move(f));
    }
    return out;
}

}  // namespace fenestra::cli
