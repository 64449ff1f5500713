#include "model/commands/scan_transform.h"

#include "model/error.h"

#include <cmath>

namespace fenestra {

SetScanTransform::SetScanTransform(ScanLayerId layer, const glm::dmat4& transform, std::string label)
    : m_layer(layer), m_new(transform), m_label(std::move(label)) {}

void SetScanTransform::execute(Document& doc) {
    ScanLayer& l = doc.scans().edit(m_layer);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m_new[c][r])) throw InvalidArgumentError("scan layer '" + l.name + "': the transform has a non-finite entry");
    if (m_new[0][3] != 0.0 || m_new[1][3] != 0.0 || m_new[2][3] != 0.0 || m_new[3][3] != 1.0)
        throw InvalidArgumentError("scan layer '" + l.name + "': the transform's last row must be 0 0 0 1");
    if (l.transform == m_new) throw InvalidStateError("scan layer '" + l.name + "' already has this transform");
    m_old = l.transform;
    l.transform = m_new;
    ++l.transformVersion;
}

void SetScanTransform::undo(Document& doc) {
    ScanLayer& l = doc.scans().edit(m_layer);
    l.transform = m_old;
    ++l.transformVersion;
}

glm::dmat4 yawAndTranslate(double yawDegrees, const glm::dvec3& delta, const glm::dvec3& pivot) {
    const double a = yawDegrees * 3.14159265358979323846 / 180.0;
    const double c = std::cos(a), s = std::sin(a);
    glm::dmat4 m(1.0);
    m[0][0] = c;
    m[0][1] = s;
    m[1][0] = -s;
    m[1][1] = c;
    // p' = R (p − pivot) + pivot + delta
    const glm::dvec3 rp(c * pivot.x - s * pivot.y, s * pivot.x + c * pivot.y, pivot.z);
    m[3] = glm::dvec4(pivot - rp + delta, 1.0);
    return m;
}

}  // namespace fenestra
