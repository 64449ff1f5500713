#pragma once
// Sets the rigid transform of a scan layer (ScanLayer::transform, world → world, metres): the
// registration of a scan onto the coarse model by ICP or by hand (issue 5: "optional registration
// of scan to mesh … both undoable"). Records the old transform on execute; undo restores it
// exactly (the matrix is copied, never recomputed).

#include "model/command.h"
#include "model/scan_layer.h"

#include <glm/glm.hpp>

#include <string>

namespace fenestra {

class SetScanTransform : public Command {
public:
    SetScanTransform(ScanLayerId layer, const glm::dmat4& transform, std::string label);
    /// Throws InvalidArgumentError for an unknown layer or a matrix with a non-finite entry or a
    /// last row other than (0, 0, 0, 1); InvalidStateError when the layer already has exactly this
    /// transform (a gesture that changes nothing leaves no undo step).
    void execute(Document& doc) override;
    void undo(Document& doc) override;
    std::string label() const override { return m_label; }
    const glm::dmat4& oldTransform() const { return m_old; }
    const glm::dmat4& newTransform() const { return m_new; }

private:
    ScanLayerId m_layer;
    glm::dmat4 m_new;
    glm::dmat4 m_old{1.0};
    std::string m_label;
};

/// A rigid move in world coordinates: rotation by `yawDegrees` about the vertical axis through
/// `pivot`, then translation by `delta` (metres). What scan-nudge composes onto a layer's transform.
glm::dmat4 yawAndTranslate(double yawDegrees, const glm::dvec3& delta, const glm::dvec3& pivot);

}  // namespace fenestra
