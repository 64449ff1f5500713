#include "model/template_library.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>

namespace fenestra {

void validateEntry(const TemplateEntry& e) {
    if (e.name().empty()) throw InvalidArgumentError("a template needs a name");
    if (!std::isfinite(e.weight) || !(e.weight > 0.0))
        throw InvalidArgumentError("template '" + e.name() + "': weight must be a positive number");
    validate(e.mesh, "template '" + e.name() + "'");
}

const TemplateEntry* TemplateLibrary::find(const std::string& name) const {
    for (const TemplateEntry& e : m_entries)
        if (e.name() == name) return &e;
    return nullptr;
}

const TemplateEntry& TemplateLibrary::get(const std::string& name) const {
    if (const TemplateEntry* e = find(name)) return *e;
    throw InvalidArgumentError("no template named '" + name + "' in the library");
}

int TemplateLibrary::indexOf(const std::string& name) const {
    for (std::size_t i = 0; i < m_entries.size(); ++i)
        if (m_entries[i].name() == name) return static_cast<int>(i);
    return -1;
}

void TemplateLibrary::insert(TemplateEntry entry, std::size_t position) {
    validateEntry(entry);
    if (find(entry.name())) throw InvalidArgumentError("the library already has a template named '" + entry.name() + "'");
    position = std::min(position, m_entries.size());
    m_entries.insert(m_entries.begin() + static_cast<long>(position), std::move(entry));
    ++m_version;
}

TemplateEntry TemplateLibrary::remove(const std::string& name, std::size_t* position) {
    const int i = indexOf(name);
    if (i < 0) throw InvalidArgumentError("no template named '" + name + "' in the library");
    TemplateEntry e = std::move(m_entries[static_cast<std::size_t>(i)]);
    m_entries.erase(m_entries.begin() + i);
    if (position) *position = static_cast<std::size_t>(i);
    ++m_version;
    return e;
}

TemplateEntry TemplateLibrary::replace(const std::string& name, TemplateEntry entry) {
    const int i = indexOf(name);
    if (i < 0) throw InvalidArgumentError("no template named '" + name + "' in the library");
    validateEntry(entry);
    if (entry.name() != name && find(entry.name()))
        throw InvalidArgumentError("the library already has a template named '" + entry.name() + "'");
    TemplateEntry old = std::move(m_entries[static_cast<std::size_t>(i)]);
    m_entries[static_cast<std::size_t>(i)] = std::move(entry);
    ++m_version;
    return old;
}

}  // namespace fenestra
