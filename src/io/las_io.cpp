// LAS 1.0–1.4 (ASPRS), point data formats 0–10, uncompressed or LAZ (decoded by src/io/laz). The point records are fixed-size, so
// the reader maps the file and decodes them in one loop; the layout (which fields exist at which
// offset) is resolved once from the point format and the extra-bytes VLR.

#include "io/formats.h"
#include "io/io_detail.h"
#include "io/laz/laz_reader.h"

#include <array>

namespace fenestra::io_detail {
namespace {

constexpr std::array<std::size_t, 11> kBaseSize{20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

/// One extra dimension (LAS 1.4 extra-bytes VLR, record 4 of "LASF_Spec").
struct ExtraDim {
    std::string name;
    int type = 0;  // 1..10 (u8 i8 u16 i16 u32 i32 u64 i64 f32 f64)
    std::size_t offset = 0;
    double scale = 1.0, offset_ = 0.0;
};

std::size_t extraTypeSize(int t) {
    static constexpr std::size_t sizes[11] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
    return (t >= 1 && t <= 10) ? sizes[t] : 0;
}

double readExtra(const char* p, int t) {
    switch (t) {
        case 1: return static_cast<std::uint8_t>(*p);
        case 2: return static_cast<std::int8_t>(*p);
        case 3: return loadRaw<std::uint16_t>(p);
        case 4: return loadRaw<std::int16_t>(p);
        case 5: return loadRaw<std::uint32_t>(p);
        case 6: return loadRaw<std::int32_t>(p);
        case 7: return static_cast<double>(loadRaw<std::uint64_t>(p));
        case 8: return static_cast<double>(loadRaw<std::int64_t>(p));
        case 9: return loadRaw<float>(p);
        case 10: return loadRaw<double>(p);
        default: return 0.0;
    }
}

std::string fixedString(const char* p, std::size_t n) {
    std::size_t len = 0;
    while (len < n && p[len] != '\0') ++len;
    return std::string(p, len);
}

/// Parses the 192-byte descriptors of an extra-bytes record; `base` is the point format's base size.
void parseExtraBytes(const std::string& path, const char* d, std::size_t len, std::size_t recordStart,
                     std::size_t base, std::size_t recordLength, std::vector<ExtraDim>& dims) {
    std::size_t off = base;
    for (std::size_t k = 0; k + 192 <= len; k += 192) {
        const char* e = d + k;
        const int type = static_cast<std::uint8_t>(e[2]);
        const int options = static_cast<std::uint8_t>(e[3]);
        const std::string name = fixedString(e + 4, 32);
        if (type == 0) {  // undocumented bytes: `options` holds their size
            off += static_cast<std::size_t>(options);
            continue;
        }
        // Types 11–30 are the deprecated 2- and 3-element arrays of types 1–10.
        const int baseType = type <= 10 ? type : ((type - 1) % 10) + 1;
        const int elements = type <= 10 ? 1 : (type <= 20 ? 2 : 3);
        if (type > 30) throw ParseError(path, byteWhere(recordStart + k + 2), "extra dimension '" + name + "' has unknown data type " + std::to_string(type));
        for (int c = 0; c < elements; ++c) {
            ExtraDim dim;
            dim.name = elements == 1 ? name : name + "[" + std::to_string(c) + "]";
            dim.type = baseType;
            dim.offset = off;
            if (options & 8) dim.scale = loadRaw<double>(e + 112 + 8 * c);
            if (options & 16) dim.offset_ = loadRaw<double>(e + 136 + 8 * c);
            if (dim.scale == 0.0) dim.scale = 1.0;
            off += extraTypeSize(baseType);
            dims.push_back(dim);
        }
    }
    if (off > recordLength)
        throw ParseError(path, byteWhere(recordStart),
                         "extra-bytes descriptors need " + std::to_string(off) + " bytes per point, but records are " +
                             std::to_string(recordLength) + " bytes long");
}

}  // namespace

PointCloud readLasPoints(const std::string& path, PointCloudFileInfo& info) {
    const MappedFile file(path);
    return lasRecordsToCloud(path, file.data(), file.size(), nullptr, 0, info);
}

PointCloud lasRecordsToCloud(const std::string& path, const char* d, std::size_t size, const std::uint8_t* records,
                             std::uint64_t recordCount, PointCloudFileInfo& info) {
    if (size < 4 || std::memcmp(d, "LASF", 4) != 0) throw ParseError(path, "byte 0", "not a LAS file (no LASF signature)");
    if (size < 227) throw ParseError(path, byteWhere(size), "file ends inside the LAS header (" + std::to_string(size) + " of 227 bytes)");
    const int major = static_cast<std::uint8_t>(d[24]);
    const int minor = static_cast<std::uint8_t>(d[25]);
    const std::size_t headerSize = loadRaw<std::uint16_t>(d + 94);
    const std::size_t pointOffset = loadRaw<std::uint32_t>(d + 96);
    const std::uint32_t nVlr = loadRaw<std::uint32_t>(d + 100);
    const int formatByte = static_cast<std::uint8_t>(d[104]);
    const std::size_t recordLength = loadRaw<std::uint16_t>(d + 105);
    std::uint64_t count = loadRaw<std::uint32_t>(d + 107);
    if (major != 1 || minor > 4) throw UnsupportedError(path, "LAS version " + std::to_string(major) + "." + std::to_string(minor) + " is not supported (1.0–1.4 are)");
    // LAZ (bit 7 set, LASzip's mark; bit 6 by some old writers): header and VLRs are plain LAS, the
    // point records come from the LAZ decoder (src/io/laz), chunk-parallel.
    const bool compressed = (formatByte & 0xC0) != 0;
    const int format = formatByte & 0x3F;
    if (format > 10) throw UnsupportedError(path, "LAS point data format " + std::to_string(format) + " is not supported (0–10 are)");
    if (headerSize < 227 || headerSize > size) throw ParseError(path, "byte 94", "bad LAS header size " + std::to_string(headerSize));
    if (minor >= 4 && headerSize >= 375) {
        const std::uint64_t count64 = loadRaw<std::uint64_t>(d + 247);
        if (count64 != 0 || count == 0) count = count64;
    }
    const glm::dvec3 scale(loadRaw<double>(d + 131), loadRaw<double>(d + 139), loadRaw<double>(d + 147));
    const glm::dvec3 offset(loadRaw<double>(d + 155), loadRaw<double>(d + 163), loadRaw<double>(d + 171));
    const glm::dvec3 bmax(loadRaw<double>(d + 179), loadRaw<double>(d + 195), loadRaw<double>(d + 211));
    const glm::dvec3 bmin(loadRaw<double>(d + 187), loadRaw<double>(d + 203), loadRaw<double>(d + 219));
    if (!isFinite(scale) || scale.x == 0 || scale.y == 0 || scale.z == 0 || !isFinite(offset))
        throw ParseError(path, "byte 131", "LAS scale factors must be finite and non-zero");
    const std::size_t base = kBaseSize[format];
    if (recordLength < base)
        throw ParseError(path, "byte 105", "point record length " + std::to_string(recordLength) + " is shorter than format " +
                                               std::to_string(format) + " needs (" + std::to_string(base) + ")");

    // Variable length records: only the extra-bytes description matters here.
    std::vector<ExtraDim> extras;
    std::size_t pos = headerSize;
    for (std::uint32_t v = 0; v < nVlr; ++v) {
        if (pos + 54 > size) throw ParseError(path, byteWhere(size), "file ends inside VLR " + std::to_string(v) + " of " + std::to_string(nVlr));
        const std::string user = fixedString(d + pos + 2, 16);
        const int id = loadRaw<std::uint16_t>(d + pos + 18);
        const std::size_t len = loadRaw<std::uint16_t>(d + pos + 20);
        if (pos + 54 + len > size) throw ParseError(path, byteWhere(size), "file ends inside VLR " + std::to_string(v) + " of " + std::to_string(nVlr));
        if (user == "LASF_Spec" && id == 4) parseExtraBytes(path, d + pos + 54, len, pos + 54, base, recordLength, extras);
        pos += 54 + len;
    }
    if (minor >= 4 && headerSize >= 375 && extras.empty()) {
        // LAS 1.4 may put the extra-bytes description in an extended VLR after the points.
        std::uint64_t epos = loadRaw<std::uint64_t>(d + 235);
        const std::uint32_t nE = loadRaw<std::uint32_t>(d + 243);
        for (std::uint32_t v = 0; v < nE && size >= 60 && epos <= size - 60; ++v) {
            const std::string user = fixedString(d + epos + 2, 16);
            const int id = loadRaw<std::uint16_t>(d + epos + 18);
            const std::uint64_t len = loadRaw<std::uint64_t>(d + epos + 20);
            if (len > size - epos - 60) break;  // written this way round so a corrupt length cannot wrap
            if (user == "LASF_Spec" && id == 4)
                parseExtraBytes(path, d + epos + 60, static_cast<std::size_t>(len), static_cast<std::size_t>(epos + 60), base, recordLength, extras);
            epos += 60 + len;
        }
    }
    if (pointOffset < headerSize || pointOffset > size)
        throw ParseError(path, "byte 96", "offset to point data " + std::to_string(pointOffset) + " lies outside the file");
    std::vector<std::uint8_t> decoded;
    if (records) {
        count = recordCount;  // decoded by the caller (e.g. the points of a COPC query)
    } else if (compressed) {
        const laz::LazReader lazFile(path);
        // A damaged LAZ is refused whole (a read never returns part of a file); `info` reports
        // how much of it is readable.
        if (!lazFile.damage().empty()) throw ParseError(path, "", "damaged LAZ: " + lazFile.damage());
        decoded = lazFile.decodeAll();
        count = lazFile.readablePoints();
        records = decoded.data();
    }
    const std::size_t available = records ? static_cast<std::size_t>(count) * recordLength : size - pointOffset;
    if (available / recordLength < count) {
        const std::size_t k = available / recordLength;
        throw ParseError(path, byteWhere(size),
                         std::string("file ends ") + (available % recordLength ? "inside" : "before") + " point " +
                             std::to_string(k) + " of " + std::to_string(count));
    }
    const std::size_t n = static_cast<std::size_t>(count);
    const char* pts = records ? reinterpret_cast<const char*>(records) : d + pointOffset;

    // Layout of the fixed fields.
    const bool legacy = format <= 5;
    const bool hasGps = format == 1 || format >= 3;
    const std::size_t gpsOff = legacy ? 20 : 22;
    const bool hasRgb = format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
    const std::size_t rgbOff = format == 2 ? 20 : (legacy ? 28 : 30);
    const bool hasNir = format == 8 || format == 10;

    // Normals stored as extra dimensions (NormalX/nx/normal_x) become the cloud's normals.
    int normalDim[3] = {-1, -1, -1};
    for (std::size_t k = 0; k < extras.size(); ++k) {
        const Role r = roleOfName(extras[k].name);
        if (r == Role::NX && normalDim[0] < 0) normalDim[0] = static_cast<int>(k);
        if (r == Role::NY && normalDim[1] < 0) normalDim[1] = static_cast<int>(k);
        if (r == Role::NZ && normalDim[2] < 0) normalDim[2] = static_cast<int>(k);
    }
    const bool hasNormals = normalDim[0] >= 0 && normalDim[1] >= 0 && normalDim[2] >= 0;

    PointCloud cloud;
    // Global shift: the header's bounding-box minimum, unless the first point lies outside that box
    // (some writers leave the box zero); then the first point.
    glm::dvec3 ref = bmin;
    if (n > 0) {
        const glm::dvec3 p0(loadRaw<std::int32_t>(pts) * scale.x + offset.x, loadRaw<std::int32_t>(pts + 4) * scale.y + offset.y,
                            loadRaw<std::int32_t>(pts + 8) * scale.z + offset.z);
        const bool inside = isFinite(bmin) && isFinite(bmax) && glm::all(glm::greaterThanEqual(p0, bmin - 1.0)) &&
                            glm::all(glm::lessThanEqual(p0, bmax + 1.0));
        if (!inside) ref = p0;
    }
    cloud.origin = chooseOrigin(ref);
    // Integer coordinates: world = X*scale + offset, so position = X*scale + (offset - origin) in double.
    const glm::dvec3 shift = offset - cloud.origin;

    resizeHuge(cloud.positions, n);
    resizeHuge(cloud.intensity, n);
    std::vector<std::string> props{"x", "y", "z", "intensity", "return_number", "number_of_returns", "classification"};
    auto addScalar = [&](const std::string& name) {
        cloud.scalars.push_back({name, {}});
        resizeHuge(cloud.scalars.back().values, n);
        return cloud.scalars.size() - 1;
    };
    const std::size_t sRet = addScalar("return_number"), sNum = addScalar("number_of_returns"), sCls = addScalar("classification");
    std::size_t sGps = 0, sNir = 0;
    if (hasGps) {
        sGps = addScalar("gps_time");
        props.push_back("gps_time");
    }
    if (hasRgb) props.insert(props.end(), {"red", "green", "blue"});
    if (hasNir) {
        sNir = addScalar("nir");
        props.push_back("nir");
    }
    std::vector<std::size_t> extraSlot(extras.size(), SIZE_MAX);
    for (std::size_t k = 0; k < extras.size(); ++k) {
        props.push_back(extras[k].name);
        const bool isNormal = hasNormals && (static_cast<int>(k) == normalDim[0] || static_cast<int>(k) == normalDim[1] ||
                                             static_cast<int>(k) == normalDim[2]);
        if (!isNormal) extraSlot[k] = addScalar(extras[k].name);
    }
    if (hasNormals) resizeHuge(cloud.normals, n);

    // 16-bit colours: most writers scale 8-bit colours to 0..65535 (kept as the high byte), some
    // store 0..255 as is; the maximum, tracked during the main pass, tells which (rare case: redo).
    if (hasRgb) resizeHuge(cloud.colors, n);
    std::uint16_t maxColor = 0;

    float* ret = cloud.scalars[sRet].values.data();
    float* num = cloud.scalars[sNum].values.data();
    float* cls = cloud.scalars[sCls].values.data();
    float* gps = hasGps ? cloud.scalars[sGps].values.data() : nullptr;
    glm::vec3* outPos = cloud.positions.data();
    float* inten = cloud.intensity.data();
    glm::u8vec3* col = hasRgb ? cloud.colors.data() : nullptr;
    for (std::size_t i = 0; i < n; ++i) {
        const char* r = pts + i * recordLength;
        outPos[i] = glm::vec3(static_cast<float>(loadRaw<std::int32_t>(r) * scale.x + shift.x),
                           static_cast<float>(loadRaw<std::int32_t>(r + 4) * scale.y + shift.y),
                           static_cast<float>(loadRaw<std::int32_t>(r + 8) * scale.z + shift.z));
        inten[i] = loadRaw<std::uint16_t>(r + 12);
        const std::uint8_t flags = static_cast<std::uint8_t>(r[14]);
        if (legacy) {
            ret[i] = flags & 7;
            num[i] = (flags >> 3) & 7;
            cls[i] = static_cast<std::uint8_t>(r[15]) & 31;
        } else {
            ret[i] = flags & 15;
            num[i] = flags >> 4;
            cls[i] = static_cast<std::uint8_t>(r[16]);
        }
        if (gps) gps[i] = static_cast<float>(loadRaw<double>(r + gpsOff));
        if (col) {
            const std::uint16_t cr = loadRaw<std::uint16_t>(r + rgbOff), cg = loadRaw<std::uint16_t>(r + rgbOff + 2),
                                cb = loadRaw<std::uint16_t>(r + rgbOff + 4);
            maxColor = std::max({maxColor, cr, cg, cb});
            col[i] = glm::u8vec3(static_cast<std::uint8_t>(cr >> 8), static_cast<std::uint8_t>(cg >> 8), static_cast<std::uint8_t>(cb >> 8));
        }
    }
    if (col && maxColor <= 255)
        for (std::size_t i = 0; i < n; ++i) {
            const char* c = pts + i * recordLength + rgbOff;
            col[i] = glm::u8vec3(static_cast<std::uint8_t>(loadRaw<std::uint16_t>(c)), static_cast<std::uint8_t>(loadRaw<std::uint16_t>(c + 2)),
                                 static_cast<std::uint8_t>(loadRaw<std::uint16_t>(c + 4)));
        }
    if (hasNir) {
        float* nir = cloud.scalars[sNir].values.data();
        for (std::size_t i = 0; i < n; ++i) nir[i] = loadRaw<std::uint16_t>(pts + i * recordLength + 36);
    }
    for (std::size_t k = 0; k < extras.size(); ++k) {
        const ExtraDim& e = extras[k];
        for (std::size_t i = 0; i < n; ++i) {
            const double v = readExtra(pts + i * recordLength + e.offset, e.type) * e.scale + e.offset_;
            if (extraSlot[k] != SIZE_MAX)
                cloud.scalars[extraSlot[k]].values[i] = static_cast<float>(v);
            else
                cloud.normals[i][static_cast<int>(k) == normalDim[0] ? 0 : (static_cast<int>(k) == normalDim[1] ? 1 : 2)] = static_cast<float>(v);
        }
    }
    info.format = std::string(compressed ? "LAZ " : "LAS ") + std::to_string(major) + "." + std::to_string(minor) + " format " + std::to_string(format);
    info.properties = std::move(props);
    return cloud;
}

}  // namespace fenestra::io_detail
