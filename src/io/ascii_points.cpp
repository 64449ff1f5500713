// ASCII point columns (.xyz .txt .pts .csv). Real exports differ in every detail, so the layout is
// detected rather than configured; docs/formats.md lists the rules. Values are parsed with
// std::from_chars straight from the memory-mapped file (no streams, no per-line allocation).

#include "io/formats.h"
#include "io/io_detail.h"
#include "model/atomic_file.h"

#include <array>

namespace fenestra::io_detail {
namespace {

struct Line {
    const char* begin;
    const char* end;  // without '\r' '\n'
};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

Line trim(Line l) {
    while (l.begin < l.end && isSpace(*l.begin)) ++l.begin;
    while (l.end > l.begin && isSpace(l.end[-1])) --l.end;
    return l;
}

bool isCommentStart(Line l) {
    const std::size_t n = static_cast<std::size_t>(l.end - l.begin);
    if (n == 0) return false;
    if (*l.begin == '#' || *l.begin == '%' || *l.begin == '!') return true;
    return n >= 2 && l.begin[0] == '/' && l.begin[1] == '/';
}

Line stripComment(Line l) {
    while (l.begin < l.end && (*l.begin == '#' || *l.begin == '%' || *l.begin == '!' || *l.begin == '/')) ++l.begin;
    return trim(l);
}

/// Splits on `sep` (',' ';') or on runs of blanks when sep == ' '. Empty fields are kept for ',' ';'.
template <class F>
void forEachField(Line l, char sep, F&& f) {
    const char* p = l.begin;
    if (sep == ' ') {
        while (true) {
            while (p < l.end && (*p == ' ' || *p == '\t')) ++p;
            if (p >= l.end) return;
            const char* s = p;
            while (p < l.end && *p != ' ' && *p != '\t') ++p;
            f(s, p);
        }
    }
    while (true) {
        const char* s = p;
        while (p < l.end && *p != sep) ++p;
        const char* e = p;
        while (s < e && (*s == ' ' || *s == '\t')) ++s;
        while (e > s && (e[-1] == ' ' || e[-1] == '\t')) --e;
        f(s, e);
        if (p >= l.end) return;
        ++p;
    }
}

char detectSeparator(Line l) {
    for (const char* p = l.begin; p < l.end; ++p)
        if (*p == ',') return ',';
    for (const char* p = l.begin; p < l.end; ++p)
        if (*p == ';') return ';';
    return ' ';
}

/// Number of fields if every field is a number, else 0.
std::size_t countNumbers(Line l, char sep) {
    std::size_t n = 0;
    bool ok = true;
    forEachField(l, sep, [&](const char* s, const char* e) {
        double v;
        if (parseDouble(s, e, v) != e || s == e) ok = false;
        ++n;
    });
    return ok ? n : 0;
}

bool isIntegerLine(Line l) {
    if (l.begin == l.end) return false;
    for (const char* p = l.begin; p < l.end; ++p)
        if (*p < '0' || *p > '9') return false;
    return true;
}

std::vector<std::string> headerNames(Line l, char sep) {
    std::vector<std::string> names;
    // Headers are often separated differently from the data ("X Y Z" above comma data), so split
    // on the data separator and on blanks.
    const char* p = l.begin;
    while (p < l.end) {
        while (p < l.end && (*p == sep || *p == ' ' || *p == '\t' || *p == ',' || *p == ';')) ++p;
        const char* s = p;
        while (p < l.end && *p != sep && *p != ' ' && *p != '\t' && *p != ',' && *p != ';') ++p;
        if (p > s) {
            std::string name(s, p);
            if (name.size() >= 2 && (name.front() == '"' || name.front() == '\'') && name.back() == name.front())
                name = name.substr(1, name.size() - 2);
            names.push_back(name);
        }
    }
    return names;
}

const char* separatorName(char sep) {
    switch (sep) {
        case ',': return "comma";
        case ';': return "semicolon";
        default: return "blank";
    }
}

}  // namespace

PointCloud readAsciiPoints(const std::string& path, PointCloudFileInfo& info) {
    const MappedFile file(path);
    const char* const data = file.data();
    const char* const end = data + file.size();
    const char* p = data;
    std::size_t lineNo = 0;
    auto nextLine = [&](Line& l) {
        if (p >= end) return false;
        const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        if (!e) e = end;
        l = {p, e};
        p = e < end ? e + 1 : end;
        ++lineNo;
        return true;
    };

    // Preamble: comments, a header line with names, a point-count line (PTS), in any order.
    Line header{nullptr, nullptr};
    Line first{nullptr, nullptr};
    std::size_t firstLineNo = 0;
    char sep = ' ';
    std::size_t columns = 0;
    Line l;
    while (nextLine(l)) {
        l = trim(l);
        if (l.begin == l.end) continue;
        if (isCommentStart(l)) {
            const Line c = stripComment(l);
            if (c.begin != c.end) header = c;
            continue;
        }
        sep = detectSeparator(l);
        const std::size_t n = countNumbers(l, sep);
        if (n == 0) {
            header = l;  // names without a comment marker ("x y z c", "X,Y,Z,Intensity")
            continue;
        }
        if (n == 1 && isIntegerLine(l)) continue;  // a count line (PTS); not trusted, see docs
        if (n < 3)
            throw ParseError(path, lineWhere(lineNo),
                             "expected at least 3 numbers (x y z), found " + std::to_string(n));
        first = l;
        firstLineNo = lineNo;
        columns = n;
        break;
    }
    if (!first.begin) throw ParseError(path, "", "no point data (expected lines of at least 3 numbers x y z)");

    // Column names: the header when it names every column and includes x, y, z; else by count.
    std::vector<std::string> names;
    if (header.begin) {
        auto h = headerNames(header, sep);
        if (h.size() == columns && CloudBuilder::hasXyz(h)) names = std::move(h);
    }
    if (names.empty()) {
        names = {"x", "y", "z"};
        // Sample the first lines to tell colours from normals in the 6- and 7-column layouts.
        std::vector<std::array<double, 7>> sample;
        {
            const char* q = first.begin;
            std::size_t taken = 0;
            while (q < end && taken < 200) {
                const char* e = static_cast<const char*>(std::memchr(q, '\n', static_cast<std::size_t>(end - q)));
                if (!e) e = end;
                Line s = trim({q, e});
                q = e < end ? e + 1 : end;
                if (s.begin == s.end || isCommentStart(s)) continue;
                std::array<double, 7> row{};
                std::size_t k = 0;
                forEachField(s, sep, [&](const char* a, const char* b) {
                    if (k < 7) parseDouble(a, b, row[k]);
                    ++k;
                });
                sample.push_back(row);
                ++taken;
            }
        }
        auto allColor = [&](std::size_t c0) {
            for (const auto& r : sample)
                for (std::size_t c = c0; c < c0 + 3; ++c)
                    if (!(r[c] >= 0 && r[c] <= 255 && r[c] == std::floor(r[c]))) return false;
            return true;
        };
        auto allUnit = [&](std::size_t c0) {
            for (const auto& r : sample)
                for (std::size_t c = c0; c < c0 + 3; ++c)
                    if (!(std::abs(r[c]) <= 1.0 + 1e-6)) return false;
            return true;
        };
        if (columns == 4) {
            names.push_back("intensity");
        } else if (columns == 6 && allColor(3)) {
            names.insert(names.end(), {"red", "green", "blue"});
        } else if (columns == 6 && allUnit(3)) {
            names.insert(names.end(), {"nx", "ny", "nz"});
        } else if (columns == 7 && allColor(4)) {
            names.insert(names.end(), {"intensity", "red", "green", "blue"});
        }
        for (std::size_t c = names.size(); c < columns; ++c) names.push_back("column_" + std::to_string(c + 1));
    }

    CloudBuilder builder(names);
    const std::size_t firstLen = static_cast<std::size_t>(first.end - first.begin) + 1;
    builder.reserve(static_cast<std::size_t>(end - first.begin) / firstLen + 16);
    std::vector<double> row(columns);
    auto parseRow = [&](Line s, std::size_t no) {
        std::size_t k = 0;
        forEachField(s, sep, [&](const char* a, const char* b) {
            if (k < columns) {
                const char* r = parseDouble(a, b, row[k]);
                if (r != b || a == b)
                    throw ParseError(path, lineWhere(no) + ", column " + std::to_string(k + 1),
                                     (a == b ? std::string("empty value") : quoteToken(std::string_view(a, b - a)) + " is not a number"));
            }
            ++k;
        });
        if (k != columns)
            throw ParseError(path, lineWhere(no),
                             "expected " + std::to_string(columns) + " values, found " + std::to_string(k));
        builder.add(row.data());
    };
    parseRow(first, firstLineNo);
    while (nextLine(l)) {
        l = trim(l);
        if (l.begin == l.end || isCommentStart(l)) continue;
        parseRow(l, lineNo);
    }
    info.format = std::string("ASCII columns (") + separatorName(sep) + "-separated, " + std::to_string(columns) + " columns)";
    info.properties = names;
    info.droppedPoints = builder.dropped();
    return builder.take();
}

namespace {

void appendNumber(std::string& out, double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void appendNumber(std::string& out, float v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

}  // namespace

void writeXyzPoints(const std::string& path, const PointCloud& cloud) {
    std::string out = "//x y z";
    if (cloud.hasNormals()) out += " nx ny nz";
    if (cloud.hasColors()) out += " red green blue";
    if (cloud.hasIntensity()) out += " intensity";
    for (const auto& s : cloud.scalars) {
        std::string name = s.name.empty() ? "scalar" : s.name;
        for (char& c : name)
            if (c == ' ' || c == '\t' || c == ',' || c == ';') c = '_';
        out += " " + name;
    }
    out += "\n";
    out.reserve(out.size() + cloud.size() * 48);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const glm::dvec3 w = cloud.world(i);
        appendNumber(out, w.x);
        out += ' ';
        appendNumber(out, w.y);
        out += ' ';
        appendNumber(out, w.z);
        if (cloud.hasNormals())
            for (int k = 0; k < 3; ++k) {
                out += ' ';
                appendNumber(out, cloud.normals[i][k]);
            }
        if (cloud.hasColors())
            for (int k = 0; k < 3; ++k) {
                out += ' ';
                out += std::to_string(cloud.colors[i][k]);
            }
        if (cloud.hasIntensity()) {
            out += ' ';
            appendNumber(out, cloud.intensity[i]);
        }
        for (const auto& s : cloud.scalars) {
            out += ' ';
            appendNumber(out, s.values[i]);
        }
        out += '\n';
    }
    writeFileAtomically(path, out);
}

}  // namespace fenestra::io_detail
