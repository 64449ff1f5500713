#include "algo/scan_tools.h"

#include "model/error.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace fenestra {

namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::max()};
    glm::vec3 max{std::numeric_limits<float>::lowest()};
};

Bounds boundsOf(const PointCloud& cloud) {
    Bounds b;
    for (const glm::vec3& p : cloud.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    }
    return b;
}

}  // namespace

std::uint64_t mortonSpread3(std::uint64_t v) {
    v &= 0x1FFFFF;
    v = (v | v << 32) & 0x1F00000000FFFFull;
    v = (v | v << 16) & 0x1F0000FF0000FFull;
    v = (v | v << 8) & 0x100F00F00F00F00Full;
    v = (v | v << 4) & 0x10C30C30C30C30C3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
}

void radixSortByHigh32(std::vector<std::uint64_t>& keys) {
    std::vector<std::uint64_t> tmp(keys.size());
    for (int pass = 0; pass < 4; ++pass) {
        const int shift = 32 + 8 * pass;
        std::size_t count[257] = {};
        for (std::uint64_t k : keys) ++count[((k >> shift) & 0xFF) + 1];
        for (int i = 0; i < 256; ++i) count[i + 1] += count[i];
        for (std::uint64_t k : keys) tmp[count[(k >> shift) & 0xFF]++] = k;
        keys.swap(tmp);
    }
}

double estimatePointSpacing(const PointCloud& cloud, int k, int samples) {
    const std::size_t n = cloud.size();
    if (k < 1 || samples < 1 || n < static_cast<std::size_t>(k) + 1) return 0.0;
    const Bounds b = boundsOf(cloud);
    const double diag = glm::length(glm::dvec3(b.max - b.min));
    if (!(diag > 0.0)) return 0.0;

    std::uint64_t rng = 12345;
    std::vector<std::uint32_t> sample;
    const std::size_t want = std::min<std::size_t>(static_cast<std::size_t>(samples), n);
    for (std::size_t i = 0; i < want; ++i) {
        const auto idx = static_cast<std::uint32_t>(splitmix64(rng) % n);
        const glm::vec3& p = cloud.positions[idx];
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) sample.push_back(idx);
    }
    if (sample.empty()) return 0.0;

    // Scans are surfaces, so spacing ~ diag / sqrt(n); start a few times above that and grow the
    // cell when most samples find fewer than k neighbours within one cell.
    double cell = 4.0 * diag / std::sqrt(static_cast<double>(n));
    for (int attempt = 0; attempt < 6; ++attempt, cell *= 4.0) {
        const auto keyOf = [&](const glm::vec3& p, int dx, int dy, int dz) {
            const auto cx = static_cast<std::int64_t>(std::floor((p.x - b.min.x) / cell)) + dx;
            const auto cy = static_cast<std::int64_t>(std::floor((p.y - b.min.y) / cell)) + dy;
            const auto cz = static_cast<std::int64_t>(std::floor((p.z - b.min.z) / cell)) + dz;
            return static_cast<std::uint64_t>((cx + 1) & 0x1FFFFF) | static_cast<std::uint64_t>((cy + 1) & 0x1FFFFF) << 21 |
                   static_cast<std::uint64_t>((cz + 1) & 0x1FFFFF) << 42;
        };
        // Only the cells around the samples are gathered: one hash lookup per point.
        std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
        cells.reserve(sample.size() * 27);
        for (std::uint32_t s : sample)
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) cells[keyOf(cloud.positions[s], dx, dy, dz)];
        for (std::size_t i = 0; i < n; ++i) {
            const glm::vec3& p = cloud.positions[i];
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
            auto it = cells.find(keyOf(p, 0, 0, 0));
            if (it != cells.end()) it->second.push_back(static_cast<std::uint32_t>(i));
        }
        std::vector<double> kth;
        std::vector<float> d2;
        std::size_t resolved = 0;
        for (std::uint32_t s : sample) {
            const glm::vec3 p = cloud.positions[s];
            d2.clear();
            for (int dz = -1; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx)
                        for (std::uint32_t j : cells[keyOf(p, dx, dy, dz)]) {
                            if (j == s) continue;
                            const glm::vec3 d = cloud.positions[j] - p;
                            d2.push_back(glm::dot(d, d));
                        }
            if (d2.size() < static_cast<std::size_t>(k)) {
                kth.push_back(std::numeric_limits<double>::infinity());
                continue;
            }
            std::nth_element(d2.begin(), d2.begin() + (k - 1), d2.end());
            const double r = std::sqrt(static_cast<double>(d2[static_cast<std::size_t>(k - 1)]));
            // Beyond one cell the 27-cell search may have missed closer points: not resolved.
            if (r <= cell) {
                kth.push_back(r);
                ++resolved;
            } else {
                kth.push_back(std::numeric_limits<double>::infinity());
            }
        }
        if (resolved * 2 > sample.size()) {
            std::nth_element(kth.begin(), kth.begin() + static_cast<std::ptrdiff_t>(kth.size() / 2), kth.end());
            return kth[kth.size() / 2];
        }
    }
    return 0.0;
}

std::vector<std::uint32_t> lodOrder(const PointCloud& cloud, std::uint64_t seed) {
    const std::size_t n = cloud.size();
    std::vector<std::uint32_t> order(n);
    if (n == 0) return order;
    const Bounds b = boundsOf(cloud);
    const float extent = std::max({b.max.x - b.min.x, b.max.y - b.min.y, b.max.z - b.min.z, 1e-6f});
    // 10 levels below the root (cells of extent/1024, ~2 cm for a 25 m building); points sharing a
    // finest cell form the last group, shuffled, which is still a uniform subsample of them.
    constexpr int kDepth = 10;
    const float scale = static_cast<float>((1u << kDepth) - 1) / extent;

    // Key = 30-bit Morton code << 32 | index, radix-sorted on the code.
    std::vector<std::uint64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3& p = cloud.positions[i];
        std::uint64_t code = 0xFFFFFFFFull;  // non-finite points go last (they are never drawn anyway)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) {
            const glm::vec3 q = glm::clamp((p - b.min) * scale, glm::vec3(0.0f), glm::vec3(float((1u << kDepth) - 1)));
            code = mortonSpread3(static_cast<std::uint64_t>(q.x)) | mortonSpread3(static_cast<std::uint64_t>(q.y)) << 1 |
                   mortonSpread3(static_cast<std::uint64_t>(q.z)) << 2;
        }
        keys[i] = code << 32 | static_cast<std::uint64_t>(i);
    }
    radixSortByHigh32(keys);

    // In Morton order the points of one cell at any level are contiguous, so a point represents
    // its level-l cell exactly when it differs from its predecessor above the level-l bits. The
    // highest differing bit therefore gives the coarsest level it represents, in O(1).
    constexpr int kLevels = kDepth + 2;  // 0 … kDepth, plus points sharing a finest cell
    std::vector<std::uint8_t> level(n);
    std::vector<std::size_t> count(kLevels, 0);
    for (std::size_t i = 0; i < n; ++i) {
        int l = 0;
        if (i > 0) {
            const std::uint64_t x = (keys[i] >> 32) ^ (keys[i - 1] >> 32);
            l = x == 0 ? kDepth + 1 : kDepth - (63 - std::countl_zero(x)) / 3;
        }
        level[i] = static_cast<std::uint8_t>(l);
        ++count[static_cast<std::size_t>(l)];
    }
    std::vector<std::size_t> start(kLevels, 0);
    for (int l = 1; l < kLevels; ++l) start[static_cast<std::size_t>(l)] = start[static_cast<std::size_t>(l - 1)] + count[static_cast<std::size_t>(l - 1)];
    std::vector<std::size_t> fill = start;
    for (std::size_t i = 0; i < n; ++i) order[fill[level[i]]++] = static_cast<std::uint32_t>(keys[i] & 0xFFFFFFFFu);
    std::uint64_t rng = seed;
    for (int l = 0; l < kLevels; ++l) {
        const std::size_t s = start[static_cast<std::size_t>(l)], c = count[static_cast<std::size_t>(l)];
        for (std::size_t i = c; i > 1; --i) std::swap(order[s + i - 1], order[s + splitmix64(rng) % i]);
    }
    return order;
}

bool ScreenProjection::project(const glm::dvec3& world, glm::dvec2& pixel) const {
    const glm::dvec4 clip = viewProjection * glm::dvec4(world - origin, 1.0);
    if (clip.w <= 0.0) return false;
    const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
    if (ndc.z < -1.0 || ndc.z > 1.0) return false;
    pixel = {(ndc.x * 0.5 + 0.5) * width, (0.5 - ndc.y * 0.5) * height};
    return true;
}

namespace {

template <class Inside>
std::vector<std::uint32_t> selectProjected(const ScanLayer& layer, const ScreenProjection& proj, Inside&& inside) {
    std::vector<std::uint32_t> out;
    if (!layer.cloud) return out;
    const PointCloud& c = *layer.cloud;
    const glm::dvec3 shift = c.origin - proj.origin;
    ScreenProjection local = proj;
    local.origin = glm::dvec3(0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (!layer.pointVisible(i)) continue;
        glm::dvec2 px;
        if (local.project(shift + glm::dvec3(c.positions[i]), px) && inside(px)) out.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
}

}  // namespace

std::vector<std::uint32_t> selectPointsInRect(const ScanLayer& layer, const ScreenProjection& proj, glm::dvec2 a,
                                              glm::dvec2 b) {
    const glm::dvec2 lo = glm::min(a, b), hi = glm::max(a, b);
    return selectProjected(layer, proj, [&](const glm::dvec2& p) {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
    });
}

std::vector<std::uint32_t> selectPointsInLasso(const ScanLayer& layer, const ScreenProjection& proj,
                                               const std::vector<glm::dvec2>& lasso) {
    if (lasso.size() < 3) return {};
    glm::dvec2 lo = lasso[0], hi = lasso[0];
    for (const auto& v : lasso) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
    }
    return selectProjected(layer, proj, [&](const glm::dvec2& p) {
        if (p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y) return false;
        bool in = false;
        for (std::size_t i = 0, j = lasso.size() - 1; i < lasso.size(); j = i++) {
            const glm::dvec2 &u = lasso[i], &v = lasso[j];
            if ((u.y > p.y) != (v.y > p.y) && p.x < (v.x - u.x) * (p.y - u.y) / (v.y - u.y) + u.x) in = !in;
        }
        return in;
    });
}

std::vector<std::uint32_t> pointsInBox(const ScanLayer& layer, const glm::dvec3& min, const glm::dvec3& max) {
    std::vector<std::uint32_t> out;
    if (!layer.cloud) return out;
    const PointCloud& c = *layer.cloud;
    const glm::dvec3 lo = min - c.origin, hi = max - c.origin;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (!layer.pointVisible(i)) continue;
        const glm::dvec3 p(c.positions[i]);
        if (p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z)
            out.push_back(static_cast<std::uint32_t>(i));
    }
    return out;
}

Plane fitPlane(const std::vector<glm::dvec3>& points) {
    if (points.size() < 3)
        throw InvalidArgumentError("a plane needs at least 3 points, got " + std::to_string(points.size()));
    glm::dvec3 c(0.0);
    for (const auto& p : points) c += p;
    c /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        const Eigen::Vector3d d(p.x - c.x, p.y - c.y, p.z - c.z);
        cov += d * d.transpose();
    }
    cov /= static_cast<double>(points.size());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
    const Eigen::Vector3d ev = solver.eigenvalues();  // ascending
    // The two larger eigenvalues span the plane; if the second is ~0 the points lie on a line.
    if (!(ev(1) > 1e-12 * std::max(1.0, ev(2))))
        throw InvalidArgumentError("the points are collinear or coincident: no unique plane");
    const Eigen::Vector3d n = solver.eigenvectors().col(0);
    Plane plane;
    plane.point = c;
    plane.normal = glm::normalize(glm::dvec3(n(0), n(1), n(2)));
    plane.rms = std::sqrt(std::max(0.0, ev(0)));
    plane.pointCount = points.size();
    return plane;
}

Plane fitPlaneToSelection(const ScanLayer& layer) {
    std::vector<glm::dvec3> pts;
    if (layer.cloud)
        for (std::size_t i = 0; i < layer.pointCount(); ++i)
            if ((layer.state(i) & kPointSelected) && layer.pointVisible(i)) pts.push_back(layer.cloud->world(i));
    if (pts.size() < 3)
        throw InvalidStateError("fitting a plane needs at least 3 selected points in '" + layer.name + "', " +
                                std::to_string(pts.size()) + " selected");
    return fitPlane(pts);
}

double lowestPointZ(const ScanLayer& layer) {
    double lo = std::numeric_limits<double>::infinity();
    if (layer.cloud)
        for (std::size_t i = 0; i < layer.pointCount(); ++i)
            if (layer.pointVisible(i) && std::isfinite(layer.cloud->positions[i].z))
                lo = std::min(lo, static_cast<double>(layer.cloud->positions[i].z));
    if (layer.mesh)
        for (const auto& v : layer.mesh->vertices) lo = std::min(lo, v.z);
    if (!std::isfinite(lo)) throw InvalidStateError("scan layer '" + layer.name + "' has no visible point");
    return lo + layer.origin().z;
}

Measurement measure(const glm::dvec3& a, const glm::dvec3& b) {
    Measurement m;
    m.delta = b - a;
    m.distance = glm::length(m.delta);
    m.horizontal = std::hypot(m.delta.x, m.delta.y);
    m.vertical = m.delta.z;
    return m;
}

}  // namespace fenestra
