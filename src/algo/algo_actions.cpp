#include "algo/algo_actions.h"

#include "algo/photo/auto_split.h"
#include "algo/photo/facade_export.h"
#include "algo/lidar/lidar_actions.h"
#include "algo/photo/meta_image.h"
#include "algo/template_actions.h"
#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fenestra {
namespace {

AutoSplitMode modeFromString(const std::string& s) {
    if (s == "paper") return AutoSplitMode::Paper;
    if (s == "improved") return AutoSplitMode::Improved;
    if (s == "grid") return AutoSplitMode::Grid;
    throw InvalidArgumentError("mode=" + s + ": expected grid, paper or improved");
}

}  // namespace

AutoSplitParams autoSplitParamsFromArgs(const ActionArgs& a) {
    AutoSplitParams p = defaultAutoSplitParams(modeFromString(a.stringOr("mode", "grid")));
    p.k = a.integerOr("k", p.k);
    if (p.mode != AutoSplitMode::Grid && p.k < 1) throw InvalidArgumentError("k=" + std::to_string(p.k) + ": k must be >= 1");
    if (p.mode == AutoSplitMode::Grid && p.k < 0) throw InvalidArgumentError("k=" + std::to_string(p.k) + ": k must be >= 0 (0 = automatic)");
    p.lambda = a.numberOr("lambda", p.lambda);
    if (p.mode == AutoSplitMode::Grid) p.grid.lambda = p.lambda;
    return p;
}

namespace {

int median(std::vector<int> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

AutoSplitPlan planAutoSplit(const Session& session, ImageCache& images, std::vector<NodeId> targets, SplitDirection dir,
                            const AutoSplitParams& params) {
    const Document& doc = session.document();
    if (targets.empty()) throw InvalidStateError("nothing selected to auto-split");
    AutoSplitPlan plan;
    plan.revision = doc.revision();
    plan.sync = targets.size() == 1 && session.syncScope().syncGroup != kNoGroup;
    if (plan.sync) targets = correspondingShapes(doc, targets[0], session.syncScope());
    // All shapes of one meta-image come from one photo.
    const Facade& facade = doc.facadeOf(targets[0]);
    for (NodeId n : targets)
        if (doc.facadeIndexOf(n) != doc.facadeIndexOf(targets[0]))
            throw InvalidArgumentError("an automatic split over several shapes needs them all on one façade image");
    const auto image = images.get(facade.imagePath);
    if (image->width != facade.imageWidth || image->height != facade.imageHeight)
        throw InvalidStateError(facade.imagePath + ": image is " + std::to_string(image->width) + "x" + std::to_string(image->height) +
                                " but the project expects " + std::to_string(facade.imageWidth) + "x" + std::to_string(facade.imageHeight));
    std::vector<PixelRect> regions;
    for (NodeId n : targets) {
        const PixelRect pr = pixelRectOf(doc.tree().shape(n).rect, image->width, image->height);
        if (pr.w < 3 || pr.h < 3) throw InvalidArgumentError("shape " + doc.pathOf(n) + " is too small to split automatically");
        regions.push_back(pr);
    }
    plan.targets = targets;

    auto addOptions = [&](const SplitResult& res, auto&& position) {
        for (const SplitAlternative& alt : res.alternatives) {
            AutoSplitPlan::Option o;
            o.k = std::max(1, alt.k);
            o.score = alt.score;
            o.description = alt.description;
            for (std::size_t i = 0; i < targets.size(); ++i) {
                const RegionSplit& rs = alt.regions[plan.sync && targets.size() > 1 ? 0 : i];
                AutoSplitApplication a{targets[i], dir, {}, rs.segmentLabels};
                for (int s : rs.splits) a.positions.push_back(position(i, s));
                for (int l : rs.segmentLabels) o.k = std::max(o.k, l + 1);
                o.lines += static_cast<int>(a.positions.size());
                o.apps.push_back(std::move(a));
            }
            plan.options.push_back(std::move(o));
        }
    };
    if (plan.sync && targets.size() > 1) {
        std::vector<int> ws, hs;
        for (const PixelRect& r : regions) {
            ws.push_back(r.w);
            hs.push_back(r.h);
        }
        const ImageRgb8 mean = averageRegions(*image, regions, median(ws), median(hs));
        const PixelRect whole{0, 0, mean.width, mean.height};
        const SplitResult res = autoSplit(mean, std::span<const PixelRect>(&whole, 1), dir, params);
        const double extent = dir == SplitDirection::Horizontal ? mean.height : mean.width;
        addOptions(res, [&](std::size_t i, int s) {
            const Rect& r = doc.tree().shape(targets[i]).rect;
            return r.start(dir) + (s / extent) * r.extent(dir);
        });
    } else {
        const SplitResult res = autoSplit(*image, regions, dir, params);
        addOptions(res, [](std::size_t, int s) { return static_cast<double>(s); });
    }
    return plan;
}

int applyAutoSplitPlan(Session& session, const AutoSplitPlan& plan, int option) {
    if (option < 0 || option >= static_cast<int>(plan.options.size()))
        throw InvalidArgumentError("auto-split option " + std::to_string(option) + " does not exist (" +
                                   std::to_string(plan.options.size()) + " ranked)");
    if (session.document().revision() != plan.revision)
        throw InvalidStateError("the document changed since the auto-split was previewed; run it again");
    const AutoSplitPlan::Option& o = plan.options[static_cast<std::size_t>(option)];
    if (o.lines == 0) return 0;
    applyAutoSplit(session.undoStack(), o.apps, o.k, plan.sync ? "Sync auto-split" : "Auto-split");
    return o.lines;
}

int autoSplitShapes(Session& session, ImageCache& images, std::vector<NodeId> targets, SplitDirection dir, const AutoSplitParams& params) {
    return applyAutoSplitPlan(session, planAutoSplit(session, images, std::move(targets), dir, params), 0);
}

void registerAlgoActions(ActionRegistry& r, std::shared_ptr<ImageCache> images) {
    r.add({"open-image", "Open image", "open-image PATH [name=N] [metres-per-pixel=M]",
           "Adds a façade for a rectified photo (PNG, JPEG, TIFF…); its root shape covers the image.", "Ctrl+I", OpCategory::None, nullptr,
           [images](Session& s, const ActionArgs& a) {
               const std::string path = std::filesystem::absolute(a.filePath(a.word(0, "image path"))).lexically_normal().string();
               const auto image = images->get(path);
               Facade f;
               f.name = a.stringOr("name", std::filesystem::path(path).stem().string());
               f.imagePath = path;
               f.imageWidth = image->width;
               f.imageHeight = image->height;
               f.metresPerUnit = a.numberOr("metres-per-pixel", f.metresPerUnit);
               if (!(f.metresPerUnit > 0)) throw InvalidArgumentError("metres-per-pixel must be positive");
               s.setSelection({addFacade(s.undoStack(), f)});
           }});
    r.add({"autosplit", "Automatic split", "autosplit [SHAPE…] dir=h|v [k=K] [lambda=L] [mode=grid|paper|improved] [option=I]",
           "Splits the given/selected shapes where their window rows (h) or window columns (v) begin and end (mode grid, k automatic; "
           "paper/improved: clusters rows into k kinds); several shapes form a meta-image. option=I applies the I-th ranked alternative (0 = best).",
           "", OpCategory::Split, [](const Session& s) { return !s.document().facades().empty(); },
           [images](Session& s, const ActionArgs& a) {
               const AutoSplitParams p = autoSplitParamsFromArgs(a);
               const AutoSplitPlan plan = planAutoSplit(s, *images, a.shapesOrSelection(s), a.direction(), p);
               const int option = a.integerOr("option", 0);
               if (option < 0 || option >= static_cast<int>(plan.options.size()))
                   throw InvalidArgumentError("option=" + std::to_string(option) + ": only " + std::to_string(plan.options.size()) +
                                              " ranked alternative(s)");
               applyAutoSplitPlan(s, plan, option);
           }});
    r.add({"export-obj", "Export model (OBJ, glTF)", "export-obj PATH.obj|PATH.glb",
           "Writes the 2.5-D model (leaves extruded by depth, textured with the photo): .obj as OBJ + MTL, .glb as glTF binary with the image embedded.",
           "Ctrl+E", OpCategory::None, nullptr,
           [](Session& s, const ActionArgs& a) { exportFacadeModel(s.document(), a.filePath(a.word(0, "model path (.obj or .glb)"))); }});
    r.add({"export-labels", "Export label map", "export-labels PATH [facade=F]", "Writes the per-pixel semantic class of the leaves as a PNG.", "",
           OpCategory::None, nullptr,
           [](Session& s, const ActionArgs& a) { exportLabelMap(s.document(), a.integerOr("facade", 0), a.filePath(a.word(0, "PNG path"))); }});
}

ActionRegistry makeStandardActions(std::shared_ptr<ImageCache> images) {
    ActionRegistry r;
    registerModelActions(r);
    registerAlgoActions(r, std::move(images));
    lidar::registerLidarActions(r);
    registerTemplateActions(r);  // template library, fitting, sculpting (issue 6)
    return r;
}

}  // namespace fenestra
