// PCD v0.7 (Point Cloud Library), DATA ascii and binary. binary_compressed (LZF) is refused: it is
// rare outside PCL itself and pcl_convert_pcd_ascii_binary converts it.

#include "io/formats.h"
#include "io/io_detail.h"

namespace fenestra::io_detail {
namespace {

struct PcdField {
    std::string name;
    std::size_t size = 4;
    char type = 'F';  // F float, U unsigned, I signed
    std::size_t count = 1;
    std::size_t offset = 0;  // within a binary record
};

double readPcdValue(const char* p, const PcdField& f) {
    switch (f.type) {
        case 'F': return f.size == 8 ? loadRaw<double>(p) : static_cast<double>(loadRaw<float>(p));
        case 'U':
            switch (f.size) {
                case 1: return static_cast<std::uint8_t>(*p);
                case 2: return loadRaw<std::uint16_t>(p);
                case 4: return loadRaw<std::uint32_t>(p);
                default: return static_cast<double>(loadRaw<std::uint64_t>(p));
            }
        default:
            switch (f.size) {
                case 1: return static_cast<std::int8_t>(*p);
                case 2: return loadRaw<std::int16_t>(p);
                case 4: return loadRaw<std::int32_t>(p);
                default: return static_cast<double>(loadRaw<std::int64_t>(p));
            }
    }
}

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> w;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const std::size_t s = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > s) w.push_back(line.substr(s, i - s));
    }
    return w;
}

bool isColorField(const std::string& n) { return n == "rgb" || n == "rgba"; }

/// Packed PCL colour (0x00RRGGBB in the bits of a float or uint32) to three columns.
void unpackColor(double raw, const PcdField& f, double* out) {
    std::uint32_t bits;
    if (f.type == 'F' && f.size == 4) {
        const float fv = static_cast<float>(raw);
        std::memcpy(&bits, &fv, 4);
    } else {
        bits = static_cast<std::uint32_t>(raw);
    }
    out[0] = (bits >> 16) & 0xFF;
    out[1] = (bits >> 8) & 0xFF;
    out[2] = bits & 0xFF;
}

}  // namespace

PointCloud readPcdPoints(const std::string& path, PointCloudFileInfo& info) {
    const MappedFile file(path);
    const std::string_view data = file.view();
    std::vector<PcdField> fields;
    std::size_t width = 0, height = 1, points = 0;
    bool havePoints = false;
    std::string dataKind;
    std::size_t pos = 0, line = 0;
    auto parseCount = [&](std::string_view w, const std::string& where) {
        std::size_t v = 0;
        const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
        if (r.ec != std::errc() || r.ptr != w.data() + w.size())
            throw ParseError(path, where, quoteToken(w) + " is not a non-negative integer");
        return v;
    };
    while (dataKind.empty()) {
        if (pos >= data.size()) throw ParseError(path, lineWhere(line), "file ends inside the PCD header (no DATA line)");
        const std::size_t eol = data.find('\n', pos);
        const std::size_t e = eol == std::string_view::npos ? data.size() : eol;
        const auto w = words(data.substr(pos, e - pos));
        pos = eol == std::string_view::npos ? data.size() : eol + 1;
        ++line;
        const std::string where = lineWhere(line);
        if (w.empty() || w[0][0] == '#') continue;
        const std::string key(w[0]);
        if (key == "VERSION" || key == "VIEWPOINT") continue;
        if (key == "FIELDS" || key == "COLUMNS") {
            fields.clear();
            for (std::size_t i = 1; i < w.size(); ++i) fields.push_back({std::string(w[i])});
        } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
            if (w.size() - 1 != fields.size())
                throw ParseError(path, where, key + " lists " + std::to_string(w.size() - 1) + " entries for " +
                                                  std::to_string(fields.size()) + " fields");
            for (std::size_t i = 0; i < fields.size(); ++i) {
                if (key == "TYPE") {
                    if (w[i + 1].size() != 1 || std::string_view("FUI").find(w[i + 1][0]) == std::string_view::npos)
                        throw ParseError(path, where, "unknown PCD type " + quoteToken(w[i + 1]));
                    fields[i].type = w[i + 1][0];
                } else if (key == "SIZE") {
                    fields[i].size = parseCount(w[i + 1], where);
                    if (fields[i].size != 1 && fields[i].size != 2 && fields[i].size != 4 && fields[i].size != 8)
                        throw ParseError(path, where, "PCD field size must be 1, 2, 4 or 8");
                } else {
                    // PCL's widest descriptor (SHOT colour) has 1344 elements; a count beyond any
                    // real field would only make the reader allocate names for billions of columns.
                    constexpr std::size_t kMaxCount = 4096;
                    fields[i].count = parseCount(w[i + 1], where);
                    if (fields[i].count < 1 || fields[i].count > kMaxCount)
                        throw ParseError(path, where, "PCD COUNT of field " + quoteToken(fields[i].name) + " is " + std::string(w[i + 1]) +
                                                          ", expected 1 to " + std::to_string(kMaxCount));
                }
            }
        } else if (key == "WIDTH" && w.size() >= 2) {
            width = parseCount(w[1], where);
        } else if (key == "HEIGHT" && w.size() >= 2) {
            height = parseCount(w[1], where);
        } else if (key == "POINTS" && w.size() >= 2) {
            points = parseCount(w[1], where);
            havePoints = true;
        } else if (key == "DATA" && w.size() >= 2) {
            dataKind = std::string(w[1]);
        } else {
            throw ParseError(path, where, "unexpected PCD header line " + quoteToken(w[0]));
        }
    }
    if (dataKind == "binary_compressed")
        throw UnsupportedError(path, "PCD DATA binary_compressed is not supported; convert it with "
                                     "pcl_convert_pcd_ascii_binary <in> <out> 1 (binary)");
    if (dataKind != "ascii" && dataKind != "binary") throw ParseError(path, lineWhere(line), "unknown PCD DATA kind " + quoteToken(dataKind));
    if (!havePoints) points = width * height;
    if (fields.empty()) throw ParseError(path, "", "PCD header has no FIELDS line");

    // Output columns: every field element except padding "_", packed colours as three columns.
    std::vector<std::string> names;
    std::size_t stride = 0, valuesPerPoint = 0;
    for (auto& f : fields) {
        f.offset = stride;
        stride += f.size * f.count;
        valuesPerPoint += f.count;
        if (f.name == "_") continue;
        if (isColorField(f.name) && f.count == 1) {
            names.insert(names.end(), {"red", "green", "blue"});
            continue;
        }
        for (std::size_t c = 0; c < f.count; ++c) names.push_back(f.count == 1 ? f.name : f.name + "_" + std::to_string(c));
    }
    if (!CloudBuilder::hasXyz(names)) throw ParseError(path, "", "PCD file has no x, y and z fields");
    info.properties = names;
    info.format = std::string("PCD ") + dataKind;

    CloudBuilder builder(names);
    builder.reserve(std::min(points, data.size()));
    std::vector<double> raw(valuesPerPoint), row(names.size());
    auto emit = [&]() {
        std::size_t r = 0, v = 0;
        for (const auto& f : fields) {
            if (f.name == "_") {
                v += f.count;
                continue;
            }
            if (isColorField(f.name) && f.count == 1) {
                unpackColor(raw[v++], f, &row[r]);
                r += 3;
                continue;
            }
            for (std::size_t c = 0; c < f.count; ++c) row[r++] = raw[v++];
        }
        builder.add(row.data());
    };
    if (dataKind == "binary") {
        const std::size_t available = data.size() - pos;
        if (stride == 0 || available / stride < points) {
            const std::size_t k = stride ? available / stride : 0;
            throw ParseError(path, byteWhere(data.size()),
                             std::string("file ends ") + (stride && available % stride ? "inside" : "before") + " point " +
                                 std::to_string(k) + " of " + std::to_string(points));
        }
        for (std::size_t i = 0; i < points; ++i) {
            const char* rec = data.data() + pos + i * stride;
            std::size_t v = 0;
            for (const auto& f : fields)
                for (std::size_t c = 0; c < f.count; ++c) raw[v++] = readPcdValue(rec + f.offset + c * f.size, f);
            emit();
        }
    } else {
        const char* p = data.data() + pos;
        const char* end = data.data() + data.size();
        std::size_t got = 0;
        while (got < points) {
            if (p >= end)
                throw ParseError(path, lineWhere(line + 1), "file ends before point " + std::to_string(got) + " of " + std::to_string(points));
            const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
            if (!e) e = end;
            ++line;
            const auto w = words(std::string_view(p, static_cast<std::size_t>(e - p)));
            p = e < end ? e + 1 : end;
            if (w.empty()) continue;
            if (w.size() != valuesPerPoint)
                throw ParseError(path, lineWhere(line),
                                 "expected " + std::to_string(valuesPerPoint) + " values, found " + std::to_string(w.size()));
            for (std::size_t k = 0; k < w.size(); ++k) {
                const char* r = parseDouble(w[k].data(), w[k].data() + w[k].size(), raw[k]);
                if (r != w[k].data() + w[k].size())
                    throw ParseError(path, lineWhere(line) + ", column " + std::to_string(k + 1), quoteToken(w[k]) + " is not a number");
            }
            emit();
            ++got;
        }
    }
    info.droppedPoints = builder.dropped();
    return builder.take();
}

}  // namespace fenestra::io_detail
