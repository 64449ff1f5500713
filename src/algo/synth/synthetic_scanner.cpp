#include "algo/synth/synthetic_scanner.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace fenestra::synth {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxRays = 400e6;

// Counter-based randomness: each ray's draws depend only on (seed, ray index), so a pilot scan and
// the final scan, or two runs, agree wherever they cast the same ray. splitmix64 is tiny and has
// no platform-dependent distributions (std::normal_distribution differs between standard libraries).
struct RayRandom {
    std::uint64_t state;
    RayRandom(std::uint64_t seed, std::uint64_t ray) : state(mix(seed ^ mix(ray + 0x632be59bd9b4e019ULL))) {}
    static std::uint64_t mix(std::uint64_t z) {
        z += 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    std::uint64_t next() {
        state += 0x9e3779b97f4a7c15ULL;
        return mix(state);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    /// Two independent standard normal values (Box–Muller).
    void gaussian2(double& a, double& b) {
        const double u1 = 1.0 - uniform();  // (0, 1]
        const double u2 = uniform();
        const double r = std::sqrt(-2.0 * std::log(u1));
        a = r * std::cos(2.0 * std::numbers::pi * u2);
        b = r * std::sin(2.0 * std::numbers::pi * u2);
    }
};

constexpr float kReflectance[7] = {0.62f, 0.30f, 0.40f, 0.50f, 0.22f, 0.35f, 0.55f};

std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

class Scanner {
public:
    Scanner(const BuildingSpec& spec, const ScanOptions& options, GlassMode glass)
        : m_spec(spec), m_options(options), m_scene(spec, glass), m_place(spec) {}

    double estimateRays(const ScanPattern& p) const {
        const double nEl = std::floor((p.elevationMax - p.elevationMin) / p.angularStepRad) + 1.0;
        if (p.mode == ScannerMode::Mobile)
            return nEl * static_cast<double>(p.positions.size() * p.profileYaws.size());
        double total = 0.0;
        for (std::size_t s = 0; s < p.positions.size(); ++s)
            total += nEl * (std::floor((p.azimuthMax[s] - p.azimuthMin[s]) / p.angularStepRad) + 1.0);
        return total;
    }

    void checkRays(const ScanPattern& p) const {
        const double est = estimateRays(p);
        if (est > kMaxRays)
            throw InvalidArgumentError("synthetic scan: an angular step of " + fmt(p.angularStepRad / kDeg) +
                                       " degrees would cast " + fmt(est) + " rays (limit " + fmt(kMaxRays) + ")");
    }

    /// Casts the whole pattern. With `out` null only counts the points.
    std::size_t run(const ScanPattern& p, ScanResult* out) {
        checkRays(p);
        const ScannerSpec& sc = m_spec.scanner;
        m_cosMaxIncidence = std::cos(sc.maxIncidenceDeg * kDeg);
        m_out = out;
        m_count = 0;
        m_ray = 0;
        const double step = p.angularStepRad;
        const int nEl = static_cast<int>(std::floor((p.elevationMax - p.elevationMin) / step)) + 1;
        std::vector<double> cosEl(static_cast<std::size_t>(nEl)), sinEl(static_cast<std::size_t>(nEl));
        for (int j = 0; j < nEl; ++j) {
            const double el = p.elevationMin + j * step;
            cosEl[static_cast<std::size_t>(j)] = std::cos(el);
            sinEl[static_cast<std::size_t>(j)] = std::sin(el);
        }
        for (std::size_t s = 0; s < p.positions.size(); ++s) {
            const glm::dvec3 P = p.positions[s];
            m_origin = m_place.toScan(P);
            if (p.mode == ScannerMode::Mobile) {
                for (double yaw : p.profileYaws) {
                    const double sy = std::sin(yaw), cy = std::cos(yaw);
                    for (int j = 0; j < nEl; ++j) {
                        const double ce = cosEl[static_cast<std::size_t>(j)];
                        shoot(P, {sy * ce, cy * ce, sinEl[static_cast<std::size_t>(j)]});
                    }
                }
            } else {
                const int nAz = static_cast<int>(std::floor((p.azimuthMax[s] - p.azimuthMin[s]) / step)) + 1;
                for (int i = 0; i < nAz; ++i) {
                    const double az = p.azimuthMin[s] + i * step;
                    const double ca = std::cos(az), sa = std::sin(az);
                    for (int j = 0; j < nEl; ++j) {
                        const double ce = cosEl[static_cast<std::size_t>(j)];
                        shoot(P, {ce * ca, ce * sa, sinEl[static_cast<std::size_t>(j)]});
                    }
                }
            }
        }
        if (out) out->raysCast = m_ray;
        return m_count;
    }

private:
    void shoot(const glm::dvec3& P, const glm::dvec3& d) {
        const std::uint64_t ray = m_ray++;
        RayHit h;
        const double rangeMax = m_spec.scanner.rangeMax;
        if (!m_scene.cast(P, d, rangeMax, h)) return;
        const double cosInc = std::abs(glm::dot(d, h.normal));
        if (cosInc < m_cosMaxIncidence) return;
        RayRandom rng(m_options.seed, ray);
        const double rr = h.t / rangeMax;
        const double pReturn = (1.0 - 0.5 * rr * rr) * (0.55 + 0.45 * cosInc);
        if (rng.uniform() >= pReturn) return;
        ++m_count;
        if (!m_out) return;
        double g0 = 0.0, g1 = 0.0;
        rng.gaussian2(g0, g1);
        const double range = h.t + m_options.sigma * g0;
        const glm::dvec3 local = P + d * range;
        m_out->cloud.positions.push_back(glm::vec3(m_place.rotate(local)));
        const auto cls = static_cast<std::size_t>(h.cls);
        const double falloff = 1.0 / (1.0 + (h.t / 40.0) * (h.t / 40.0));
        const double intensity = kReflectance[cls] * (0.3 + 0.7 * cosInc) * falloff + 0.01 * g1;
        m_out->cloud.intensity.push_back(static_cast<float>(std::clamp(intensity, 0.0, 1.0)));
        m_class->push_back(static_cast<float>(cls));
        m_wall->push_back(static_cast<float>(h.wall));
        m_element->push_back(static_cast<float>(h.element));
        ++m_out->countPerClass[cls];
        if (m_options.keepRayOrigins) m_out->rayOrigins.push_back(m_origin);
    }

public:
    std::vector<float>* m_class = nullptr;
    std::vector<float>* m_wall = nullptr;
    std::vector<float>* m_element = nullptr;

private:
    const BuildingSpec& m_spec;
    const ScanOptions& m_options;
    SynthScene m_scene;
    BuildingPlacement m_place;
    ScanResult* m_out = nullptr;
    std::size_t m_count = 0;
    std::uint64_t m_ray = 0;
    double m_cosMaxIncidence = 0.0;
    glm::dvec3 m_origin{0.0};
};

}  // namespace

ScanPattern makeScanPattern(const BuildingSpec& spec, ScannerMode mode, double angularStepDeg) {
    if (!(angularStepDeg > 0.0) || !std::isfinite(angularStepDeg))
        throw InvalidArgumentError("synthetic scan: the angular step must be > 0 degrees, got " + fmt(angularStepDeg));
    const ScannerSpec& sc = spec.scanner;
    ScanPattern p;
    p.mode = mode;
    p.angularStepRad = angularStepDeg * kDeg;
    p.elevationMin = sc.elevationMinDeg * kDeg;
    p.elevationMax = sc.elevationMaxDeg * kDeg;
    const double x0 = -sc.extend, x1 = spec.width + sc.extend;
    if (mode == ScannerMode::Mobile) {
        p.profileYaws = {sc.profileYawDeg * kDeg};
        if (sc.crossedProfiles) p.profileYaws.push_back(-sc.profileYawDeg * kDeg);
        p.spacing = p.angularStepRad * sc.distance;
        const auto n = static_cast<std::size_t>(std::floor((x1 - x0) / p.spacing)) + 1;
        if (static_cast<double>(n) > kMaxRays)
            throw InvalidArgumentError("synthetic scan: an angular step of " + fmt(angularStepDeg) +
                                       " degrees needs too many profiles");
        // Centre the profiles on the path so the pattern is symmetric about the façade.
        const double offset = 0.5 * ((x1 - x0) - static_cast<double>(n - 1) * p.spacing);
        p.positions.reserve(n);
        for (std::size_t k = 0; k < n; ++k)
            p.positions.push_back({x0 + offset + static_cast<double>(k) * p.spacing, -sc.distance, sc.height});
        return p;
    }
    p.spacing = sc.stationSpacing;
    const int n = static_cast<int>(std::floor((x1 - x0) / sc.stationSpacing)) + 1;
    const double H = spec.height();
    double elevationTop = p.elevationMin;
    for (int k = 0; k < n; ++k) {
        const glm::dvec3 P{0.5 * spec.width + (k - 0.5 * (n - 1)) * sc.stationSpacing, -sc.distance, sc.height};
        double aMin = std::numbers::pi, aMax = 0.0;
        for (const auto& c : {glm::dvec2(0, 0), glm::dvec2(spec.width, 0), glm::dvec2(0, spec.depth),
                              glm::dvec2(spec.width, spec.depth)}) {
            const double az = std::atan2(c.y - P.y, c.x - P.x);
            aMin = std::min(aMin, az);
            aMax = std::max(aMax, az);
            elevationTop = std::max(elevationTop, std::atan2(H - P.z, glm::length(c - glm::dvec2(P))));
        }
        p.positions.push_back(P);
        // Beyond the footprint a few degrees of ground and occluders, as a real scan window would.
        p.azimuthMin.push_back(std::max(0.0, aMin - 5.0 * kDeg));
        p.azimuthMax.push_back(std::min(std::numbers::pi, aMax + 5.0 * kDeg));
    }
    p.elevationMax = std::min(p.elevationMax, elevationTop + 3.0 * kDeg);
    return p;
}

ScanResult scanBuilding(const BuildingSpec& spec, const ScanOptions& options) {
    if (!(options.sigma >= 0.0) || !std::isfinite(options.sigma))
        throw InvalidArgumentError("synthetic scan: sigma must be >= 0 metres, got " + fmt(options.sigma));
    if (options.targetPoints > 50'000'000)
        throw InvalidArgumentError("synthetic scan: at most 50000000 points, got " + std::to_string(options.targetPoints));
    const ScannerMode mode = options.mode.value_or(spec.scanner.mode);
    const GlassMode glass = options.glass.value_or(spec.glass);
    Scanner scanner(spec, options, glass);

    double step = options.angularStepDeg;
    if (options.targetPoints > 0) {
        // Points scale with 1/step² (both the angular rows and the profile spacing shrink with the
        // step), so a coarse pilot scan predicts the step for the target.
        const double target = static_cast<double>(options.targetPoints);
        step = 2.0;
        std::size_t pilot = scanner.run(makeScanPattern(spec, mode, step), nullptr);
        while (pilot < 4000 && step > 0.02 && static_cast<double>(pilot) < target) {
            step *= 0.5;
            pilot = scanner.run(makeScanPattern(spec, mode, step), nullptr);
        }
        if (pilot == 0)
            throw InvalidArgumentError("synthetic scan: the scanner path sees nothing of the building (check "
                                       "scanner.distance, rangeMax and the elevation limits)");
        // A second, finer pilot at 1.5× the predicted step (≈ 45 % of the final rays) corrects for the
        // pattern's discretisation and the range limit.
        step *= 1.5 * std::sqrt(static_cast<double>(pilot) / target);
        const std::size_t check = scanner.run(makeScanPattern(spec, mode, step), nullptr);
        if (check > 0) step *= std::sqrt(static_cast<double>(check) / target);
    }

    const ScanPattern pattern = makeScanPattern(spec, mode, step);
    scanner.checkRays(pattern);  // before reserving memory for its points
    ScanResult result;
    result.mode = mode;
    result.glass = glass;
    result.angularStepDeg = step;
    result.profileSpacing = mode == ScannerMode::Mobile ? pattern.spacing : 0.0;
    const BuildingPlacement place(spec);
    if (mode == ScannerMode::Mobile) {
        result.scannerPositions = {place.toScan(pattern.positions.front()), place.toScan(pattern.positions.back())};
    } else {
        for (const auto& P : pattern.positions) result.scannerPositions.push_back(place.toScan(P));
    }
    PointCloud& cloud = result.cloud;
    cloud.origin = spec.origin;
    cloud.scalars = {{"class", {}}, {"wall", {}}, {"element", {}}};
    // Growing five vectors of millions of elements by doubling costs more than the ray casting;
    // with a fixed step, about 40 % of the rays return on the default street scene.
    const std::size_t reserve = options.targetPoints > 0
                                    ? options.targetPoints + options.targetPoints / 8
                                    : static_cast<std::size_t>(0.4 * scanner.estimateRays(pattern));
    cloud.positions.reserve(reserve);
    cloud.intensity.reserve(reserve);
    for (auto& s : cloud.scalars) s.values.reserve(reserve);
    scanner.m_class = &cloud.scalars[0].values;
    scanner.m_wall = &cloud.scalars[1].values;
    scanner.m_element = &cloud.scalars[2].values;
    scanner.run(pattern, &result);
    return result;
}

}  // namespace fenestra::synth
