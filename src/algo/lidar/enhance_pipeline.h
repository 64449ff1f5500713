#pragma once
// The end-to-end LiDAR enhancement of Peethambaran & Wang 2017 (Sections 4.1–4.4): mapping →
// splitting → template fitting → boolean sculpting, with the time of every stage, and the pieces the
// document side needs to sculpt what a user edited (template placements on LiDAR façades).
//
// Coordinates: as in lidar_pipeline.h, the scan frame (positions relative to cloud.origin) unless a
// name says world; wall frames and template positions in wall metres (x along the wall from its left
// edge, y up from its bottom edge). Template placements on a document façade are in façade pixels
// (model/shape.h TemplateAssignment): pixel (px, py) is wall point (px·m, H − py·m), H the façade's
// WallFrame::heightMetres, m its metresPerUnit.

#include "algo/lidar/layout_regularisation.h"
#include "algo/lidar/lidar_pipeline.h"
#include "algo/lidar/template_fitting.h"
#include "algo/sculpt/sculpt.h"
#include "model/coded_mesh.h"
#include "model/document.h"

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fenestra::lidar {

// ---- rectification and the document's sculpt input ------------------------------------------------

/// The coarse model with each wall's face moved onto the wall plane, as mapSegments rectified it:
/// for every frame the vertical face (|n_z| < sin 10°) whose outward normal is within 10° of the
/// frame's normal and whose plane is nearest the frame's (angle in radians + distance in metres, the
/// mapping's misalignment) is pushed or pulled along the normal onto the frame's plane (shared vertices
/// drag the neighbouring faces along), and the model's top is raised to the frame's top when that is
/// more than 0.05 m higher. Frames in `coarse`'s coordinates. `faceOfWall` receives the face per frame.
/// Why reproduce instead of storing the rectified model: the wall frames of a project are exactly the
/// rectified faces' planes, so the rectified model follows from the coarse mesh and the frames, and the
/// project stays one self-contained file (a generated mesh layer has no file to be saved by). The raised
/// top may differ from mapSegments' by less than one raster pixel (WallFrame::heightMetres is rounded up
/// to whole pixels). Throws InvalidArgumentError naming the frame when no face matches it.
Mesh rectifyToWalls(const Mesh& coarse, const std::vector<WallFrame2D>& frames, std::vector<int>* faceOfWall = nullptr);

/// A document façade's wall as a frame in coordinates relative to `meshOrigin` (world − meshOrigin),
/// width = imageWidth·m, height = WallFrame::heightMetres. Throws InvalidArgumentError for a façade
/// without a wall frame.
WallFrame2D facadeWallFrame(const Facade& facade, const glm::dvec3& meshOrigin);

/// One template placement of the document, resolved for sculpting.
struct DocumentElement {
    int facade = -1;
    NodeId shape = kNoNode;
    std::string path;          // "0/2/1"
    std::string templateName;
    glm::dvec2 position{0.0};  // wall metres of the template origin
    double depthScale = 1.0;   // library weight × assignment weight
};

struct DocumentSculptInput {
    Mesh rectified;  // rectifyToWalls of the coarse mesh onto every LiDAR façade's frame
    std::vector<sculpt::PlacedElement> elements;
    std::vector<DocumentElement> where;  // one per element
    int skippedPhotoFacades = 0;         // placements on façades without a wall frame (not sculptable)
};

/// Collects every template placement on the document's LiDAR façades (façades with a WallFrame) and
/// rectifies `coarse` (any origin) onto those façades' walls. Throws InvalidArgumentError (a placement
/// naming a template missing from the library, no LiDAR façade, rectification failures).
DocumentSculptInput sculptInputFromDocument(const Document& doc, const Mesh& coarse);

/// buildSculptBoxes per element, so that an element that cannot be sculpted is named by façade, tile
/// path and template ("façade wall 0, tile 0/2/1 (template T1): …"), then sculpt::sculpt.
/// Throws InvalidArgumentError.
sculpt::SculptResult sculptDocumentInput(const DocumentSculptInput& input, const sculpt::SculptOptions& options = {});

// ---- the whole pipeline -----------------------------------------------------------------------------

struct EnhanceParams {
    PipelineParams split;             // mapping.walls = k, split.h / w / alpha
    FittingParams fitting;            // template_fitting.h
    bool regularise = true;           // layout regularisation (Eq. 8) after the fitting
    RegularisationParams regularisation;
    sculpt::SculptOptions sculpt;
};

/// One placed template of one wall.
struct WallPlacement {
    TemplatePlacement placement;  // floor, column, template index, wall-metre position, score …
    std::string templateName;
    bool clamped = false;         // moved to lie inside the wall rectangle (it stuck out after the search)
};

/// Fitting (+ regularisation) of one wall's grid, placements moved inside the wall rectangle
/// [0, grid.width] × [0, grid.height] where the search pushed a template over the edge.
std::vector<WallPlacement> fitWall(const FacadeGrid& grid, const std::vector<CodedPlanarMesh>& templates, const FittingParams& fitting,
                                   bool regularise, const RegularisationParams& regularisation = {});

struct EnhanceResult {
    PipelineResult split;                            // mapping + façade grids (lidar_pipeline.h)
    std::vector<std::vector<WallPlacement>> placements;  // per wall
    std::vector<sculpt::PlacedElement> elements;     // everything sculpted, rectified-model coordinates
    sculpt::SculptResult sculpted;                   // the detailed model (scan frame, origin = cloud.origin)
    sculpt::MeshCheck check;                         // checkMesh of the detailed model
    /// Seconds per stage: "map" (segmentation + mapping), "split" (boundary, F(L_H), F(L_V),
    /// confidence), "fit" (fitting + regularisation), "sculpt" (boxes + booleans), "check", "total".
    std::map<std::string, double> seconds;
};

/// Called at the start of each stage ("map", "split", "fit", "sculpt", "check") and with "done".
using EnhanceProgress = std::function<void(const std::string& stage)>;

/// Runs the pipeline on `cloud` and the coarse model `mesh` (absent: the box fitted to the scan) with
/// the template library `templates` (at least one). Throws InvalidArgumentError (no templates, empty
/// cloud, no wall, a template that cannot be sculpted …) as the stages do.
EnhanceResult runEnhance(const PointCloud& cloud, const std::optional<Mesh>& mesh, const std::vector<CodedPlanarMesh>& templates,
                         const EnhanceParams& params, const EnhanceProgress& progress = {});

/// The report: {"stages": {"map": s, "split": s, "fit": s, "sculpt": s, "check": s, "total": s},
/// "points": N, "templates": [names], "walls": [{"index", "frame": {origin (world), u, v, normal,
/// width, height}, "floors", "columns", "placements": [{"floor", "column", "template", "offset": [x, y]
/// (wall metres of the template origin), "score", "alignment_error", "edge_fit", "replicated"}]}],
/// "elements": n, "sculpt": {path, fallback_reason, boxes, ms}, "mesh": {vertices, faces, closed,
/// manifold, oriented, self_intersections, non_planar_faces, max_plane_distance, duplicate_vertices,
/// volume, ok (sculpt::MeshCheck::ok, val3dity's ISO 19107 checks), summary}, "semantics": {windows,
/// doors (elements with a Window / Door back), area: {label: m²}}}.
nlohmann::json enhanceToJson(const EnhanceResult& result, const PointCloud& cloud, const std::vector<CodedPlanarMesh>& templates);

}  // namespace fenestra::lidar
