#pragma once
// Project files: the whole document as versioned JSON (docs/project-format.md).
//
//  - Image paths are stored relative to the project file's folder and resolved against it on load.
//  - save is atomic (write to a temporary file, then rename).
//  - load validates everything (types, ranges, children tiling their parent, unique ids, group
//    members, sync-group topology) and builds a NEW document, so a bad file never touches the one
//    that is open.

#include "model/document.h"

#include <nlohmann/json_fwd.hpp>

#include <memory>
#include <string>

namespace fenestra {

/// 1: façades, shape trees, groups, scan layers. 2: + the template library ("templates") and the
/// template assignments of shapes. Version 1 files load unchanged; a build that only reads 1
/// refuses a version 2 file instead of silently dropping its templates on the next save.
constexpr int kProjectFormatVersion = 2;

/// Throws IoError if the file cannot be written, InvalidStateError (nothing written) if a scan layer
/// has no source file (generated in memory: the file could not name it).
void saveProject(const Document& doc, const std::string& path);

/// Throws IoError (unreadable), ParseError (malformed: names the JSON location and the problem),
/// UnsupportedError (written by a newer Fenestra).
std::unique_ptr<Document> loadProject(const std::string& path);

/// The same, in memory. `baseDir` resolves relative image paths; `path` is only used in messages.
nlohmann::json documentToJson(const Document& doc, const std::string& baseDir);
std::unique_ptr<Document> documentFromJson(const nlohmann::json& j, const std::string& baseDir, const std::string& path);

/// A canonical text of the document's content (shapes, groups, façades; no counters, no log),
/// equal for equal documents — what "undo gives back the initial document" compares.
std::string canonicalDump(const Document& doc);

}  // namespace fenestra
