// PLY (Turk 1994): ASCII, binary little and big endian, for point clouds and polygon meshes.
// The binary vertex path is the hot one (multi-million-point scans): the file is memory-mapped and
// each fixed-size record is decoded by a tight loop with the property layout resolved up front, so
// there is no per-value virtual call, stream or allocation.

#include "io/formats.h"
#include "io/io_detail.h"
#include "model/atomic_file.h"

#include <bit>
#include <map>
#include <optional>

namespace fenestra::io_detail {
namespace {

enum class PlyType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::size_t typeSize(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8: return 1;
        case PlyType::Int16:
        case PlyType::UInt16: return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32: return 4;
        case PlyType::Float64: return 8;
    }
    return 0;
}

std::optional<PlyType> parseType(std::string_view s) {
    if (s == "char" || s == "int8") return PlyType::Int8;
    if (s == "uchar" || s == "uint8") return PlyType::UInt8;
    if (s == "short" || s == "int16") return PlyType::Int16;
    if (s == "ushort" || s == "uint16") return PlyType::UInt16;
    if (s == "int" || s == "int32") return PlyType::Int32;
    if (s == "uint" || s == "uint32") return PlyType::UInt32;
    if (s == "float" || s == "float32") return PlyType::Float32;
    if (s == "double" || s == "float64") return PlyType::Float64;
    return std::nullopt;
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;
    bool isList = false;
    PlyType countType = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> props;
    bool hasList = false;
    std::size_t stride = 0;  // bytes per record when !hasList
};

enum class PlyEncoding { Ascii, BinaryLE, BinaryBE };

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::Ascii;
    std::string formatLine;  // "binary_little_endian 1.0"
    std::vector<PlyElement> elements;
    std::size_t dataOffset = 0;
    std::size_t dataLine = 1;  // 1-based line number of the first line after end_header
    std::vector<std::string> comments;  // text after "comment "
};

std::vector<std::string_view> splitWords(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const std::size_t s = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > s) words.push_back(line.substr(s, i - s));
    }
    return words;
}

PlyHeader parseHeader(const std::string& path, std::string_view data) {
    if (data.size() < 4 || data.substr(0, 3) != "ply" || (data[3] != '\n' && data[3] != '\r'))
        throw ParseError(path, "line 1", "not a PLY file (it must start with \"ply\")");
    PlyHeader h;
    std::size_t pos = 0, line = 0;
    bool sawFormat = false;
    while (true) {
        if (pos >= data.size()) throw ParseError(path, lineWhere(line), "file ends inside the header (no end_header)");
        const std::size_t eol = data.find('\n', pos);
        const std::size_t end = eol == std::string_view::npos ? data.size() : eol;
        const std::string_view text = data.substr(pos, end - pos);
        ++line;
        pos = eol == std::string_view::npos ? data.size() : eol + 1;
        const auto w = splitWords(text);
        if (!w.empty() && w[0] == "comment") {
            const auto at = text.find("comment") + 7;
            std::string c(text.substr(std::min(at + 1, text.size())));
            while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
            h.comments.push_back(std::move(c));
            continue;
        }
        if (w.empty() || w[0] == "obj_info") continue;
        if (line == 1) continue;  // "ply"
        const std::string where = lineWhere(line);
        if (w[0] == "format") {
            if (w.size() < 3) throw ParseError(path, where, "malformed format line");
            if (w[1] == "ascii")
                h.encoding = PlyEncoding::Ascii;
            else if (w[1] == "binary_little_endian")
                h.encoding = PlyEncoding::BinaryLE;
            else if (w[1] == "binary_big_endian")
                h.encoding = PlyEncoding::BinaryBE;
            else
                throw ParseError(path, where, "unknown PLY format " + quoteToken(w[1]));
            h.formatLine = std::string(w[1]) + " " + std::string(w[2]);
            sawFormat = true;
        } else if (w[0] == "element") {
            if (w.size() < 3) throw ParseError(path, where, "malformed element line");
            PlyElement e;
            e.name = std::string(w[1]);
            const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
                throw ParseError(path, where, "element count " + quoteToken(w[2]) + " is not a non-negative integer");
            h.elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (h.elements.empty()) throw ParseError(path, where, "property before any element");
            PlyProperty p;
            if (w.size() >= 5 && w[1] == "list") {
                const auto ct = parseType(w[2]);
                const auto it = parseType(w[3]);
                if (!ct || !it) throw ParseError(path, where, "unknown list property type");
                if (*ct == PlyType::Float32 || *ct == PlyType::Float64)
                    throw ParseError(path, where, "list count type must be an integer type");
                p.isList = true;
                p.countType = *ct;
                p.type = *it;
                p.name = std::string(w[4]);
            } else if (w.size() >= 3) {
                const auto t = parseType(w[1]);
                if (!t) throw ParseError(path, where, "unknown property type " + quoteToken(w[1]));
                p.type = *t;
                p.name = std::string(w[2]);
            } else {
                throw ParseError(path, where, "malformed property line");
            }
            auto& e = h.elements.back();
            e.hasList |= p.isList;
            if (!p.isList) e.stride += typeSize(p.type);
            e.props.push_back(std::move(p));
        } else if (w[0] == "end_header") {
            if (!sawFormat) throw ParseError(path, where, "header has no format line");
            h.dataOffset = pos;
            h.dataLine = line + 1;
            return h;
        } else {
            throw ParseError(path, where, "unexpected header keyword " + quoteToken(w[0]));
        }
    }
}

inline double readValue(const char* p, PlyType t, bool swap) {
    switch (t) {
        case PlyType::Int8: return static_cast<double>(static_cast<std::int8_t>(*p));
        case PlyType::UInt8: return static_cast<double>(static_cast<std::uint8_t>(*p));
        case PlyType::Int16: {
            auto v = loadRaw<std::int16_t>(p);
            return swap ? byteSwap(v) : v;
        }
        case PlyType::UInt16: {
            auto v = loadRaw<std::uint16_t>(p);
            return swap ? byteSwap(v) : v;
        }
        case PlyType::Int32: {
            auto v = loadRaw<std::int32_t>(p);
            return swap ? byteSwap(v) : v;
        }
        case PlyType::UInt32: {
            auto v = loadRaw<std::uint32_t>(p);
            return swap ? byteSwap(v) : v;
        }
        case PlyType::Float32: {
            auto v = loadRaw<float>(p);
            return swap ? byteSwap(v) : v;
        }
        case PlyType::Float64: {
            auto v = loadRaw<double>(p);
            return swap ? byteSwap(v) : v;
        }
    }
    return 0.0;
}

/// Colour values of the file's type to 0..255: uchar as is, 16-bit scaled by 1/257, float/double
/// read as 0..1, other integer types clamped.
double colorScaleOf(PlyType t) {
    switch (t) {
        case PlyType::UInt16:
        case PlyType::Int16: return 1.0 / 257.0;
        case PlyType::Float32:
        case PlyType::Float64: return 255.0;
        default: return 1.0;
    }
}

std::uint8_t toColor8(double v, double scale) {
    const double s = v * scale;
    if (!(s > 0.0)) return 0;
    if (s >= 255.0) return 255;
    return static_cast<std::uint8_t>(s + 0.5);
}

/// Reads records value by value. Binary: `where()` is the byte offset; ASCII: the line.
class BinaryCursor {
public:
    BinaryCursor(const std::string& path, std::string_view data, std::size_t pos, bool swap)
        : m_path(path), m_data(data), m_pos(pos), m_swap(swap) {}
    // Reads one value; `what` describes the record for the truncation message.
    template <class What>
    double next(PlyType t, const What& what) {
        const std::size_t n = typeSize(t);
        if (m_pos + n > m_data.size()) throw ParseError(m_path, byteWhere(m_data.size()), "file ends inside " + what());
        const double v = readValue(m_data.data() + m_pos, t, m_swap);
        m_pos += n;
        return v;
    }
    std::string where() const { return byteWhere(m_pos); }
    const std::string& path() const { return m_path; }
    std::size_t pos() const { return m_pos; }
    void skip(std::size_t bytes, const std::string& what) {
        if (m_pos + bytes > m_data.size()) throw ParseError(m_path, byteWhere(m_data.size()), "file ends inside " + what);
        m_pos += bytes;
    }

private:
    const std::string& m_path;
    std::string_view m_data;
    std::size_t m_pos;
    bool m_swap;
};

class AsciiCursor {
public:
    AsciiCursor(const std::string& path, std::string_view data, std::size_t pos, std::size_t line)
        : m_path(path), m_data(data), m_pos(pos), m_line(line) {}
    template <class What>
    double next(PlyType, const What& what) {
        const char* d = m_data.data();
        const std::size_t n = m_data.size();
        while (m_pos < n && (d[m_pos] == ' ' || d[m_pos] == '\t' || d[m_pos] == '\r' || d[m_pos] == '\n')) {
            if (d[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        // At the end, name the last line that had content, not the empty one after the final newline.
        if (m_pos >= n) throw ParseError(m_path, lineWhere(m_tokenLine), "file ends inside " + what());
        m_tokenLine = m_line;
        std::size_t e = m_pos;
        while (e < n && d[e] != ' ' && d[e] != '\t' && d[e] != '\r' && d[e] != '\n') ++e;
        double v = 0.0;
        const char* end = parseDouble(d + m_pos, d + e, v);
        if (end != d + e)
            throw ParseError(m_path, lineWhere(m_line),
                             quoteToken(std::string_view(d + m_pos, e - m_pos)) + " is not a number (in " + what() + ")");
        m_pos = e;
        return v;
    }
    std::string where() const { return lineWhere(m_line); }
    const std::string& path() const { return m_path; }

private:
    const std::string& m_path;
    std::string_view m_data;
    std::size_t m_pos;
    std::size_t m_line;
    std::size_t m_tokenLine = m_line;
};

std::string recordName(const PlyElement& e, std::uint64_t i) {
    return e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
}

/// Reads every record of `e` with `cursor`, passing the scalar values (one per non-list property, in
/// order) and the list values (one vector per list property) to `onRecord(i, scalars, lists)`.
template <class Cursor, class OnRecord>
void readElement(Cursor& cursor, const PlyElement& e, OnRecord&& onRecord) {
    std::vector<double> scalars;
    std::vector<std::vector<double>> lists;
    std::size_t nLists = 0;
    for (const auto& p : e.props) nLists += p.isList;
    lists.resize(nLists);
    for (std::uint64_t i = 0; i < e.count; ++i) {
        scalars.clear();
        std::size_t li = 0;
        auto what = [&] { return recordName(e, i); };
        for (const auto& p : e.props) {
            if (!p.isList) {
                scalars.push_back(cursor.next(p.type, what));
                continue;
            }
            const double c = cursor.next(p.countType, what);
            if (c < 0 || c > 1e7) throw ParseError(cursor.path(), cursor.where(), "bad list length " + std::to_string(c) + " in " + what());
            auto& l = lists[li++];
            l.clear();
            for (std::size_t k = 0; k < static_cast<std::size_t>(c); ++k) l.push_back(cursor.next(p.type, what));
        }
        onRecord(i, scalars, lists);
    }
}

std::string formatName(const PlyHeader& h) { return "PLY " + h.formatLine; }

struct Loaded {
    MappedFile file;
    PlyHeader header;
    explicit Loaded(const std::string& path) : file(path), header(parseHeader(path, file.view())) {}
};

/// Skips element `e`; fixed-size binary elements in one step, anything else record by record.
template <class Cursor>
void skipElement(Cursor& c, const PlyElement& e) {
    if constexpr (std::is_same_v<Cursor, BinaryCursor>) {
        if (!e.hasList) {
            c.skip(static_cast<std::size_t>(e.count) * e.stride, e.name + " element (" + std::to_string(e.count) + " records)");
            return;
        }
    }
    readElement(c, e, [](std::uint64_t, const auto&, const auto&) {});
}

/// Binary fixed-size vertex records, decoded in one tight loop.
PointCloud readBinaryVertices(const std::string& path, std::string_view data, std::size_t start, const PlyElement& e,
                              bool swap, std::size_t& dropped) {
    const std::size_t n = static_cast<std::size_t>(e.count);
    const std::size_t stride = e.stride;
    const std::size_t available = data.size() > start ? data.size() - start : 0;
    if (stride == 0) throw ParseError(path, "", "vertex element has no properties");
    if (available / stride < n) {
        const std::size_t k = available / stride;
        const bool partial = available % stride != 0;
        throw ParseError(path, byteWhere(data.size()),
                         std::string("file ends ") + (partial ? "inside" : "before") + " vertex " + std::to_string(k) +
                             " of " + std::to_string(n));
    }
    struct Slot {
        std::size_t offset;
        PlyType type;
        Role role;
        int scalar;
    };
    PointCloud cloud;
    std::vector<Slot> slots;
    std::size_t off = 0;
    bool seen[11] = {};
    double colorScale = 1.0;
    for (const auto& p : e.props) {
        Role r = roleOfName(p.name);
        int scalar = -1;
        if (r == Role::Scalar || seen[int(r)]) {
            r = Role::Scalar;
            scalar = static_cast<int>(cloud.scalars.size());
            cloud.scalars.push_back({p.name, {}});
            resizeHuge(cloud.scalars.back().values, n);
        }
        seen[int(r)] = true;
        if (r == Role::R) colorScale = colorScaleOf(p.type);
        slots.push_back({off, p.type, r, scalar});
        off += typeSize(p.type);
    }
    const bool normals = seen[int(Role::NX)] || seen[int(Role::NY)] || seen[int(Role::NZ)];
    const bool colors = seen[int(Role::R)] || seen[int(Role::G)] || seen[int(Role::B)];
    const bool intensity = seen[int(Role::Intensity)];
    resizeHuge(cloud.positions, n);
    if (normals) resizeHuge(cloud.normals, n, glm::vec3(0.0f));
    if (colors) resizeHuge(cloud.colors, n, glm::u8vec3(0));
    if (intensity) resizeHuge(cloud.intensity, n);

    Slot sx{}, sy{}, sz{}, sr{}, sg{}, sb{};
    std::vector<Slot> others;
    for (const auto& s : slots) {
        if (s.role == Role::X) sx = s;
        else if (s.role == Role::Y) sy = s;
        else if (s.role == Role::Z) sz = s;
        else if (s.role == Role::R) sr = s;
        else if (s.role == Role::G) sg = s;
        else if (s.role == Role::B) sb = s;
        if (s.role != Role::X && s.role != Role::Y && s.role != Role::Z) others.push_back(s);
    }
    // uchar red green blue (the usual case) are copied directly instead of through the slot loop.
    const bool rgbBytes = seen[int(Role::R)] && seen[int(Role::G)] && seen[int(Role::B)] && sr.type == PlyType::UInt8 &&
                          sg.type == PlyType::UInt8 && sb.type == PlyType::UInt8;
    if (rgbBytes)
        others.erase(std::remove_if(others.begin(), others.end(),
                                    [](const Slot& s) { return s.role == Role::R || s.role == Role::G || s.role == Role::B; }),
                     others.end());
    const char* base = data.data() + start;
    for (std::size_t i = 0; i < n; ++i) {
        const char* rec = base + i * stride;
        const glm::dvec3 first(readValue(rec + sx.offset, sx.type, swap), readValue(rec + sy.offset, sy.type, swap),
                               readValue(rec + sz.offset, sz.type, swap));
        if (isFinite(first)) {
            cloud.origin = chooseOrigin(first);
            break;
        }
    }
    const glm::dvec3 origin = cloud.origin;
    const bool zeroOrigin = origin == glm::dvec3(0.0);
    std::vector<std::uint8_t> keep;

    // The common layouts (float or double x y z, uchar colours, native byte order) get their own
    // instantiation of the loop so the compiler sees fixed offsets and types.
    const bool xyzFloatNative = !swap && sx.type == PlyType::Float32 && sy.type == PlyType::Float32 &&
                                sz.type == PlyType::Float32 && zeroOrigin;
    auto loop = [&](auto readXyz) {
        for (std::size_t i = 0; i < n; ++i) {
            const char* rec = base + i * stride;
            glm::vec3 p;
            bool finite = readXyz(rec, p);
            cloud.positions[i] = p;
            if (rgbBytes)
                cloud.colors[i] = glm::u8vec3(static_cast<std::uint8_t>(rec[sr.offset]), static_cast<std::uint8_t>(rec[sg.offset]),
                                              static_cast<std::uint8_t>(rec[sb.offset]));
            if (!finite) {
                if (keep.empty()) keep.assign(n, 1);
                keep[i] = 0;
                ++dropped;
            }
            for (const Slot& s : others) {
                switch (s.role) {
                    case Role::R:
                        cloud.colors[i].r = s.type == PlyType::UInt8 ? static_cast<std::uint8_t>(rec[s.offset])
                                                                     : toColor8(readValue(rec + s.offset, s.type, swap), colorScale);
                        break;
                    case Role::G:
                        cloud.colors[i].g = s.type == PlyType::UInt8 ? static_cast<std::uint8_t>(rec[s.offset])
                                                                     : toColor8(readValue(rec + s.offset, s.type, swap), colorScale);
                        break;
                    case Role::B:
                        cloud.colors[i].b = s.type == PlyType::UInt8 ? static_cast<std::uint8_t>(rec[s.offset])
                                                                     : toColor8(readValue(rec + s.offset, s.type, swap), colorScale);
                        break;
                    case Role::NX: cloud.normals[i].x = static_cast<float>(readValue(rec + s.offset, s.type, swap)); break;
                    case Role::NY: cloud.normals[i].y = static_cast<float>(readValue(rec + s.offset, s.type, swap)); break;
                    case Role::NZ: cloud.normals[i].z = static_cast<float>(readValue(rec + s.offset, s.type, swap)); break;
                    case Role::Intensity: cloud.intensity[i] = static_cast<float>(readValue(rec + s.offset, s.type, swap)); break;
                    case Role::Scalar:
                        cloud.scalars[s.scalar].values[i] = static_cast<float>(readValue(rec + s.offset, s.type, swap));
                        break;
                    default: break;
                }
            }
        }
    };
    if (xyzFloatNative) {
        loop([&](const char* rec, glm::vec3& p) {
            p.x = loadRaw<float>(rec + sx.offset);
            p.y = loadRaw<float>(rec + sy.offset);
            p.z = loadRaw<float>(rec + sz.offset);
            return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        });
    } else {
        loop([&](const char* rec, glm::vec3& p) {
            const glm::dvec3 w(readValue(rec + sx.offset, sx.type, swap), readValue(rec + sy.offset, sy.type, swap),
                               readValue(rec + sz.offset, sz.type, swap));
            p = glm::vec3(w - origin);
            return isFinite(w);
        });
    }
    if (!keep.empty()) compactCloud(cloud, keep);
    return cloud;
}

std::vector<std::string> scalarNames(const PlyElement& e) {
    std::vector<std::string> names;
    for (const auto& p : e.props)
        if (!p.isList) names.push_back(p.name);
    return names;
}

}  // namespace

bool plyHasFaces(const std::string& path) {
    const Loaded l(path);
    for (const auto& e : l.header.elements)
        if (e.name == "face" && e.count > 0) return true;
    return false;
}

PointCloud readPlyPoints(const std::string& path, PointCloudFileInfo& info) {
    const Loaded l(path);
    const PlyHeader& h = l.header;
    const std::string_view data = l.file.view();
    std::size_t vi = h.elements.size();
    for (std::size_t i = 0; i < h.elements.size(); ++i)
        if (h.elements[i].name == "vertex") {
            vi = i;
            break;
        }
    if (vi == h.elements.size()) throw ParseError(path, "", "PLY header declares no vertex element");
    const PlyElement& ve = h.elements[vi];
    const auto names = scalarNames(ve);
    if (!CloudBuilder::hasXyz(names)) throw ParseError(path, "", "PLY vertex element has no x, y and z properties");
    info.format = formatName(h);
    info.properties = names;

    const bool swap = (h.encoding == PlyEncoding::BinaryLE) != (std::endian::native == std::endian::little);
    double colorScale = 1.0;
    for (const auto& p : ve.props)
        if (!p.isList && roleOfName(p.name) == Role::R) colorScale = colorScaleOf(p.type);
    if (h.encoding != PlyEncoding::Ascii) {
        BinaryCursor c(path, data, h.dataOffset, swap);
        for (std::size_t i = 0; i < vi; ++i) skipElement(c, h.elements[i]);
        if (!ve.hasList) return readBinaryVertices(path, data, c.pos(), ve, swap, info.droppedPoints);
        CloudBuilder b(names, colorScale);
        b.reserve(static_cast<std::size_t>(ve.count));
        readElement(c, ve, [&](std::uint64_t, const std::vector<double>& s, const auto&) { b.add(s.data()); });
        info.droppedPoints = b.dropped();
        return b.take();
    }
    AsciiCursor c(path, data, h.dataOffset, h.dataLine);
    for (std::size_t i = 0; i < vi; ++i) skipElement(c, h.elements[i]);
    CloudBuilder b(names, colorScale);
    b.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(ve.count, data.size() / 2)));
    readElement(c, ve, [&](std::uint64_t, const std::vector<double>& s, const auto&) { b.add(s.data()); });
    info.droppedPoints = b.dropped();
    return b.take();
}

Mesh readPlyMesh(const std::string& path, MeshFileInfo& info) {
    const Loaded l(path);
    const PlyHeader& h = l.header;
    const std::string_view data = l.file.view();
    const bool swap = (h.encoding == PlyEncoding::BinaryLE) != (std::endian::native == std::endian::little);
    Mesh mesh;
    bool sawVertex = false;
    auto run = [&](auto& cursor) {
        for (const auto& e : h.elements) {
            if (e.name == "vertex") {
                int ix = -1, iy = -1, iz = -1, k = 0;
                for (const auto& p : e.props) {
                    if (p.isList) continue;
                    const Role r = roleOfName(p.name);
                    if (r == Role::X) ix = k;
                    if (r == Role::Y) iy = k;
                    if (r == Role::Z) iz = k;
                    ++k;
                }
                if (ix < 0 || iy < 0 || iz < 0) throw ParseError(path, "", "PLY vertex element has no x, y and z properties");
                mesh.vertices.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data.size())));
                readElement(cursor, e, [&](std::uint64_t i, const std::vector<double>& s, const auto&) {
                    const glm::dvec3 v(s[ix], s[iy], s[iz]);
                    if (!isFinite(v))
                        throw ParseError(path, cursor.where(), "vertex " + std::to_string(i) + " has a non-finite coordinate");
                    mesh.vertices.push_back(v);
                });
                sawVertex = true;
            } else if (e.name == "face") {
                int li = -1, k = 0, labelSlot = -1, ks = 0;
                for (const auto& p : e.props) {
                    if (!p.isList) {
                        if (p.name == "fenestra_label") labelSlot = ks;
                        ++ks;
                        continue;
                    }
                    if (p.name == "vertex_indices" || p.name == "vertex_index") li = k;
                    ++k;
                }
                // Face labels written by writePlyMesh: "comment fenestra_label <id> <name>" lines.
                std::vector<std::string> labelNames;
                for (const auto& c : h.comments) {
                    if (!c.starts_with("fenestra_label ")) continue;
                    std::size_t id = 0;
                    const char* b = c.data() + 15;
                    const auto r = std::from_chars(b, c.data() + c.size(), id);
                    if (r.ec != std::errc() || id > 100000 || r.ptr >= c.data() + c.size()) continue;
                    if (labelNames.size() <= id) labelNames.resize(id + 1);
                    labelNames[id] = std::string(r.ptr + 1, c.data() + c.size());
                }
                if (labelSlot < 0) labelNames.clear();
                if (li < 0) throw ParseError(path, "", "PLY face element has no vertex_indices list");
                if (!sawVertex) throw ParseError(path, "", "PLY face element comes before the vertex element");
                mesh.faces.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data.size())));
                readElement(cursor, e, [&](std::uint64_t i, const std::vector<double>& scalars, const std::vector<std::vector<double>>& lists) {
                    const auto& idx = lists[li];
                    if (!labelNames.empty()) {
                        const double id = scalars[labelSlot];
                        mesh.faceLabels.push_back(id >= 0 && id < static_cast<double>(labelNames.size())
                                                      ? labelNames[static_cast<std::size_t>(id)]
                                                      : std::string());
                    }
                    if (idx.size() < 3)
                        throw ParseError(path, cursor.where(), "face " + std::to_string(i) + " has fewer than 3 vertices");
                    std::vector<std::uint32_t> f;
                    f.reserve(idx.size());
                    for (double d : idx) {
                        if (!(d >= 0) || d >= static_cast<double>(mesh.vertices.size()) || d != std::floor(d))
                            throw ParseError(path, cursor.where(),
                                             "face " + std::to_string(i) + " refers to vertex " + std::to_string(static_cast<long long>(d)) +
                                                 ", but there are only " + std::to_string(mesh.vertices.size()) + " vertices");
                        f.push_back(static_cast<std::uint32_t>(d));
                    }
                    mesh.faces.push_back(std::move(f));
                });
            } else {
                skipElement(cursor, e);
            }
        }
    };
    if (h.encoding == PlyEncoding::Ascii) {
        AsciiCursor c(path, data, h.dataOffset, h.dataLine);
        run(c);
    } else {
        BinaryCursor c(path, data, h.dataOffset, swap);
        run(c);
    }
    if (!sawVertex) throw ParseError(path, "", "PLY header declares no vertex element");
    info.format = formatName(h);
    applyMeshOrigin(mesh);
    return mesh;
}

namespace {

template <class T>
void put(std::string& out, T v) {
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    const auto old = out.size();
    out.resize(old + sizeof(T));
    std::memcpy(out.data() + old, &v, sizeof(T));
}

/// Appends fixed-size records into a buffer sized once (no per-value resize).
class RecordWriter {
public:
    explicit RecordWriter(char* p) : m_p(p) {}
    template <class T>
    void put(T v) {
        std::memcpy(m_p, &v, sizeof(T));
        m_p += sizeof(T);
    }

private:
    char* m_p;
};

std::string sanitizeName(const std::string& name) {
    std::string s = name.empty() ? std::string("scalar") : name;
    for (char& c : s)
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
    return s;
}

}  // namespace

void writePlyPoints(const std::string& path, const PointCloud& cloud) {
    const std::size_t n = cloud.size();
    const bool dbl = cloud.origin != glm::dvec3(0.0);
    std::string head = "ply\nformat binary_little_endian 1.0\ncomment written by Fenestra\n";
    head += "element vertex " + std::to_string(n) + "\n";
    const char* pt = dbl ? "double" : "float";
    head += std::string("property ") + pt + " x\nproperty " + pt + " y\nproperty " + pt + " z\n";
    if (cloud.hasNormals()) head += "property float nx\nproperty float ny\nproperty float nz\n";
    if (cloud.hasColors()) head += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (cloud.hasIntensity()) head += "property float intensity\n";
    for (const auto& s : cloud.scalars) head += "property float " + sanitizeName(s.name) + "\n";
    head += "end_header\n";
    std::size_t stride = (dbl ? 24 : 12) + (cloud.hasNormals() ? 12 : 0) + (cloud.hasColors() ? 3 : 0) +
                         (cloud.hasIntensity() ? 4 : 0) + 4 * cloud.scalars.size();
    std::string out;
    const std::size_t total = head.size() + stride * n;
    out.reserve(total);
    adviseHugePages(out.data(), total);
    out.resize(total);
    std::memcpy(out.data(), head.data(), head.size());
    RecordWriter w(out.data() + head.size());
    for (std::size_t i = 0; i < n; ++i) {
        if (dbl) {
            const glm::dvec3 p = cloud.world(i);
            w.put(p.x);
            w.put(p.y);
            w.put(p.z);
        } else {
            w.put(cloud.positions[i].x);
            w.put(cloud.positions[i].y);
            w.put(cloud.positions[i].z);
        }
        if (cloud.hasNormals()) {
            w.put(cloud.normals[i].x);
            w.put(cloud.normals[i].y);
            w.put(cloud.normals[i].z);
        }
        if (cloud.hasColors()) {
            w.put(cloud.colors[i].r);
            w.put(cloud.colors[i].g);
            w.put(cloud.colors[i].b);
        }
        if (cloud.hasIntensity()) w.put(cloud.intensity[i]);
        for (const auto& s : cloud.scalars) w.put(s.values[i]);
    }
    writeFileAtomically(path, out);
}

void writePlyMesh(const std::string& path, const Mesh& mesh) {
    std::size_t maxN = 0;
    for (const auto& f : mesh.faces) maxN = std::max(maxN, f.size());
    const bool wide = maxN > 255;
    std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by Fenestra\n";
    out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
    out += "property double x\nproperty double y\nproperty double z\n";
    // Face labels as an int property plus comment lines naming each id (other readers ignore both).
    const bool labels = !mesh.faces.empty() && mesh.faceLabels.size() == mesh.faces.size();
    std::vector<std::string> names;
    std::vector<std::int32_t> labelIds;
    if (labels) {
        std::map<std::string, std::int32_t> ids;
        for (const auto& l : mesh.faceLabels) {
            const auto it = ids.emplace(l, static_cast<std::int32_t>(names.size()));
            if (it.second) names.push_back(l);
            labelIds.push_back(it.first->second);
        }
        std::string comments;
        for (std::size_t k = 0; k < names.size(); ++k) {
            std::string n = names[k];
            for (char& c : n)
                if (c == '\n' || c == '\r') c = ' ';
            comments += "comment fenestra_label " + std::to_string(k) + " " + n + "\n";
        }
        out.insert(out.find("element vertex"), comments);
    }
    out += "element face " + std::to_string(mesh.faces.size()) + "\n";
    out += wide ? "property list int int vertex_indices\n" : "property list uchar int vertex_indices\n";
    if (labels) out += "property int fenestra_label\n";
    out += "end_header\n";
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        const glm::dvec3 w = mesh.world(static_cast<std::uint32_t>(v));
        put(out, w.x);
        put(out, w.y);
        put(out, w.z);
    }
    for (const auto& f : mesh.faces) {
        if (wide)
            put(out, static_cast<std::int32_t>(f.size()));
        else
            put(out, static_cast<std::uint8_t>(f.size()));
        for (auto i : f) put(out, static_cast<std::int32_t>(i));
        if (labels) put(out, labelIds[static_cast<std::size_t>(&f - mesh.faces.data())]);
    }
    writeFileAtomically(path, out);
}

}  // namespace fenestra::io_detail
