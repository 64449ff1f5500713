#pragma once
// The modeling-effort benchmark of Musialski et al. 2012, Section 5.1 / Fig. 9: a scripted expert
// models a façade photo through the action registry — the same actions a user clicks in the
// studio, counted by the document's OperationLog exactly as the status bar counts them — until
// every window of the ground truth above the ground floor is its own leaf with IoU >= 0.8, or it
// runs out of budget.
//
// The expert reads the truth only for what a person sees: where the windows are (their boxes,
// the rows and columns they form) and where the ground floor begins. Every split line goes
// through a user tool: `split at=` (a click with the split tool), a synchronized split over a
// sync-group, `autosplit` (the automatic split), `move-line` / `remove-line` for corrections.
//
// Modes (three of the paper's five; EB-I needs an edge-based parser, CGA is cb-manual restricted
// to identical elements):
//   manual         — splits by hand only: floors, then each window's sides, then corrections;
//   cb-manual      — adds selection, groups and sync-groups: floors with the same window columns
//                    form a sync-group, whose columns are split once for all of them;
//   cb-interactive — adds the automatic split: floors by autosplit, accepted and repaired (a line
//                    through a window moved or removed, missing lines split); floors that repeat
//                    selected by cluster id into a sync-group whose meta-image is split once
//                    automatically; the other floors by one autosplit of their selection.
// Each mode ends with the same correction loop a person does by hand (split or move lines at the
// windows still wrong); inside a sync-group a fix acts on every member when that leaves the
// windows better than fixing the one floor (the person sees where the synced line would land).
//
// Coordinates: façade units = image pixels, origin top-left, y down.

#include "model/geometry.h"
#include "model/image.h"

#include <string>
#include <vector>

namespace fenestra {

/// CMP class ids of a label map (the values loadLabelMap returns).
struct CmpClass {
    static constexpr int Background = 1;
    static constexpr int Window = 3;
    static constexpr int Door = 4;
    static constexpr int Balcony = 7;
    static constexpr int Shop = 12;
};

struct EffortTruth {
    int width = 0, height = 0;
    /// Windows above the ground floor: bounding boxes of the 4-connected window components, in
    /// reading order (rows top to bottom, left to right).
    std::vector<PixelRect> windows;
    /// Top of the ground floor: the highest top of a shop or of a door reaching the lowest 15 % of
    /// the image (doors higher up open onto balconies), or the image height when there is none;
    /// windows whose centre lies below it do not count.
    int groundFloorTop = 0;
};

/// Reads what a person sees in a label map. Components smaller than `minArea` pixels are noise
/// (a few stray annotation pixels). Throws InvalidArgumentError for an empty map.
EffortTruth effortTruthFromLabels(const ImageGray8& labels, int minArea = 40);

enum class EffortMode { Manual, CbManual, CbInteractive };

/// "manual", "cb-manual", "cb-interactive"; throws InvalidArgumentError otherwise.
EffortMode effortModeFromString(const std::string& name);
const char* toString(EffortMode mode);

struct EffortResult {
    EffortMode mode = EffortMode::Manual;
    int splitOps = 0, selectionOps = 0, attributeOps = 0;  ///< the document's OperationLog
    int undoOps = 0;  ///< undos (the expert repairs automatic splits instead of undoing them: 0)
    int shapes = 0;                                       ///< shapes in the final tree
    int windows = 0;                                      ///< truth windows above the ground floor
    int windowsMatched = 0;                               ///< windows that are their own leaf with IoU >= 0.8
    double windowIou = 0.0;                               ///< mean over windows of the IoU of their leaf (0 if none)
    bool done = false;                                    ///< every window matched within the budget
    double ms = 0.0;                                      ///< wall time of the whole session
    /// The session as an action script (docs/scripting.md), one line per counted gesture:
    /// `fenestra-cli run P.fenestra SCRIPT` replays it.
    std::vector<std::string> script;
};

/// Models the rectified photo at `imagePath` (same size as the truth) in `mode`. `opBudget` caps the
/// split + selection operations (0: 6 per window + 40). Throws IoError/ParseError for the image,
/// InvalidArgumentError when the image and the truth differ in size.
EffortResult runModelingEffort(const std::string& imagePath, const EffortTruth& truth, EffortMode mode, int opBudget = 0);

}  // namespace fenestra
