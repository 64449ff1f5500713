// The template actions of issue 6 (template_actions.h). Each `run` is one gesture: one function of
// commands/template_commands.h or one Transaction, so one undo step and an unchanged document when it
// throws.

#include "algo/template_actions.h"

#include "model/actions/action_progress.h"

#include "algo/lidar/enhance_pipeline.h"
#include "algo/lidar/facade_grid_document.h"
#include "model/commands/template_commands.h"
#include "model/error.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

namespace fenestra {
namespace {

// Function-local statics: front ends install the access from static initialisers of their own
// translation units (cmd_enhance.cpp), which may run before this file's globals would be constructed.
std::mutex& ioMutex() {
    static std::mutex m;
    return m;
}
TemplateFileIo& installedIo() {
    static TemplateFileIo io;
    return io;
}

bool hasScanLayer(const Document& doc, bool cloud) {
    for (const ScanLayer& l : doc.scans().all())
        if (l.isCloud() == cloud) return true;
    return false;
}

const ScanLayer& layerOf(const Document& doc, const ActionArgs& a, const char* key, bool cloud) {
    for (const ScanLayer& l : doc.scans().all())
        if (l.isCloud() == cloud && (!a.has(key) || l.name == a.string(key))) return l;
    if (a.has(key)) throw InvalidArgumentError(std::string(key) + "=" + a.string(key) + ": no such " + (cloud ? "point-cloud" : "mesh") + " layer");
    throw InvalidStateError(cloud ? "no point-cloud layer in the document: open the scan first" : "no mesh layer in the document");
}

// The points facade-split sees: hidden and deleted points left out, the layer's registration applied.
std::shared_ptr<const PointCloud> visibleCloud(const ScanLayer& l) {
    if (l.pointStates.empty() && !l.hasTransform()) return l.cloud;
    return std::make_shared<PointCloud>(transformedPoints(l, true));
}

Mesh layerMesh(const ScanLayer& l) { return l.hasTransform() ? transformedMesh(l) : *l.mesh; }

// The coarse model facade-split mapped onto: the mesh layer, or (mesh=none, or no mesh layer) the box
// fitted to the scan's wall planes, reproduced with the same default segmentation.
Mesh coarseModel(const Document& doc, const ActionArgs& a) {
    if (a.stringOr("mesh", "") != "none" && (hasScanLayer(doc, false) || a.has("mesh"))) return layerMesh(layerOf(doc, a, "mesh", false));
    const auto cloud = visibleCloud(layerOf(doc, a, "scan", true));
    lidar::PlaneSegmentationParams seg;
    const auto segments = lidar::detectVerticalPlanes(*cloud, seg);
    if (segments.empty()) throw InvalidArgumentError("no vertical wall plane found in the scan to fit a box to");
    return lidar::boxFromSegments(*cloud, segments);
}

// Where a template of `shapeId`'s façade lands when centred in the shape: the offset (pixels, y down,
// from the shape's top-left) of the template origin that puts the centre of its hole bounds on the
// shape's centre.
Vec2 centredOffset(const Document& doc, NodeId shapeId, const CodedPlanarMesh& cpm) {
    const Shape& s = doc.tree().shape(shapeId);
    const double m = doc.facadeOf(shapeId).metresPerUnit;
    const auto hb = cpm.holeBounds();
    const double cx = 0.5 * (hb.x0 + hb.x1), cy = 0.5 * (hb.y0 + hb.y1);  // template metres, y up
    return {0.5 * s.rect.w - cx / m, 0.5 * s.rect.h + cy / m};
}

sculpt::SculptOptions sculptOptions(const ActionArgs& a) {
    sculpt::SculptOptions o;
    if (a.integerOr("exact", 0) != 0) o.path = sculpt::SculptOptions::Path::Nef;
    return o;
}

// The file the coarse model came from when it is a mesh layer read as it is (a moved layer, or the
// box fitted to the scan, has none): a city model output then keeps that tile.
std::string coarseSource(const Document& doc, const ActionArgs& a) {
    if (a.stringOr("mesh", "") == "none" || !(hasScanLayer(doc, false) || a.has("mesh"))) return "";
    const ScanLayer& l = layerOf(doc, a, "mesh", false);
    return l.hasTransform() ? "" : l.sourcePath;
}

void sculptToFile(const Document& doc, const ActionArgs& a) {
    const std::string out = a.filePath(a.string("out"));
    const TemplateFileIo& io = templateFileIo("sculpt");
    const Mesh coarse = coarseModel(doc, a);
    const lidar::DocumentSculptInput in = lidar::sculptInputFromDocument(doc, coarse);
    const sculpt::SculptResult r = lidar::sculptDocumentInput(in, sculptOptions(a));
    io.writeModel(out, r.mesh, coarseSource(doc, a), coarse);
}

}  // namespace

void installTemplateFileIo(TemplateFileIo io) {
    std::lock_guard<std::mutex> lock(ioMutex());
    installedIo() = std::move(io);
}

const TemplateFileIo& templateFileIo(const std::string& what) {
    std::lock_guard<std::mutex> lock(ioMutex());
    const TemplateFileIo& io = installedIo();
    if (!io.readTemplate || !io.writeModel)
        throw UnsupportedError(what, "this program has no file access for templates and meshes (installTemplateFileIo was not called)");
    return io;
}

namespace {

lidar::SplitParams splitParams(const ActionArgs& a) {
    lidar::SplitParams p;
    p.h = a.numberOr("h", p.h);
    p.w = a.numberOr("w", p.w);
    p.alpha = a.numberOr("alpha", p.alpha);
    p.groundFloor = a.integerOr("ground", 0) != 0;
    p.topFloor = a.integerOr("top", 0) != 0;
    if (!(p.h > 0) || !(p.w > 0) || p.alpha < 0) throw InvalidArgumentError("h and w must be positive and alpha not negative");
    return p;
}

lidar::FittingParams fittingParams(const ActionArgs& a) {
    lidar::FittingParams p;
    p.lambda = a.numberOr("lambda", p.lambda);
    if (p.lambda < 0 || p.lambda > 1) throw InvalidArgumentError("lambda=" + a.string("lambda") + ": expected a number in [0, 1]");
    return p;
}

std::vector<CodedPlanarMesh> libraryMeshes(const Document& doc) {
    std::vector<CodedPlanarMesh> out;
    for (const TemplateEntry& e : doc.templates().all()) out.push_back(e.mesh);
    if (out.empty()) throw InvalidStateError("the template library is empty: load templates first (template-load PATH)");
    return out;
}

// Hands the placements of one wall to façade `facadeIndex`: every placement goes to the leaf that
// holds the centre of its template's hole box (so a tree the user edited still receives them), its
// offset measured from that leaf's top-left corner. Earlier assignments on the façade are cleared
// first; two placements in one leaf keep the lower score. Returns the number assigned.
int assignPlacements(Transaction& tx, int facadeIndex, const std::vector<lidar::WallPlacement>& placements) {
    Document& doc = tx.document();
    const Facade f = doc.facades()[static_cast<std::size_t>(facadeIndex)];
    const double m = f.metresPerUnit, H = f.wallFrame->heightMetres;
    for (NodeId id : doc.tree().subtree(f.root))
        if (doc.tree().shape(id).attributes.templateAssignment) appendAssignment(tx, id, std::nullopt);
    std::map<NodeId, TemplateAssignment> chosen;
    for (const lidar::WallPlacement& p : placements) {
        const TemplateEntry& e = doc.templates().get(p.templateName);
        const auto hb = e.mesh.holeBounds();
        const Vec2 centre{(p.placement.x + 0.5 * (hb.x0 + hb.x1)) / m, (H - p.placement.y - 0.5 * (hb.y0 + hb.y1)) / m};
        const NodeId leaf = doc.tree().deepestAt(f.root, centre);
        if (leaf == kNoNode) continue;  // outside the raster (cannot happen for a placement inside the wall)
        const Rect& r = doc.tree().shape(leaf).rect;
        TemplateAssignment a{p.templateName, {p.placement.x / m - r.x, (H - p.placement.y) / m - r.y}, 1.0, p.placement.score};
        auto it = chosen.find(leaf);
        if (it == chosen.end() || *it->second.score > p.placement.score) chosen[leaf] = std::move(a);
    }
    for (const auto& [leaf, a] : chosen) appendAssignment(tx, leaf, a);
    return static_cast<int>(chosen.size());
}

// The LiDAR façades an action works on: facade=I, or all of them.
std::vector<int> lidarFacades(const Document& doc, const ActionArgs& a) {
    std::vector<int> out;
    if (a.has("facade")) {
        const int i = a.integer("facade");
        if (i < 0 || i >= static_cast<int>(doc.facades().size())) throw InvalidArgumentError("facade=" + std::to_string(i) + ": no such façade");
        if (!doc.facades()[static_cast<std::size_t>(i)].wallFrame)
            throw InvalidArgumentError("facade=" + std::to_string(i) + ": façade " + doc.facades()[static_cast<std::size_t>(i)].name + " is not a LiDAR wall");
        out.push_back(i);
        return out;
    }
    for (std::size_t i = 0; i < doc.facades().size(); ++i)
        if (doc.facades()[i].wallFrame) out.push_back(static_cast<int>(i));
    if (out.empty()) throw InvalidStateError("the document has no LiDAR façade (run facade-split first)");
    return out;
}

std::vector<std::string> commaList(const std::string& s) {
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos <= s.size()) {
        const std::size_t c = s.find(',', pos);
        const std::string item = s.substr(pos, c == std::string::npos ? std::string::npos : c - pos);
        if (!item.empty()) out.push_back(item);
        if (c == std::string::npos) break;
        pos = c + 1;
    }
    return out;
}

}  // namespace

void registerTemplateActions(ActionRegistry& r) {
    auto hasTemplates = [](const Session& s) { return !s.document().templates().empty(); };
    auto hasLidarFacade = [](const Session& s) {
        for (const Facade& f : s.document().facades())
            if (f.wallFrame) return true;
        return false;
    };
    r.add({"template-load", "Load template", "template-load PATH [name=N] [replace=0|1]",
           "Adds a coded planar mesh (.offc) to the template library; replace=1 replaces a template of the same name.", "", OpCategory::Attribute,
           nullptr, [](Session& s, const ActionArgs& a) {
               const std::string path = a.filePath(a.word(0, "template path (.offc)"));
               TemplateEntry e{templateFileIo("template-load").readTemplate(path), 1.0};
               if (a.has("name")) e.mesh.name = a.string("name");
               if (s.document().templates().find(e.name())) {
                   if (a.integerOr("replace", 0) == 0)
                       throw InvalidArgumentError(path + ": the library already has a template named '" + e.name() + "' (give name=… or replace=1)");
                   e.weight = s.document().templates().get(e.name()).weight;
                   replaceTemplate(s.undoStack(), e.name(), e);
                   return;
               }
               addTemplate(s.undoStack(), e);
           }});
    r.add({"template-remove", "Remove template", "template-remove NAME [clear=0|1]",
           "Removes a template from the library; refused while tiles use it unless clear=1 clears those placements in the same step.", "",
           OpCategory::Attribute, hasTemplates,
           [](Session& s, const ActionArgs& a) { removeTemplate(s.undoStack(), a.word(0, "template name"), a.integerOr("clear", 0) != 0); }});
    r.add({"template-rename", "Rename template", "template-rename NAME NEW", "Renames a template; the tiles that use it follow.", "",
           OpCategory::Attribute, hasTemplates,
           [](Session& s, const ActionArgs& a) { renameTemplate(s.undoStack(), a.word(0, "template name"), a.word(1, "new name")); }});
    r.add({"template-weight", "Template depth weight", "template-weight NAME W",
           "Scales the depths of every placement of a template (the library's weight slider).", "", OpCategory::Attribute, hasTemplates,
           [](Session& s, const ActionArgs& a) {
               const std::string& w = a.word(1, "weight");
               double value = 0;
               try {
                   value = std::stod(w);
               } catch (const std::exception&) {
                   throw InvalidArgumentError("template-weight: '" + w + "' is not a number");
               }
               setTemplateWeight(s.undoStack(), a.word(0, "template name"), value);
           }});
    r.add({"template-assign", "Assign template", "template-assign [SHAPE…] template=NAME|none [offset=X,Y] [weight=W]",
           "Places a template on the given or selected tiles (and their sync counterparts); offset in pixels from the tile's top-left to the "
           "template origin, default: the template's hole box centred in the tile.",
           "", OpCategory::Attribute, hasTemplates, [](Session& s, const ActionArgs& a) {
               const std::string name = a.string("template");
               const auto shapes = a.shapesOrSelection(s);
               if (name == "none") {
                   assignTemplate(s.undoStack(), shapes, std::nullopt, s.syncScope());
                   return;
               }
               Document& doc = s.document();
               const TemplateEntry& e = doc.templates().get(name);
               std::optional<Vec2> offset;
               if (a.has("offset")) {
                   const auto v = a.numbers("offset");
                   if (v.size() != 2) throw InvalidArgumentError("offset=X,Y (pixels)");
                   offset = Vec2{v[0], v[1]};
               }
               const double weight = a.numberOr("weight", 1.0);
               if (offset) {
                   assignTemplate(s.undoStack(), shapes, TemplateAssignment{name, *offset, weight, std::nullopt}, s.syncScope());
                   return;
               }
               // Centred per tile: tiles of one sync-group may differ in size by a few pixels.
               std::vector<NodeId> targets;
               for (NodeId n : shapes)
                   for (NodeId t : correspondingShapes(doc, n, s.syncScope()))
                       if (std::find(targets.begin(), targets.end(), t) == targets.end()) targets.push_back(t);
               Transaction tx(s.undoStack(), "Assign template " + name + (targets.size() > 1 ? " (" + std::to_string(targets.size()) + " shapes)" : ""));
               for (NodeId t : targets) appendAssignment(tx, t, TemplateAssignment{name, centredOffset(doc, t, e.mesh), weight, std::nullopt});
               tx.commit();
           }});
    r.add({"template-shape-weight", "Placement depth weight", "template-shape-weight [SHAPE…] weight=W",
           "Scales the depths of the templates placed on the given or selected tiles (and their sync counterparts).", "", OpCategory::Attribute,
           hasTemplates,
           [](Session& s, const ActionArgs& a) { setAssignmentWeight(s.undoStack(), a.shapesOrSelection(s), a.number("weight"), s.syncScope()); }});
    r.add({"fit-templates", "Fit templates", "fit-templates [facade=I] [scan=LAYER] [h=] [w=] [alpha=] [lambda=L] [regularise=0|1]",
           "Fits the library's templates to the openings of the LiDAR façades (Fscore, Eq. 5-7; layout regularisation, Eq. 8) and places "
           "them on the tiles, replacing earlier placements, as one undoable step.",
           "", OpCategory::Attribute, hasLidarFacade, [](Session& s, const ActionArgs& a) {
               Document& doc = s.document();
               const auto templates = libraryMeshes(doc);
               const auto facades = lidarFacades(doc, a);
               const auto cloud = visibleCloud(layerOf(doc, a, "scan", true));
               const lidar::SplitParams sp = splitParams(a);
               const lidar::FittingParams fp = fittingParams(a);
               const bool regularise = a.integerOr("regularise", 1) != 0;
               std::vector<std::vector<lidar::WallPlacement>> perFacade;
               for (int fi : facades) {
                   const Facade& f = doc.facades()[static_cast<std::size_t>(fi)];
                   // The wall's points as facade-resplit takes them, the raster's frame (scan frame).
                   lidar::WallFrame2D fr = lidar::facadeWallFrame(f, cloud->origin);
                   const auto pts = lidar::wallPointsFromFrame(*cloud, fr);
                   lidar::FacadeGrid g;
                   try {
                       g = lidar::splitFacade(pts, fr.width, fr.height, sp);
                   } catch (const InvalidArgumentError& e) {
                       throw InvalidArgumentError("fit-templates: façade " + f.name + ": " + e.what());
                   }
                   perFacade.push_back(lidar::fitWall(g, templates, fp, regularise));
               }
               std::size_t n = 0;
               for (const auto& p : perFacade) n += p.size();
               Transaction tx(s.undoStack(), "Fit templates (" + std::to_string(n) + " placements)");
               for (std::size_t k = 0; k < facades.size(); ++k) assignPlacements(tx, facades[k], perFacade[k]);
               tx.commit();
           }});
    r.add({"sculpt", "Sculpt detailed model", "sculpt out=PATH [exact=1] [mesh=LAYER|none] [scan=LAYER]",
           "Sculpts every placed template into the coarse model rectified onto the LiDAR walls (boolean union/difference, Algorithm 1) "
           "and writes it by extension: a closed mesh (OBJ, PLY, OFF) or a semantic LoD3 city model (CityJSON, CityGML, glTF; a building of a "
           "city tile is written back into its tile); exact=1 uses Nef polyhedra.",
           "", OpCategory::None, hasLidarFacade, [](Session& s, const ActionArgs& a) { sculptToFile(s.document(), a); }});
    r.add({"enhance", "Enhance with templates", "enhance out=PATH [templates=A.offc,B.offc] [scan=] [mesh=LAYER|none] [walls=K] [h=] [w=] [alpha=] [lambda=] [exact=1]",
           "facade-split, fit-templates and sculpt in one go: the walls become façades with their templates placed (one undoable step) and "
           "the detailed model is written to out (by extension, as sculpt).",
           "", OpCategory::Split, [](const Session& s) { return hasScanLayer(s.document(), true); },
           [](Session& s, const ActionArgs& a) {
               Document& doc = s.document();
               const std::string out = a.filePath(a.string("out"));
               const ScanLayer& scan = layerOf(doc, a, "scan", true);
               const auto cloud = visibleCloud(scan);
               std::optional<Mesh> mesh;
               if (a.stringOr("mesh", "") != "none" && (hasScanLayer(doc, false) || a.has("mesh"))) mesh = layerMesh(layerOf(doc, a, "mesh", false));
               std::vector<TemplateEntry> loaded;
               if (a.has("templates"))
                   for (const std::string& p : commaList(a.string("templates")))
                       loaded.push_back({templateFileIo("enhance").readTemplate(a.filePath(p)), 1.0});
               std::vector<CodedPlanarMesh> templates;
               for (const TemplateEntry& e : doc.templates().all()) templates.push_back(e.mesh);
               for (const TemplateEntry& e : loaded) templates.push_back(e.mesh);
               if (templates.empty()) throw InvalidStateError("enhance: no templates (load some with template-load or give templates=…)");
               lidar::PipelineParams pp;
               pp.mapping.walls = a.integerOr("walls", 1);
               pp.split = splitParams(a);
               // Fractions from the stage times of bench_enhance (mapping + splitting dominate).
               reportActionProgress(0.02, "mapping and splitting");
               const lidar::PipelineResult res = lidar::runFacadeSplit(*cloud, mesh, pp);
               reportActionProgress(0.60, "fitting templates");
               const lidar::FittingParams fp = fittingParams(a);
               std::vector<std::vector<lidar::WallPlacement>> placements;
               for (const lidar::WallResult& wr : res.walls) placements.push_back(lidar::fitWall(wr.grid, templates, fp, a.integerOr("regularise", 1) != 0));
               reportActionProgress(0.70, "building the façades");

               namespace fs = std::filesystem;
               const std::string stem = fs::path(scan.name).stem().string();
               const fs::path project = fs::absolute(!s.projectPath().empty() ? fs::path(s.projectPath())
                                                                             : fs::path(a.baseDir.empty() ? fs::current_path() : fs::path(a.baseDir)) / (stem + ".fenestra"))
                                            .lexically_normal();
               std::vector<std::string> rasters;
               std::vector<std::pair<int, int>> sizes;
               const double m = 0.02;
               for (std::size_t i = 0; i < res.walls.size(); ++i) {
                   const auto& wr = res.walls[i];
                   const ImageRgb8 img = lidar::rasterizeWall(wr.wall.points, lidar::wallDepths(wr.wall, *cloud), wr.wall.frame.width, wr.wall.frame.height, m);
                   const fs::path png = project.parent_path() / (project.stem().string() + "_wall_" + std::to_string(i) + ".png");
                   saveImage(png.string(), img);
                   rasters.push_back(png.string());
                   sizes.emplace_back(img.width, img.height);
               }
               Transaction tx(s.undoStack(), "Enhance (" + std::to_string(res.walls.size()) + " wall(s))");
               for (const TemplateEntry& e : loaded) {
                   if (doc.templates().find(e.name())) throw InvalidArgumentError("enhance: the library already has a template named '" + e.name() + "'");
                   tx.add(std::make_unique<AddTemplate>(e));
               }
               std::vector<NodeId> roots;
               for (std::size_t i = 0; i < res.walls.size(); ++i) {
                   roots.push_back(lidar::appendWallFacade(tx, stem + " wall " + std::to_string(i), rasters[i], sizes[i].first, sizes[i].second, m,
                                                           res.walls[i].wall.frame, cloud->origin, res.walls[i].grid));
                   assignPlacements(tx, doc.facadeIndexOf(roots.back()), placements[i]);
               }
               // Sculpt from the document as it now is, before committing: a failure rolls everything back.
               reportActionProgress(0.80, "sculpting");
               sculptToFile(doc, a);
               reportActionProgress(1.0, "done");
               tx.commit();
               s.setSelection(roots);
           }});
}

}  // namespace fenestra
