// CityGML 1.0/2.0 as one mesh (readMesh, io/mesh_io.h): the city model that citygml_model.cpp
// reads through libcitygml, flattened by cityObjectsMesh at the file's highest LoD. Built into the
// CityGML module only (citygml_io.h), with the module's single export at the end.

#include "io/citygml_io.h"
#include "io/city_formats.h"
#include "io/city_model_io.h"
#include "io/formats.h"
#include "io/io_detail.h"
#include "model/error.h"

namespace fenestra::io_detail {

Mesh readCityGmlMesh(const std::string& path, MeshFileInfo& info) {
    const CityModel model = readCityGmlModel(path);  // checks well-formedness first (no libcitygml leak)
    // Of several LoDs in one file the highest is read, for every object that has it.
    double maxLod = -1.0;
    for (const auto& o : model.objects)
        for (const auto& g : o.geometries)
            if (!g.mesh.faces.empty()) maxLod = std::max(maxLod, std::floor(g.lodValue()));
    if (maxLod < 0) throw ParseError(path, "", "CityGML file contains no polygons");
    std::vector<std::string> roots;
    std::size_t inferred = 0, bridged = 0;
    for (const auto& o : model.objects) {
        if (o.parents.empty()) roots.push_back(o.id);
        if (const CityGeometry* g = o.geometryAt(maxLod))
            for (std::size_t f = 0; f < g->mesh.faces.size(); ++f) {
                inferred += g->mesh.faceLabels.empty() || g->mesh.faceLabels[f].empty();
                bridged += !g->faceHoles.empty() && !g->faceHoles[f].empty();
            }
    }
    Mesh mesh = cityObjectsMesh(model, roots, maxLod);
    info.format = model.sourceFormat + " (LoD" + lodString(maxLod) + ")";
    info.crs = model.crs;
    if (inferred) info.notes.push_back(std::to_string(inferred) + " polygons without semantics labelled from their normal");
    if (bridged) info.notes.push_back(std::to_string(bridged) + " polygons with holes joined into keyhole faces");
    for (const auto& n : model.notes) info.notes.push_back(n);
    return mesh;
}

}  // namespace fenestra::io_detail

// The module's single export (citygml_io.h): the table the host's cityGmlModule() hands out.
extern "C" __attribute__((visibility("default"))) const fenestra::CityGmlModule* fenestra_citygml_module() {
    static const fenestra::CityGmlModule table = [] {
        fenestra::CityGmlModule t;
        t.abi = fenestra::kCityGmlModuleAbi;
        t.size = sizeof(fenestra::CityGmlModule);
        t.readMesh = &fenestra::io_detail::readCityGmlMesh;
        t.readModel = &fenestra::io_detail::readCityGmlModel;
        return t;
    }();
    return &table;
}
