#include "algo/lidar/wall_mapping.h"

#include "algo/lidar/plane_segmentation.h"

#include "model/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_map>

namespace fenestra::lidar {
namespace {

constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
    return v[i];
}

// Vertical plane through the xy line fit of `pts` (total least squares in xy): Manhattan buildings
// have vertical walls, so the tilt is not estimated (noise would only tilt it).
bool fitVerticalPlane(const std::vector<glm::dvec3>& pts, glm::dvec3& n, double& d) {
    if (pts.size() < 2) return false;
    glm::dvec2 c(0.0);
    for (const auto& p : pts) c += glm::dvec2(p.x, p.y);
    c /= static_cast<double>(pts.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto& p : pts) {
        const double x = p.x - c.x, y = p.y - c.y;
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    // Direction of the line = eigenvector of the largest eigenvalue; the normal is orthogonal to it.
    const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);
    const glm::dvec2 dir(std::cos(theta), std::sin(theta));
    n = glm::dvec3(-dir.y, dir.x, 0.0);
    d = -(n.x * c.x + n.y * c.y);
    return true;
}

glm::dvec3 newellNormal(const std::vector<glm::dvec3>& v) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < v.size(); ++i) {
        const glm::dvec3& a = v[i];
        const glm::dvec3& b = v[(i + 1) % v.size()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    const double l = glm::length(n);
    return l > 0 ? n / l : n;
}

bool pointInPolygon(const glm::dvec2& p, const std::vector<glm::dvec2>& poly) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const glm::dvec2& a = poly[i];
        const glm::dvec2& b = poly[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

double distanceToPolygon(const glm::dvec2& p, const std::vector<glm::dvec2>& poly) {
    double d = std::numeric_limits<double>::max();
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec2 a = poly[i], b = poly[(i + 1) % poly.size()];
        const glm::dvec2 ab = b - a;
        const double l2 = glm::dot(ab, ab);
        const double t = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
        d = std::min(d, glm::length(p - (a + t * ab)));
    }
    return d;
}

std::vector<glm::dvec3> faceVertices(const Mesh& m, std::size_t f, const glm::dvec3& shift) {
    std::vector<glm::dvec3> out;
    for (std::uint32_t vi : m.faces[f]) out.push_back(m.vertices[vi] + shift);
    return out;
}

}  // namespace

std::vector<PlaneSegment> detectVerticalPlanes(const PointCloud& cloud, const PlaneSegmentationParams& prm) {
    if (prm.method == SegmentationMethod::RegionGrowing) return detectVerticalPlanesRegionGrowing(cloud, prm);
    if (cloud.empty()) throw InvalidArgumentError("plane segmentation: the scan has no points");
    if (!(prm.voxel > 0) || prm.iterations < 1 || prm.maxPlanes < 1 || prm.inlierTolerance < 0)
        throw InvalidArgumentError("plane segmentation: voxel, iterations and plane count must be positive");
    // Voxel representatives (centroids): RANSAC cost then follows the surface area, not the density.
    std::unordered_map<std::uint64_t, std::uint32_t> cellOf;
    cellOf.reserve(cloud.size() / 4 + 16);
    std::vector<glm::dvec3> sum;
    std::vector<std::uint32_t> cnt;
    auto key = [&](const glm::vec3& p) {
        const auto q = [&](float c) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c / prm.voxel)) + (1 << 20)) & 0x1FFFFF; };
        return q(p.x) | (q(p.y) << 21) | (q(p.z) << 42);
    };
    for (const glm::vec3& p : cloud.positions) {
        auto [it, fresh] = cellOf.try_emplace(key(p), static_cast<std::uint32_t>(sum.size()));
        if (fresh) {
            sum.emplace_back(0.0);
            cnt.push_back(0);
        }
        sum[it->second] += glm::dvec3(p);
        ++cnt[it->second];
    }
    std::vector<glm::dvec3> reps(sum.size());
    for (std::size_t i = 0; i < reps.size(); ++i) reps[i] = sum[i] / static_cast<double>(cnt[i]);

    std::mt19937_64 rng(prm.seed);
    std::vector<std::uint32_t> remaining(reps.size());
    std::iota(remaining.begin(), remaining.end(), 0u);
    const double sinTilt = std::sin(prm.maxTiltDeg * kPi / 180.0);
    const double searchTol = prm.inlierTolerance > 0 ? prm.inlierTolerance : std::max(0.1, prm.voxel);
    struct Plane {
        glm::dvec3 n;
        double d, tol;
        std::size_t support;
    };
    std::vector<Plane> planes;
    const std::size_t minSupport = 30;
    while (static_cast<int>(planes.size()) < prm.maxPlanes && remaining.size() >= minSupport) {
        // Hypotheses are scored on a fixed random sample of the remaining voxels.
        std::vector<std::uint32_t> sample = remaining;
        if (sample.size() > 3000) {
            std::shuffle(sample.begin(), sample.end(), rng);
            sample.resize(3000);
        }
        std::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
        glm::dvec3 bestN(0.0);
        double bestD = 0;
        std::size_t bestScore = 0;
        for (int it = 0; it < prm.iterations; ++it) {
            const glm::dvec3& a = reps[sample[pick(rng)]];
            const glm::dvec3& b = reps[sample[pick(rng)]];
            const glm::dvec2 dxy(b.x - a.x, b.y - a.y);
            const double len = glm::length(dxy);
            if (len < 2 * prm.voxel) continue;
            const glm::dvec3 n(-dxy.y / len, dxy.x / len, 0.0);
            const double d = -glm::dot(n, a);
            std::size_t score = 0;
            for (std::uint32_t s : sample) score += std::abs(glm::dot(n, reps[s]) + d) <= searchTol;
            if (score > bestScore) {
                bestScore = score;
                bestN = n;
                bestD = d;
            }
        }
        if (bestScore < 3) break;
        // Refine twice: inliers → vertical least-squares plane → inliers with a robust tolerance.
        double tol = searchTol;
        std::vector<std::uint32_t> in;
        for (int round = 0; round < 3; ++round) {
            in.clear();
            std::vector<glm::dvec3> pts;
            for (std::uint32_t r : remaining)
                if (std::abs(glm::dot(bestN, reps[r]) + bestD) <= tol) {
                    in.push_back(r);
                    pts.push_back(reps[r]);
                }
            if (!fitVerticalPlane(pts, bestN, bestD)) break;
            std::vector<double> res;
            for (const auto& p : pts) res.push_back(std::abs(glm::dot(bestN, p) + bestD));
            const double sigma = 1.4826 * median(res);
            tol = prm.inlierTolerance > 0 ? prm.inlierTolerance : std::clamp(3.0 * sigma, 0.05, 0.3);
        }
        if (in.size() < minSupport) break;
        (void)sinTilt;  // vertical by construction (fitVerticalPlane)
        planes.push_back({bestN, bestD, tol, 0});
        std::vector<char> drop(reps.size(), 0);
        for (std::uint32_t r : in) drop[r] = 1;
        remaining.erase(std::remove_if(remaining.begin(), remaining.end(), [&](std::uint32_t r) { return drop[r] != 0; }), remaining.end());
    }
    if (planes.empty()) return {};
    // Every original point goes to the first plane whose band holds it (larger planes first).
    std::vector<PlaneSegment> segs(planes.size());
    for (std::size_t k = 0; k < planes.size(); ++k) {
        segs[k].normal = planes[k].n;
        segs[k].offset = planes[k].d;
        segs[k].tolerance = planes[k].tol;
    }
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
        const glm::dvec3 p(cloud.positions[i]);
        for (std::size_t k = 0; k < planes.size(); ++k)
            if (std::abs(glm::dot(planes[k].n, p) + planes[k].d) <= planes[k].tol) {
                segs[k].points.push_back(i);
                break;
            }
    }
    std::stable_sort(segs.begin(), segs.end(), [](const PlaneSegment& a, const PlaneSegment& b) { return a.points.size() > b.points.size(); });
    while (!segs.empty() && segs.back().points.size() < minSupport) segs.pop_back();
    return segs;
}

Mesh boxFromSegments(const PointCloud& cloud, const std::vector<PlaneSegment>& segments) {
    if (segments.empty() || segments[0].points.empty()) throw InvalidArgumentError("no mesh given and no vertical wall plane found in the scan");
    const PlaneSegment& main = segments[0];
    glm::dvec3 n0 = main.normal;
    double d0 = main.offset;
    // Which side is outside? Window reveals and frames lie just behind a wall, so among points a
    // little off the plane (tolerance … 0.6 m), above the wall's lowest half metre (the ground strip),
    // the side with more of them is inside.
    {
        std::vector<double> zs;
        for (std::uint32_t i : main.points) zs.push_back(cloud.positions[i].z);
        const double zLow = percentile(zs, 0.01) + 0.5;
        long front = 0, back = 0;
        for (const glm::vec3& pf : cloud.positions) {
            if (pf.z < zLow) continue;
            const double s = glm::dot(n0, glm::dvec3(pf)) + d0;
            if (std::abs(s) > main.tolerance && std::abs(s) < 0.6) (s > 0 ? front : back)++;
        }
        if (front > back) {
            n0 = -n0;
            d0 = -d0;
        }
    }
    const glm::dvec3 z(0, 0, 1);
    const glm::dvec3 u0 = glm::cross(z, n0);  // u0 × z = n0
    std::vector<double> as, zs;
    for (std::uint32_t i : main.points) {
        const glm::dvec3 p(cloud.positions[i]);
        as.push_back(glm::dot(p, u0));
        zs.push_back(p.z);
    }
    double a0 = percentile(as, 0.001), a1 = percentile(as, 0.999);
    double zb = percentile(zs, 0.001), zt = percentile(zs, 0.999);
    double depth = 10.0;
    const double bMain = -d0;  // dot(n0, p) on the main plane
    for (std::size_t k = 1; k < segments.size(); ++k) {
        const PlaneSegment& s = segments[k];
        if (s.points.size() < main.points.size() / 10) continue;
        const double c = std::abs(glm::dot(s.normal, n0));
        std::vector<double> bs;
        for (std::uint32_t i : s.points) bs.push_back(glm::dot(n0, glm::dvec3(cloud.positions[i])));
        if (c < 0.17) {  // orthogonal wall: its plane bounds the box along u0, its points give the depth
            double aPlane = 0;
            {
                double sum = 0;
                for (std::uint32_t i : s.points) sum += glm::dot(u0, glm::dvec3(cloud.positions[i]));
                aPlane = sum / static_cast<double>(s.points.size());
            }
            if (std::abs(aPlane - a0) < 1.0) a0 = aPlane;
            if (std::abs(aPlane - a1) < 1.0) a1 = aPlane;
            depth = std::max(depth, bMain - percentile(bs, 0.01));
        } else if (c > 0.98) {  // parallel wall behind
            const double b = median(bs);
            if (bMain - b > 2.0) depth = bMain - b;
        }
    }
    if (a1 - a0 < 0.5) a1 = a0 + 0.5;
    if (zt - zb < 0.5) zt = zb + 0.5;
    Mesh m;
    m.origin = cloud.origin;
    auto P = [&](double a, double b, double zz) { return a * u0 + b * n0 + zz * z; };
    const double bf = bMain, bb = bMain - depth;
    // 0..3 bottom (front-left, front-right, back-right, back-left), 4..7 top.
    m.vertices = {P(a0, bf, zb), P(a1, bf, zb), P(a1, bb, zb), P(a0, bb, zb), P(a0, bf, zt), P(a1, bf, zt), P(a1, bb, zt), P(a0, bb, zt)};
    // Outward, counter-clockwise seen from outside; face 0 = the main wall.
    m.faces = {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}, {0, 3, 2, 1}};
    m.faceLabels = {"WallSurface", "WallSurface", "WallSurface", "WallSurface", "RoofSurface", "GroundSurface"};
    return m;
}

MappingResult mapSegments(const PointCloud& cloud, const Mesh& mesh, const std::vector<PlaneSegment>& segments, const MappingParams& prm) {
    if (prm.walls < 1) throw InvalidArgumentError("walls must be at least 1");
    if (!(prm.maxDeviationDeg > 0) || !(prm.maxDistance > 0)) throw InvalidArgumentError("mapping: maxDeviationDeg and maxDistance must be positive");
    if (static_cast<int>(segments.size()) < prm.walls)
        throw InvalidArgumentError("the scan has " + std::to_string(segments.size()) + " vertical plane segment(s), fewer than the " +
                                   std::to_string(prm.walls) + " wall(s) asked for");
    MappingResult out;
    out.rectified = mesh;
    const glm::dvec3 shift = mesh.origin - cloud.origin;
    for (auto& v : out.rectified.vertices) v += shift;
    out.rectified.origin = cloud.origin;
    Mesh& m = out.rectified;

    struct FaceInfo {
        std::size_t face;
        glm::dvec3 n;
        double d;
    };
    std::vector<FaceInfo> faces;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        if (m.faces[f].size() < 3) continue;
        const auto vs = faceVertices(m, f, glm::dvec3(0.0));
        glm::dvec3 n = newellNormal(vs);
        if (std::abs(n.z) > std::sin(10.0 * kPi / 180.0) || glm::length(n) == 0) continue;
        n.z = 0;
        n = glm::normalize(n);
        faces.push_back({f, n, -glm::dot(n, vs[0])});
    }
    if (static_cast<int>(faces.size()) < prm.walls)
        throw InvalidArgumentError("the model has " + std::to_string(faces.size()) + " vertical face(s), fewer than the " +
                                   std::to_string(prm.walls) + " wall(s) asked for");

    // Misalignment = normal deviation (radians) + proximity (least distance of the segment's points
    // to the face plane; the 5th percentile, so one stray point does not decide).
    struct Pair {
        double score;
        int s, f;
    };
    // Largest segment first, each to its least misaligned free face among the plausible ones; a
    // segment without a plausible free face is skipped (not a wall of this model), so the k walls
    // mapped are the k largest segments that are walls. Only the first k used to be considered, and
    // injectivity then forced a car side or a second plane of a mapped wall onto a perpendicular face.
    const double maxDev = prm.maxDeviationDeg * kPi / 180.0;
    std::vector<int> chosen;  // segment indices, in segment order
    std::vector<int> faceOfSeg(segments.size(), -1);
    std::vector<char> usedFace(faces.size(), 0);
    std::vector<double> scoreOfSeg(segments.size(), 0.0);
    for (int s = 0; s < static_cast<int>(segments.size()) && static_cast<int>(chosen.size()) < prm.walls; ++s) {
        const PlaneSegment& seg = segments[s];
        if (seg.points.empty()) continue;
        const std::size_t stride = std::max<std::size_t>(1, seg.points.size() / 2000);
        Pair best{std::numeric_limits<double>::max(), s, -1};
        for (int fi = 0; fi < static_cast<int>(faces.size()); ++fi) {
            if (usedFace[fi]) continue;
            const FaceInfo& F = faces[fi];
            const double dev = std::acos(std::clamp(std::abs(glm::dot(seg.normal, F.n)), 0.0, 1.0));
            if (dev > maxDev) continue;
            std::vector<double> dist;
            for (std::size_t i = 0; i < seg.points.size(); i += stride)
                dist.push_back(std::abs(glm::dot(F.n, glm::dvec3(cloud.positions[seg.points[i]])) + F.d));
            const double proximity = percentile(dist, 0.05);
            if (proximity > prm.maxDistance) continue;
            if (dev + proximity < best.score) best = {dev + proximity, s, fi};
        }
        if (best.f < 0) continue;
        chosen.push_back(s);
        faceOfSeg[s] = best.f;
        usedFace[best.f] = 1;
        scoreOfSeg[s] = best.score;
    }
    if (static_cast<int>(chosen.size()) < prm.walls)
        throw InvalidArgumentError("only " + std::to_string(chosen.size()) + " of the scan's " + std::to_string(segments.size()) +
                                   " vertical plane segment(s) lie on a face of the model (within " + std::to_string(int(prm.maxDeviationDeg)) +
                                   " degrees and " + std::to_string(prm.maxDistance).substr(0, 4) + " m), fewer than the " +
                                   std::to_string(prm.walls) + " wall(s) asked for");

    for (int s : chosen) {
        const PlaneSegment& seg = segments[s];
        const FaceInfo& F = faces[faceOfSeg[s]];
        glm::dvec3 n = seg.normal;
        double d = seg.offset;
        if (glm::dot(n, F.n) < 0) {
            n = -n;
            d = -d;
        }
        MappedWall w;
        w.face = static_cast<int>(F.face);
        w.segment = s;
        w.misalignment = scoreOfSeg[s];
        // Push/pull: move the face's vertices along its normal onto the segment plane (shared vertices
        // drag the neighbouring faces along, as an extrusion does).
        auto vs = faceVertices(m, F.face, glm::dvec3(0.0));
        glm::dvec3 c(0.0);
        for (const auto& v : vs) c += v;
        c /= static_cast<double>(vs.size());
        w.shift = -(glm::dot(n, c) + d);
        for (std::uint32_t vi : m.faces[F.face]) m.vertices[vi] += w.shift * n;
        // Height extrusion: only raise, and only when the scan reaches above the model.
        std::vector<double> zs;
        for (std::uint32_t i : seg.points) zs.push_back(cloud.positions[i].z);
        const double segTop = percentile(zs, 0.999);
        vs = faceVertices(m, F.face, glm::dvec3(0.0));
        double fTop = -std::numeric_limits<double>::max(), fBot = std::numeric_limits<double>::max();
        for (const auto& v : vs) {
            fTop = std::max(fTop, v.z);
            fBot = std::min(fBot, v.z);
        }
        if (segTop > fTop + 0.05) {
            w.raised = segTop - fTop;
            for (auto& v : m.vertices)
                if (std::abs(v.z - fTop) < 1e-6) v.z = segTop;
            fTop = segTop;
            vs = faceVertices(m, F.face, glm::dvec3(0.0));
        }
        // The 2-D frame.
        WallFrame2D& fr = w.frame;
        fr.normal = n;
        fr.v = glm::dvec3(0, 0, 1);
        fr.u = glm::cross(fr.v, fr.normal);
        double xmin = std::numeric_limits<double>::max(), xmax = -xmin;
        for (const auto& v : vs) {
            xmin = std::min(xmin, glm::dot(v, fr.u));
            xmax = std::max(xmax, glm::dot(v, fr.u));
        }
        fr.origin = xmin * fr.u + fBot * fr.v - d * n;
        fr.width = xmax - xmin;
        fr.height = fTop - fBot;
        std::vector<glm::dvec2> poly;
        for (const auto& v : vs) poly.push_back(fr.project(v));
        const double inside = prm.insideTolerance > 0 ? prm.insideTolerance : seg.tolerance;
        for (std::uint32_t i : seg.points) {
            const glm::dvec3 p(cloud.positions[i]);
            if (fr.depthOf(p) < -inside) continue;  // inside the model: curtains, rooms behind windows
            const glm::dvec2 q = fr.project(p);
            if (!pointInPolygon(q, poly) && distanceToPolygon(q, poly) > prm.polygonMargin) continue;
            w.points.push_back(q);
            w.pointIndices.push_back(i);
        }
        out.walls.push_back(std::move(w));
    }
    return out;
}

std::vector<glm::dvec2> wallPointsFromFrame(const PointCloud& cloud, const WallFrame2D& frame, std::vector<std::uint32_t>* indices) {
    std::vector<double> near;
    for (const glm::vec3& pf : cloud.positions) {
        const glm::dvec3 p(pf);
        const glm::dvec2 q = frame.project(p);
        if (q.x < 0 || q.y < 0 || q.x > frame.width || q.y > frame.height) continue;
        const double d = frame.depthOf(p);
        if (std::abs(d) < 0.5) near.push_back(std::abs(d));
    }
    const double tol = std::clamp(3.0 * 1.4826 * median(near), 0.05, 0.3);
    std::vector<glm::dvec2> out;
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
        const glm::dvec3 p(cloud.positions[i]);
        const glm::dvec2 q = frame.project(p);
        if (q.x < 0 || q.y < 0 || q.x > frame.width || q.y > frame.height || std::abs(frame.depthOf(p)) > tol) continue;
        out.push_back(q);
        if (indices) indices->push_back(i);
    }
    return out;
}

glm::dmat4 registerToMesh(const PointCloud& cloud, const Mesh& mesh, int iterations, double maxDistance, std::size_t maxPoints) {
    if (cloud.empty() || mesh.empty()) throw InvalidArgumentError("registration needs a non-empty scan and model");
    struct Face {
        glm::dvec3 n;
        double d;
        std::vector<glm::dvec2> poly;  // in the face's own 2-D basis
        glm::dvec3 a, b;
    };
    const glm::dvec3 shift = mesh.origin - cloud.origin;
    std::vector<Face> faces;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        if (mesh.faces[f].size() < 3) continue;
        const auto vs = faceVertices(mesh, f, shift);
        const glm::dvec3 n = newellNormal(vs);
        if (glm::length(n) == 0) continue;
        Face F;
        F.n = n;
        F.d = -glm::dot(n, vs[0]);
        F.a = glm::normalize(std::abs(n.z) < 0.9 ? glm::cross(glm::dvec3(0, 0, 1), n) : glm::cross(glm::dvec3(1, 0, 0), n));
        F.b = glm::cross(n, F.a);
        for (const auto& v : vs) F.poly.push_back({glm::dot(v, F.a), glm::dot(v, F.b)});
        faces.push_back(std::move(F));
    }
    if (faces.empty()) throw InvalidArgumentError("registration: the model has no proper face");
    const std::size_t stride = std::max<std::size_t>(1, cloud.size() / maxPoints);
    std::vector<glm::dvec3> pts;
    for (std::size_t i = 0; i < cloud.size(); i += stride) pts.push_back(glm::dvec3(cloud.positions[i]));
    glm::dvec3 c(0.0);
    for (const auto& p : pts) c += p;
    c /= static_cast<double>(pts.size());
    double yaw = 0;
    glm::dvec3 t(0.0);
    for (int it = 0; it < iterations; ++it) {
        const double cs = std::cos(yaw), sn = std::sin(yaw);
        Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
        Eigen::Vector4d bvec = Eigen::Vector4d::Zero();
        std::size_t used = 0;
        for (const auto& p0 : pts) {
            const glm::dvec3 q = p0 - c;
            const glm::dvec3 p(cs * q.x - sn * q.y + c.x + t.x, sn * q.x + cs * q.y + c.y + t.y, p0.z + t.z);
            const Face* best = nullptr;
            double bestDist = maxDistance;
            for (const Face& F : faces) {
                const double dist = glm::dot(F.n, p) + F.d;
                if (std::abs(dist) >= bestDist) continue;
                const glm::dvec2 q2(glm::dot(p, F.a), glm::dot(p, F.b));
                if (!pointInPolygon(q2, F.poly) && distanceToPolygon(q2, F.poly) > maxDistance) continue;
                bestDist = std::abs(dist);
                best = &F;
            }
            if (!best) continue;
            const double r = glm::dot(best->n, p) + best->d;
            const glm::dvec3 dp(-(p.y - c.y - t.y), p.x - c.x - t.x, 0.0);  // d p / d yaw
            const Eigen::Vector4d J(glm::dot(best->n, dp), best->n.x, best->n.y, best->n.z);
            A += J * J.transpose();
            bvec -= J * r;
            ++used;
        }
        if (used < 10) break;
        A.diagonal().array() += 1e-9;
        const Eigen::Vector4d x = A.ldlt().solve(bvec);
        yaw += x[0];
        t += glm::dvec3(x[1], x[2], x[3]);
        if (std::abs(x[0]) < 1e-7 && std::abs(x[1]) + std::abs(x[2]) + std::abs(x[3]) < 1e-5) break;
    }
    // p' = R (p − c) + c + t as one matrix (column-major GLM).
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    glm::dmat4 M(1.0);
    M[0][0] = cs;
    M[0][1] = sn;
    M[1][0] = -sn;
    M[1][1] = cs;
    const glm::dvec3 rc(cs * c.x - sn * c.y, sn * c.x + cs * c.y, c.z);
    M[3] = glm::dvec4(c - rc + t, 1.0);
    return M;
}

}  // namespace fenestra::lidar
