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
    throw InvalidArgumentError("mode=" + s + ": expected paper or improved");
}

int median(std::vector<int> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

int autoSplitShapes(Session& session, ImageCache& images, std::vector<NodeId> targets, SplitDirection dir, const AutoSplitParams& params) {
    Document& doc = session.document();
    if (targets.empty()) throw InvalidStateError("nothing selected to auto-split");
    const bool sync = targets.size() == 1 && session.syncScope().syncGroup != kNoGroup;
    if (sync) targets = correspondingShapes(doc, targets[0], session.syncScope());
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
        if (pr.w < 2 || pr.h < 2) throw InvalidArgumentError("shape " + doc.pathOf(n) + " is too small to split automatically");
        regions.push_back(pr);
    }

    std::vector<AutoSplitApplication> apps;
    int lines = 0;
    if (sync && targets.size() > 1) {
        std::vector<int> ws, hs;
        for (const PixelRect& r : regions) {
            ws.push_back(r.w);
            hs.push_back(r.h);
        }
        const ImageRgb8 mean = averageRegions(*image, regions, median(ws), median(hs));
        const PixelRect whole{0, 0, mean.width, mean.height};
        const SplitResult res = autoSplit(mean, std::span<const PixelRect>(&whole, 1), dir, params);
        const double extent = dir == SplitDirection::Horizontal ? mean.height : mean.width;
        for (NodeId n : targets) {
            const Rect& r = doc.tree().shape(n).rect;
            AutoSplitApplication a{n, dir, {}, res.regions[0].segmentLabels};
            for (int s : res.regions[0].splits) a.positions.push_back(r.start(dir) + (s / extent) * r.extent(dir));
            lines += static_cast<int>(a.positions.size());
            apps.push_back(std::move(a));
        }
    } else {
        const SplitResult res = autoSplit(*image, regions, dir, params);
        for (std::size_t i = 0; i < targets.size(); ++i) {
            AutoSplitApplication a{targets[i], dir, {}, res.regions[i].segmentLabels};
            for (int s : res.regions[i].splits) a.positions.push_back(s);
            lines += static_cast<int>(a.positions.size());
            apps.push_back(std::move(a));
        }
    }
    if (lines == 0) return 0;
    applyAutoSplit(session.undoStack(), apps, params.k, sync ? "Sync auto-split" : "Auto-split");
    return lines;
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
    r.add({"autosplit", "Automatic split", "autosplit [SHAPE…] dir=h|v [k=2] [lambda=L] [mode=paper|improved]",
           "Clusters the rows (h) or columns (v) of the given/selected shapes into k kinds and splits where the kind changes; several shapes form a meta-image.",
           "A", OpCategory::Split, [](const Session& s) { return !s.document().facades().empty(); },
           [images](Session& s, const ActionArgs& a) {
               AutoSplitParams p = defaultAutoSplitParams(modeFromString(a.stringOr("mode", "improved")));
               p.k = a.integerOr("k", p.k);
               p.lambda = a.numberOr("lambda", p.lambda);
               autoSplitShapes(s, *images, a.shapesOrSelection(s), a.direction(), p);
           }});
    r.add({"export-obj", "Export OBJ", "export-obj PATH", "Writes the 2.5-D model (leaves extruded by depth, textured) as OBJ + MTL.", "Ctrl+E",
           OpCategory::None, nullptr, [](Session& s, const ActionArgs& a) { exportObj(s.document(), a.filePath(a.word(0, "OBJ path"))); }});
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
