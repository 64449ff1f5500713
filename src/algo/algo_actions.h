#pragma once
// Actions that need images or algorithms, registered beside the model's own
// (model/actions/action_registry.h):
//   open-image PATH [name=N] [metres-per-pixel=M]   add a façade for a photo
//   autosplit [SHAPE…] dir=h|v [k=2] [lambda=L] [mode=paper|improved]
//   export-obj PATH                                 2.5-D OBJ + MTL (facade_export.h)
//   export-labels PATH [facade=F]                   label map PNG

#include "algo/photo/auto_split.h"
#include "algo/image_cache.h"
#include "model/actions/action_registry.h"

#include <memory>

namespace fenestra {

void registerAlgoActions(ActionRegistry& registry, std::shared_ptr<ImageCache> images);

/// Model actions + algorithm actions with a fresh image cache: what the CLI and the studio use.
ActionRegistry makeStandardActions(std::shared_ptr<ImageCache> images = std::make_shared<ImageCache>());

/// Auto-splits `targets` of `session` as one undoable step, as the autosplit action does: one
/// shape in the active sync-group → the members' averaged meta-image, the same relative split for
/// all (the group stays in sync); several shapes → one meta-image, each shape its own DP chain,
/// shared cluster ids. Returns the number of split lines added. Throws InvalidArgumentError /
/// InvalidStateError / IoError (image missing) with the document unchanged.
int autoSplitShapes(Session& session, ImageCache& images, std::vector<NodeId> targets, SplitDirection dir, const AutoSplitParams& params);

}  // namespace fenestra
