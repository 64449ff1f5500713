#pragma once
// The scan viewer's camera (no GL): orbit, pan, zoom, fly, presets and fit, in double precision
// world coordinates (metres, z up). Matrices are produced relative to a render origin so the
// float values sent to GL stay small (see scan_renderer.h).
//
// Angles: yaw 0 looks along +y (at the front wall of a synthetic building, which faces -y), yaw
// grows clockwise seen from above; pitch 0 is horizontal, negative looks down. Clamped to ±89.9°.

#include <glm/glm.hpp>

namespace fenestra::render {

struct ScanCamera {
    glm::dvec3 target{0.0};
    double yaw = 0.0;        // radians
    double pitch = -0.3;     // radians
    double distance = 20.0;  // metres from eye to target
    double fovYDegrees = 45.0;
    double sceneRadius = 10.0;  // for the near/far planes

    glm::dvec3 forward() const;
    glm::dvec3 right() const;
    glm::dvec3 up() const;
    glm::dvec3 eye() const { return target - forward() * distance; }

    glm::dmat4 view(const glm::dvec3& renderOrigin) const;
    glm::dmat4 projection(double aspect) const;
    double nearPlane() const;
    double farPlane() const;

    /// Radians; pitch is clamped.
    void orbit(double dYaw, double dPitch);
    /// Moves the target by a mouse drag of (dx, dy) pixels in a view `viewHeight` pixels high, so
    /// the point under the cursor follows it at the target's depth.
    void pan(double dx, double dy, double viewHeight);
    /// distance *= factor (factor < 1 zooms in), bounded to [1 mm, 100 km].
    void zoom(double factor);
    /// Moves eye and target together: along forward, right and world up (metres).
    void fly(double forwardMetres, double rightMetres, double upMetres);

    /// Looks straight down at the box's centre, the whole box in view.
    void presetTop(const glm::dvec3& min, const glm::dvec3& max);
    /// Looks at a wall from outside: `outwardNormal` (horizontal part used) points out of the
    /// wall, `center` is the wall centre, `extent` its larger dimension.
    void presetFront(const glm::dvec3& center, const glm::dvec3& outwardNormal, double extent);
    /// Keeps the direction, centres the box and sets the distance so its bounding sphere fits.
    void fit(const glm::dvec3& min, const glm::dvec3& max);
};

}  // namespace fenestra::render
