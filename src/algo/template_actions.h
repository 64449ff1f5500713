#pragma once
// User actions of issue 6 (Peethambaran & Wang 2017, Sections 4.3–4.4) on the document's template
// library, the templates placed on tiles, and the sculpted model (docs/scripting.md lists them):
//   template-load PATH [name=N] [replace=0|1]      a .offc template into the library
//   template-remove NAME [clear=0|1]                refused while tiles use it, unless clear=1
//   template-rename NAME NEW
//   template-weight NAME W                          the library entry's depth weight
//   template-assign [SHAPE…] template=NAME|none [offset=X,Y] [weight=W]   sync-aware
//   template-shape-weight [SHAPE…] weight=W         the placements' own weight, sync-aware
//   fit-templates [facade=I] [scan=LAYER] [lambda=L] [regularise=0|1]
//   sculpt out=PATH [exact=1] [mesh=LAYER|none] [scan=LAYER]
//   enhance out=PATH [scan=] [mesh=] [walls=K] [h=] [w=] [alpha=] [exact=1]
// Each is ONE undo step (sculpt changes nothing in the document).
//
// File access: the algo layer does not link fenestra_io, so reading .offc files and writing meshes go
// through TemplateFileIo, which a front end linking io installs once at start-up (fenestra-cli does in
// cmd_enhance.cpp; the studio and tests call installTemplateFileIo with readCodedMesh / writeMesh).

#include "model/actions/action_registry.h"
#include "model/coded_mesh.h"
#include "model/mesh.h"

#include <functional>
#include <string>

namespace fenestra {

struct TemplateFileIo {
    std::function<CodedPlanarMesh(const std::string& path)> readTemplate;          // .offc (io/offc_io.h readCodedMesh)
    /// The sculpted model, by extension (io/scan_layer_io.h writeDetailedModel): a mesh, or a city
    /// model keeping the tile of `coarseSource` ("TILE#ID") or made of one building over `coarse`.
    std::function<void(const std::string& path, const Mesh& detailed, const std::string& coarseSource, const Mesh& coarse)> writeModel;
};

/// Sets the process-wide file access of the template actions (call before running them).
void installTemplateFileIo(TemplateFileIo io);
/// The installed access; throws UnsupportedError naming `what` when none is installed.
const TemplateFileIo& templateFileIo(const std::string& what);

/// Registers the actions above (makeStandardActions does).
void registerTemplateActions(ActionRegistry& registry);

}  // namespace fenestra
