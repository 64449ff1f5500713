#pragma once
// Loads the scan layers a project file names (ScanLayerRef, model/scan_layer.h): the model reads
// projects without touching point-cloud files, and whoever can read them (the studio) calls this.

#include "model/document.h"

#include <string>
#include <vector>

namespace fenestra {

/// Reads every pending reference of `doc` into a scan layer with its saved point states. A file
/// that cannot be read stays pending (and is saved back as it was); its error message is returned.
/// Does not touch the undo stack: this is part of opening the project.
std::vector<std::string> resolveScanLayers(Document& doc);

}  // namespace fenestra
