#pragma once
// The document's template library: named coded planar meshes (Peethambaran & Wang 2017, Section
// 4.3.1; model/coded_mesh.h) that shapes refer to by name through Attributes::templateAssignment.
// Embedded in the project file, so a project is self-contained (docs/project-format.md).
//
// Names are unique and non-empty; an entry's name is its mesh's name. Only commands
// (commands/template_commands.h) change the library of a document.

#include "model/coded_mesh.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

struct TemplateEntry {
    CodedPlanarMesh mesh;  // mesh.name is the entry's name
    /// Depth scale of every placement of this template (the library's "weight" slider), finite, > 0;
    /// multiplies TemplateAssignment::weight.
    double weight = 1.0;
    const std::string& name() const { return mesh.name; }
    friend bool operator==(const TemplateEntry&, const TemplateEntry&) = default;
};

/// Throws InvalidArgumentError naming the entry when its name is empty, its weight is not finite
/// and positive, or its mesh fails validate() (coded_mesh.h).
void validateEntry(const TemplateEntry& entry);

class TemplateLibrary {
public:
    const std::vector<TemplateEntry>& all() const { return m_entries; }
    std::size_t size() const { return m_entries.size(); }
    bool empty() const { return m_entries.empty(); }

    const TemplateEntry* find(const std::string& name) const;
    /// Throws InvalidArgumentError ("no template named 'X' in the library").
    const TemplateEntry& get(const std::string& name) const;
    /// Index of the entry, -1 if there is none.
    int indexOf(const std::string& name) const;

    // ---- mutating primitives (commands only) ------------------------------------------------
    /// Inserts at `position` (clamped to size()). Throws InvalidArgumentError for a duplicate name
    /// or an entry validateEntry refuses.
    void insert(TemplateEntry entry, std::size_t position);
    /// Removes and returns the entry; `position` receives its index. Throws InvalidArgumentError.
    TemplateEntry remove(const std::string& name, std::size_t* position = nullptr);
    /// Replaces the entry named `name` by `entry` (which may carry another name, if that is free).
    /// Returns the old entry. Throws InvalidArgumentError.
    TemplateEntry replace(const std::string& name, TemplateEntry entry);

    /// Incremented by every change, for caches (the studio's previews).
    std::uint64_t version() const { return m_version; }

private:
    std::vector<TemplateEntry> m_entries;
    std::uint64_t m_version = 0;
};

}  // namespace fenestra
