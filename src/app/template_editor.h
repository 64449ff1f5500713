#pragma once
// The template editor's working copy (issue 6, Peethambaran & Wang 2017 Section 4.3.1): a coded
// planar mesh being edited in the studio, kept apart from the document until Apply (which replaces
// the library entry through an action, one undo step). No ImGui here: the window that edits a
// draft is in template_panels.cpp; this part is unit-tested.
//
// Coordinates are template metres (model/coded_mesh.h: x right, y up, one corner at the origin).
// Each face's code string is kept exactly as typed; parse() re-reads it and records where the first
// error is (1-based column in that string), so the editor can mark it while the user types.

#include "model/coded_mesh.h"

#include <optional>
#include <string>
#include <vector>

namespace fenestra {

struct FaceCodeStatus {
    bool ok = true;
    std::string message;  // parseFaceCodes' message when !ok
    int column = 0;       // 1-based column of the offending character in the face's text, 0 if unknown
};

class TemplateDraft {
public:
    TemplateDraft() = default;
    /// A draft of `mesh`; `libraryName` is the entry Apply replaces (empty: a new template).
    explicit TemplateDraft(const CodedPlanarMesh& mesh, std::string libraryName = {});

    CodedPlanarMesh& mesh() { return m_mesh; }
    const CodedPlanarMesh& mesh() const { return m_mesh; }
    const std::string& libraryName() const { return m_libraryName; }
    void setLibraryName(std::string n) { m_libraryName = std::move(n); }

    /// The code text of face `i` as typed; setCodeText re-parses it (the face's codes change only
    /// when the text parses).
    const std::string& codeText(std::size_t face) const { return m_codeText.at(face); }
    FaceCodeStatus setCodeText(std::size_t face, const std::string& text);
    const FaceCodeStatus& status(std::size_t face) const { return m_status.at(face); }

    /// Moves vertex `i` (template metres). Throws InvalidArgumentError for a bad index or a
    /// non-finite coordinate.
    void setVertex(std::size_t i, Vec2 p);

    /// Appends a rectangle face [x, x+w] × [y, y+h] (4 new vertices, counter-clockwise) with the
    /// given code text. Throws InvalidArgumentError for w or h <= 0 or non-finite values.
    void addRectangle(double x, double y, double w, double h, const std::string& codes = "{-(0.5/0)$}");
    /// Appends an arch: the rectangle [x, x+w] × [y, y+h] topped by a half circle of diameter w,
    /// approximated by `segments` straight edges (>= 2), as ONE polygon face of 4 + segments - 1
    /// vertices, counter-clockwise. Total height h + w/2. Throws InvalidArgumentError.
    void addArch(double x, double y, double w, double h, int segments, const std::string& codes = "{-(0.5/0)$}");
    /// Removes face `i` and the vertices no other face uses.
    void removeFace(std::size_t i);

    /// Scales about the bounds' lower-left corner so the bounds become `width` × `height`, then
    /// moves that corner to the origin. Throws InvalidArgumentError for non-positive sizes or an
    /// empty (zero-area) template.
    void scaleTo(double width, double height);

    /// Everything Apply needs: every face's code parses and validate() (coded_mesh.h) accepts the
    /// mesh. Returns the first problem ("face 2: …"), or nothing when the draft is valid.
    std::optional<std::string> problem() const;
    /// The edited template, named `name` (the draft's own name when empty). Throws
    /// InvalidArgumentError with problem()'s text when the draft is not valid.
    CodedPlanarMesh result(const std::string& name = {}) const;

private:
    FaceCodeStatus parse(std::size_t face);
    CodedPlanarMesh m_mesh;
    std::string m_libraryName;
    std::vector<std::string> m_codeText;
    std::vector<FaceCodeStatus> m_status;
};

/// The column ("column N") named in a parse error message, 0 if there is none.
int errorColumn(const std::string& message);

}  // namespace fenestra
