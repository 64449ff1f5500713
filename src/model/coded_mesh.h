#pragma once
// Coded planar meshes (CPM, Peethambaran & Wang 2017, Section 4.3.1, Figs. 7–10 and 13): a 2-D
// template of the smallest repeating element of a façade (a window, a door, a balcony), a planar
// polygon mesh whose faces carry *face codes* that say how the face is sculpted into the coarse
// model: a sequence of `{±(depth/offset)dir}`.
//
// Template coordinates: metres in the wall plane, x to the right along the wall, y up; the template
// is drawn with one corner at the origin and its edges along the axes (the paper's convention), so
// placing it means translating it by the lower-left corner of its bounds.
//
// Face-code grammar (whitespace between tokens is allowed and ignored):
//     codes  := code { code }
//     code   := '{' op '(' number '/' number ')' dir '}'
//     op     := '+' | '-'            (union | difference; U+2212 MINUS SIGN is accepted as '-')
//     number := decimal, e.g. 0.5, .05, 2, 1e-2   (depth > 0, offset >= 0, metres)
//     dir    := '$' | '#' | 'u' | 'd' | 'l' | 'r'
// Directions are relative to the face being sculpted (the paper's Fig. 8), seen from the street:
//     '$' into the building (against the wall's outward normal), '#' out of it (along the normal),
//     'u' up (+Z), 'd' down, 'l' left and 'r' right along the wall (−x / +x of the template).
// So a window recess is `{-(0.5/0)$}` (cut 0.5 m into the wall), a balcony slab `{+(0.5/0)#}`, and the
// paper's balcony f2 = `{+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)$}` attaches a 0.5 m box, hollows it from
// the top leaving 0.05 m walls, and cuts 0.1 m into the wall behind it. The first code of a face
// must go along the face normal ('$' or '#'); later codes act on the sculptable faces the previous
// box created (Algorithm 1; which face is chosen is documented in algo/sculpt/sculpt_boxes.h).
//
// A face whose FIRST code is a difference along '$' is a *hole face*: the bounding box of the hole
// faces is what template fitting aligns with the boundary points (Section 4.3.2).
#include "model/geometry.h"

#include <string>
#include <string_view>
#include <vector>

namespace fenestra {

enum class SculptOp { Difference, Union };
enum class SculptDirection { Into, OutOf, Up, Down, Left, Right };  // $ # u d l r

char toSymbol(SculptDirection d);
char toSymbol(SculptOp op);

struct FaceCode {
    SculptOp op = SculptOp::Difference;
    double depth = 0.0;   // metres, > 0: extent of the box along `direction`
    double offset = 0.0;  // metres, >= 0: the box's other two dimensions shrink by this on every side
    SculptDirection direction = SculptDirection::Into;
    friend bool operator==(const FaceCode&, const FaceCode&) = default;
};

struct CodedFace {
    std::vector<int> vertices;     // indices into CodedPlanarMesh::vertices, counter-clockwise
    std::vector<FaceCode> codes;   // applied in order; empty = the face is not sculpted
    friend bool operator==(const CodedFace&, const CodedFace&) = default;
};

struct CodedPlanarMesh {
    std::string name;               // e.g. "T1"; the file stem when read from a file
    std::vector<Vec2> vertices;     // metres, template coordinates (see above)
    std::vector<CodedFace> faces;   // sculpted in this order

    /// Bounds of all vertices, all zero for a mesh without vertices (x0 = min x, y0 = min y, x1 = max x, y1 = max y in template metres).
    struct Bounds {
        double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        double width() const { return x1 - x0; }
        double height() const { return y1 - y0; }
        friend bool operator==(const Bounds&, const Bounds&) = default;
    };
    Bounds bounds() const;
    /// Bounds of the hole faces (first code '-' along '$'); bounds() when there is none.
    Bounds holeBounds() const;
    bool isHoleFace(std::size_t face) const;
    friend bool operator==(const CodedPlanarMesh&, const CodedPlanarMesh&) = default;
};

/// Parses a face-code string (grammar above). `source`, `line` and `column` (1-based, of text[0])
/// locate the text in its file for messages. Throws ParseError("SOURCE", "line L, column C", what was
/// expected) at the first offending character; also for depth <= 0, offset < 0 or a first code that
/// is not along '$'/'#'. An empty string (only whitespace) yields no codes.
std::vector<FaceCode> parseFaceCodes(std::string_view text, const std::string& source = "face code", int line = 1, int column = 1);

/// The canonical text of `codes` ("{-(0.5/0)$}{+(0.1/0.05)u}"): numbers with up to 6 significant
/// digits, no spaces. parseFaceCodes(formatFaceCodes(c)) == c for depths/offsets so representable.
std::string formatFaceCodes(const std::vector<FaceCode>& codes);

/// Checks a template: at least one face, every face >= 3 distinct valid vertex indices, non-zero
/// area, counter-clockwise (positive area), codes valid as for parseFaceCodes. `source` starts every
/// message. Throws InvalidArgumentError.
void validate(const CodedPlanarMesh& mesh, const std::string& source);

/// A rectangle template w × h with one face (vertices (0,0) (w,0) (w,h) (0,h)) and the given codes
/// (the templates of Table 1). Throws InvalidArgumentError for w or h not finite and > 0 or invalid codes.
CodedPlanarMesh rectangleTemplate(const std::string& name, double width, double height, const std::vector<FaceCode>& codes);

/// The same template scaled by (sx, sy) about the origin (codes unchanged) — the "scaled variants"
/// of Fig. 22. Throws InvalidArgumentError for sx or sy not finite and > 0.
CodedPlanarMesh scaledTemplate(const CodedPlanarMesh& mesh, double sx, double sy, const std::string& name);

}  // namespace fenestra
