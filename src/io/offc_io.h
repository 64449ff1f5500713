#pragma once
// .offc: coded planar meshes (templates) in the extended OFF format of Peethambaran & Wang 2017,
// Fig. 13. Plain text, one record per line:
//
//     OFFC
//     # whole-line comments start with '#' (after optional blanks); blank lines are skipped
//     V F E                       vertex, face and edge counts (E is informational, any value >= 0)
//     x y z                       V lines, template metres; z must be 0 ("x y" is accepted too)
//     n i0 i1 … i(n-1) CODES      F lines, counter-clockwise vertex indices (0-based) and the face
//                                 codes (model/coded_mesh.h), quoted "…" or bare; may be empty
//
// The counts may also follow "OFFC" on its first line. '#' is a direction symbol inside face codes,
// so only whole lines are comments: "4 0 1 2 3 {-(0.5/0)#}" is a face with a code, not a comment.
#include "model/coded_mesh.h"

#include <string>
#include <string_view>

namespace fenestra {

/// Reads a template; its name is the file's stem. Throws IoError (missing/unreadable file) and
/// ParseError naming the file, line and column (for a bad face code the column of the offending
/// character inside the line) for malformed, truncated or invalid content (face with a bad
/// index, clockwise or degenerate face, z != 0, non-finite coordinate, content after the last face).
CodedPlanarMesh readCodedMesh(const std::string& path);

/// The same for text already in memory; `source` names it in messages and `name` becomes
/// the mesh's name.
CodedPlanarMesh parseCodedMesh(std::string_view text, const std::string& source, const std::string& name);

/// The .offc text of `mesh`: a comment with its name, counts with E = the number of distinct
/// undirected edges, "x y 0" with shortest round-trip numbers, face codes quoted and canonical
/// (formatFaceCodes). Throws InvalidArgumentError when validate(mesh) fails.
std::string formatCodedMesh(const CodedPlanarMesh& mesh);

/// Writes formatCodedMesh(mesh) atomically. Throws InvalidArgumentError (invalid mesh) or IoError.
void writeCodedMesh(const std::string& path, const CodedPlanarMesh& mesh);

}  // namespace fenestra
