#pragma once
// Internal helpers of the io layer (not installed, not included outside src/io and tests/io):
// a read-only memory map of a whole file, the global-shift rule, and a few parsing utilities.

#include "model/error.h"

#include <glm/glm.hpp>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace fenestra::io_detail {

/// The whole file, mapped read-only (or empty for an empty file). Throws IoError naming `path`.
class MappedFile {
public:
    explicit MappedFile(const std::string& path);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    const char* data() const { return m_data; }
    std::size_t size() const { return m_size; }
    std::string_view view() const { return {m_data, m_size}; }

private:
    const char* m_data = nullptr;
    std::size_t m_size = 0;
    void* m_map = nullptr;
};

/// The global shift rule shared by all readers: coordinates whose magnitude reaches 10 km lose
/// precision in float, so such files get an origin at `reference` rounded to whole metres; files in
/// a local frame keep origin 0 (what the user sees in the file is what they see in the studio).
inline glm::dvec3 chooseOrigin(const glm::dvec3& reference) {
    constexpr double kLarge = 1.0e4;
    if (!std::isfinite(reference.x) || !std::isfinite(reference.y) || !std::isfinite(reference.z)) return glm::dvec3(0.0);
    if (std::abs(reference.x) < kLarge && std::abs(reference.y) < kLarge && std::abs(reference.z) < kLarge)
        return glm::dvec3(0.0);
    return glm::dvec3(std::round(reference.x), std::round(reference.y), std::round(reference.z));
}

inline bool isFinite(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

inline std::string byteWhere(std::size_t offset) { return "byte " + std::to_string(offset); }
inline std::string lineWhere(std::size_t line) { return "line " + std::to_string(line); }

/// from_chars for double that also accepts a leading '+' and "nan"/"inf" spellings; returns the end
/// pointer or nullptr when [first, last) does not start with a number.
inline const char* parseDouble(const char* first, const char* last, double& value) {
    if (first < last && *first == '+') ++first;
    const auto r = std::from_chars(first, last, value);
    if (r.ec == std::errc::result_out_of_range) {
        value = (first < last && *first == '-') ? -HUGE_VAL : HUGE_VAL;
        return r.ptr;
    }
    if (r.ec != std::errc()) return nullptr;
    return r.ptr;
}

/// Shortest text of a token for messages (at most 32 characters).
inline std::string quoteToken(std::string_view token) {
    // Built by append: `"'" + std::string(...)` trips GCC 12's false -Wrestrict (PR 105651).
    std::string s;
    s.reserve(36);
    s += '\'';
    s.append(token.substr(0, token.size() > 32 ? 29 : token.size()));
    if (token.size() > 32) s += "...";
    s += '\'';
    return s;
}

template <class T>
inline T loadRaw(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

template <class T>
inline T byteSwap(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
    return v;
}

/// Asks the kernel for transparent huge pages on [p, p+bytes) (2 MiB aligned interior). Fresh
/// anonymous memory is otherwise faulted in 4 KiB at a time, which on virtual machines costs more
/// than decoding the points (measured 2 s vs 0.06 s for 200 MB). Harmless where THP is off.
void adviseHugePages(const void* p, std::size_t bytes);

/// v.resize(n, value) with the new storage advised for huge pages before it is first touched.
template <class T>
void resizeHuge(std::vector<T>& v, std::size_t n, const T& value = T()) {
    if (n * sizeof(T) >= (std::size_t{4} << 20) && v.capacity() < n) {
        v.reserve(n);
        adviseHugePages(v.data(), n * sizeof(T));
    }
    v.resize(n, value);
}

template <class T>
void reserveHuge(std::vector<T>& v, std::size_t n) {
    if (v.capacity() >= n) return;
    v.reserve(n);
    if (n * sizeof(T) >= (std::size_t{4} << 20)) adviseHugePages(v.data(), n * sizeof(T));
}

/// Removes the points whose `keep` flag is 0 from every attribute array of a cloud.
template <class Cloud>
void compactCloud(Cloud& cloud, const std::vector<std::uint8_t>& keep) {
    auto compact = [&](auto& v) {
        if (v.empty()) return;
        std::size_t w = 0;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (keep[i]) v[w++] = v[i];
        v.resize(w);
    };
    compact(cloud.positions);
    compact(cloud.normals);
    compact(cloud.colors);
    compact(cloud.intensity);
    for (auto& s : cloud.scalars) compact(s.values);
}

}  // namespace fenestra::io_detail

namespace fenestra::io_detail {

/// What a named per-point property of a PLY, PCD or ASCII file becomes in a PointCloud.
enum class Role { X, Y, Z, NX, NY, NZ, R, G, B, Intensity, Scalar };

/// Case-insensitive: x y z; nx ny nz / normal_x … / normalx …; red green blue / r g b /
/// diffuse_red …; intensity / scalar_intensity. Anything else is a Scalar (kept as a ScalarField).
Role roleOfName(std::string_view name);

}  // namespace fenestra::io_detail

#include "model/point_cloud.h"

#include <algorithm>
#include <vector>

namespace fenestra::io_detail {

/// Builds a PointCloud from rows of doubles (one value per named column), for the readers that
/// parse value by value (ASCII, PLY ascii, PCD). The first finite point fixes the origin
/// (chooseOrigin); rows with a non-finite coordinate are dropped and counted.
class CloudBuilder {
public:
    /// `colorScale[c]` multiplies colour column values into 0..255 (1 for uchar, 1/257 for ushort,
    /// 255 for float colours in 0..1). Throws nothing; the caller checked that x, y, z exist.
    explicit CloudBuilder(const std::vector<std::string>& names, double colorScale = 1.0) : m_colorScale(colorScale) {
        for (std::size_t c = 0; c < names.size(); ++c) {
            Role r = roleOfName(names[c]);
            int slot = -1;
            if (r == Role::Scalar) {
                slot = static_cast<int>(m_cloud.scalars.size());
                m_cloud.scalars.push_back({names[c], {}});
            } else if (seen[static_cast<int>(r)]) {
                // A second column with the same role (two "intensity" columns) is kept as a scalar.
                r = Role::Scalar;
                slot = static_cast<int>(m_cloud.scalars.size());
                m_cloud.scalars.push_back({names[c], {}});
            }
            seen[static_cast<int>(r)] = true;
            m_roles.push_back({r, slot});
        }
        m_hasNormals = seen[int(Role::NX)] || seen[int(Role::NY)] || seen[int(Role::NZ)];
        m_hasColors = seen[int(Role::R)] || seen[int(Role::G)] || seen[int(Role::B)];
        m_hasIntensity = seen[int(Role::Intensity)];
    }

    static bool hasXyz(const std::vector<std::string>& names) {
        bool x = false, y = false, z = false;
        for (const auto& n : names) {
            const Role r = roleOfName(n);
            x |= r == Role::X;
            y |= r == Role::Y;
            z |= r == Role::Z;
        }
        return x && y && z;
    }

    void reserve(std::size_t n) {
        reserveHuge(m_cloud.positions, n);
        if (m_hasNormals) reserveHuge(m_cloud.normals, n);
        if (m_hasColors) reserveHuge(m_cloud.colors, n);
        if (m_hasIntensity) reserveHuge(m_cloud.intensity, n);
        for (auto& s : m_cloud.scalars) reserveHuge(s.values, n);
    }

    void add(const double* v) {
        glm::dvec3 p(0.0), nrm(0.0), col(0.0);
        double inten = 0.0;
        for (std::size_t c = 0; c < m_roles.size(); ++c) {
            switch (m_roles[c].role) {
                case Role::X: p.x = v[c]; break;
                case Role::Y: p.y = v[c]; break;
                case Role::Z: p.z = v[c]; break;
                case Role::NX: nrm.x = v[c]; break;
                case Role::NY: nrm.y = v[c]; break;
                case Role::NZ: nrm.z = v[c]; break;
                case Role::R: col.x = v[c]; break;
                case Role::G: col.y = v[c]; break;
                case Role::B: col.z = v[c]; break;
                case Role::Intensity: inten = v[c]; break;
                case Role::Scalar: break;
            }
        }
        if (!isFinite(p)) {
            ++m_dropped;
            return;
        }
        if (!m_haveOrigin) {
            m_cloud.origin = chooseOrigin(p);
            m_haveOrigin = true;
        }
        m_cloud.positions.emplace_back(glm::vec3(p - m_cloud.origin));
        if (m_hasNormals) m_cloud.normals.emplace_back(glm::vec3(nrm));
        if (m_hasColors)
            m_cloud.colors.emplace_back(toColor(col.x), toColor(col.y), toColor(col.z));
        if (m_hasIntensity) m_cloud.intensity.push_back(static_cast<float>(inten));
        for (std::size_t c = 0; c < m_roles.size(); ++c)
            if (m_roles[c].role == Role::Scalar) m_cloud.scalars[m_roles[c].slot].values.push_back(static_cast<float>(v[c]));
    }

    std::size_t dropped() const { return m_dropped; }
    PointCloud take() { return std::move(m_cloud); }

private:
    std::uint8_t toColor(double v) const {
        const double s = v * m_colorScale;
        if (!(s > 0.0)) return 0;
        if (s >= 255.0) return 255;
        return static_cast<std::uint8_t>(s + 0.5);
    }
    struct Slot {
        Role role;
        int slot;
    };
    std::vector<Slot> m_roles;
    bool seen[11] = {};
    bool m_hasNormals = false, m_hasColors = false, m_hasIntensity = false, m_haveOrigin = false;
    double m_colorScale;
    std::size_t m_dropped = 0;
    PointCloud m_cloud;
};

}  // namespace fenestra::io_detail
