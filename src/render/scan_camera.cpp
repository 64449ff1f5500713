#include "render/scan_camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace fenestra::render {

namespace {
constexpr double kMaxPitch = 89.9 * 3.14159265358979323846 / 180.0;
}

glm::dvec3 ScanCamera::forward() const {
    return {std::sin(yaw) * std::cos(pitch), std::cos(yaw) * std::cos(pitch), std::sin(pitch)};
}
glm::dvec3 ScanCamera::right() const { return {std::cos(yaw), -std::sin(yaw), 0.0}; }
glm::dvec3 ScanCamera::up() const { return glm::cross(right(), forward()); }

glm::dmat4 ScanCamera::view(const glm::dvec3& renderOrigin) const {
    return glm::lookAt(eye() - renderOrigin, target - renderOrigin, up());
}

double ScanCamera::nearPlane() const { return std::max(1e-3, std::min(distance * 0.01, 0.5)); }
double ScanCamera::farPlane() const { return distance + 4.0 * std::max(sceneRadius, distance) + 10.0; }

glm::dmat4 ScanCamera::projection(double aspect) const {
    return glm::perspective(glm::radians(fovYDegrees), aspect > 0 ? aspect : 1.0, nearPlane(), farPlane());
}

void ScanCamera::orbit(double dYaw, double dPitch) {
    yaw += dYaw;
    pitch = std::clamp(pitch + dPitch, -kMaxPitch, kMaxPitch);
}

void ScanCamera::pan(double dx, double dy, double viewHeight) {
    const double metresPerPixel = 2.0 * distance * std::tan(glm::radians(fovYDegrees) * 0.5) / std::max(1.0, viewHeight);
    target += (-dx * right() + dy * up()) * metresPerPixel;
}

void ScanCamera::zoom(double factor) { distance = std::clamp(distance * factor, 1e-3, 1e5); }

void ScanCamera::fly(double f, double r, double u) { target += forward() * f + right() * r + glm::dvec3(0, 0, u); }

void ScanCamera::presetTop(const glm::dvec3& min, const glm::dvec3& max) {
    pitch = -kMaxPitch;
    fit(min, max);
}

void ScanCamera::presetFront(const glm::dvec3& center, const glm::dvec3& outwardNormal, double extent) {
    glm::dvec2 n(outwardNormal.x, outwardNormal.y);
    if (glm::length(n) < 1e-9) n = {0.0, -1.0};
    n = glm::normalize(n);
    // Look against the outward normal: forward = -n.
    yaw = std::atan2(-n.x, -n.y);
    pitch = 0.0;
    target = center;
    distance = 0.5 * extent / std::tan(glm::radians(fovYDegrees) * 0.5) * 1.15;
    sceneRadius = std::max(sceneRadius, extent);
}

void ScanCamera::fit(const glm::dvec3& min, const glm::dvec3& max) {
    target = 0.5 * (min + max);
    const double radius = std::max(0.5 * glm::length(max - min), 1e-3);
    sceneRadius = radius;
    distance = radius / std::sin(glm::radians(fovYDegrees) * 0.5) * 1.05;
}

}  // namespace fenestra::render
