#pragma once
// Actions that need images or algorithms, registered beside the model's own
// (model/actions/action_registry.h):
//   open-image PATH [name=N] [metres-per-pixel=M]   add a façade for a photo
//   autosplit [SHAPE…] dir=h|v [k=K] [lambda=L] [mode=grid|paper|improved] [option=I]
//   export-obj PATH                                 2.5-D OBJ + MTL (facade_export.h)
//   export-labels PATH [facade=F]                   label map PNG

#include "algo/photo/auto_split.h"
#include "algo/image_cache.h"
#include "model/actions/action_registry.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fenestra {

void registerAlgoActions(ActionRegistry& registry, std::shared_ptr<ImageCache> images);

/// Model actions + algorithm actions with a fresh image cache: what the CLI and the studio use.
ActionRegistry makeStandardActions(std::shared_ptr<ImageCache> images = std::make_shared<ImageCache>());

/// Auto-split parameters from action arguments (mode=grid|paper|improved, default grid; k, lambda):
/// the mode's defaults, overridden. Throws InvalidArgumentError for an unknown mode or a bad k.
AutoSplitParams autoSplitParamsFromArgs(const ActionArgs& args);

/// Auto-splits `targets` of `session` as one undoable step, as the autosplit action does: one
/// shape in the active sync-group → the members' averaged meta-image, the same relative split for
/// all (the group stays in sync); several shapes → one meta-image, each shape its own DP chain,
/// shared cluster ids. Returns the number of split lines added. Throws InvalidArgumentError /
/// InvalidStateError / IoError (image missing) with the document unchanged.
int autoSplitShapes(Session& session, ImageCache& images, std::vector<NodeId> targets, SplitDirection dir, const AutoSplitParams& params);

/// The ranked candidate splits of an automatic split, computed without touching the document
/// (the studio previews them and cycles through them before one is applied).
struct AutoSplitPlan {
    struct Option {
        std::vector<AutoSplitApplication> apps;  ///< one per target shape, in façade units
        int k = 0;                               ///< cluster ids the option uses (labels < k)
        int lines = 0;                           ///< split lines it adds
        double score = 0.0;                      ///< autoSplit's score (lower = better)
        std::string description;
    };
    std::vector<NodeId> targets;   ///< the shapes split (a sync-group's members when sync)
    bool sync = false;
    std::uint64_t revision = 0;    ///< Document::revision() the plan was computed for
    std::vector<Option> options;   ///< best first; at least one
};

/// What autoSplitShapes would do, for every alternative autoSplit ranks (SplitResult::alternatives).
/// Throws like autoSplitShapes; never changes the document.
AutoSplitPlan planAutoSplit(const Session& session, ImageCache& images, std::vector<NodeId> targets, SplitDirection dir,
                            const AutoSplitParams& params);

/// Applies plan.options[option] as one undoable step and returns the split lines added (0: nothing
/// is applied, no undo step). Throws InvalidArgumentError for an option out of range and
/// InvalidStateError when the document changed since the plan was made (revision differs).
int applyAutoSplitPlan(Session& session, const AutoSplitPlan& plan, int option);

}  // namespace fenestra
