#pragma once
// Atomic file writes: the content goes to a temporary file beside the target, is flushed, and is
// renamed over the target, so a crash or a full disk never leaves a half-written project or export.

#include <string>
#include <string_view>

namespace fenestra {

/// Throws IoError (naming `path`) if the temporary file cannot be written or renamed.
void writeFileAtomically(const std::string& path, std::string_view content);

/// Reads a whole file. Throws IoError if it cannot be opened or read.
std::string readFile(const std::string& path);

}  // namespace fenestra
