#include "model/coded_mesh.h"

#include "model/error.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace fenestra {

char toSymbol(SculptDirection d) {
    switch (d) {
    case SculptDirection::Into: return '$';
    case SculptDirection::OutOf: return '#';
    case SculptDirection::Up: return 'u';
    case SculptDirection::Down: return 'd';
    case SculptDirection::Left: return 'l';
    case SculptDirection::Right: return 'r';
    }
    return '?';
}

char toSymbol(SculptOp op) { return op == SculptOp::Union ? '+' : '-'; }

namespace {

constexpr std::string_view kMinusSign = "\xE2\x88\x92";  // U+2212 in UTF-8

bool alongNormal(SculptDirection d) { return d == SculptDirection::Into || d == SculptDirection::OutOf; }

// A recursive-descent reader over one face-code string. Columns count characters, not bytes, so a
// message points at the right place in an editor even after a U+2212 minus sign.
class FaceCodeParser {
public:
    FaceCodeParser(std::string_view text, const std::string& source, int line, int column)
        : m_text(text), m_source(source), m_line(line), m_column(column) {}

    std::vector<FaceCode> parse() {
        std::vector<FaceCode> codes;
        skipSpace();
        while (m_pos < m_text.size()) {
            const std::size_t codeStart = m_pos;
            FaceCode c = parseCode();
            if (codes.empty() && !alongNormal(c.direction))
                fail(codeStart, std::string("the first code of a face must go along the face normal ('$' or '#'), not '") +
                                    toSymbol(c.direction) + "'");
            codes.push_back(c);
            skipSpace();
        }
        return codes;
    }

private:
    FaceCode parseCode() {
        FaceCode c;
        expect('{', "'{' starting a code");
        skipSpace();
        if (m_pos < m_text.size() && m_text[m_pos] == '+') {
            c.op = SculptOp::Union;
            ++m_pos;
        } else if (m_pos < m_text.size() && m_text[m_pos] == '-') {
            c.op = SculptOp::Difference;
            ++m_pos;
        } else if (m_text.substr(m_pos, kMinusSign.size()) == kMinusSign) {
            c.op = SculptOp::Difference;
            m_pos += kMinusSign.size();
        } else {
            fail(m_pos, "expected '+' (union) or '-' (difference), found " + describeHere());
        }
        skipSpace();
        expect('(', "'(' before the depth");
        skipSpace();
        const std::size_t depthAt = m_pos;
        c.depth = parseNumber("a depth (metres)");
        if (!(c.depth > 0.0)) fail(depthAt, "depth must be > 0 metres");
        skipSpace();
        expect('/', "'/' between depth and offset");
        skipSpace();
        c.offset = parseNumber("an offset (metres)");
        skipSpace();
        expect(')', "')' after the offset");
        skipSpace();
        if (m_pos >= m_text.size()) fail(m_pos, "expected a direction ('$', '#', 'u', 'd', 'l' or 'r'), found the end of the code");
        switch (m_text[m_pos]) {
        case '$': c.direction = SculptDirection::Into; break;
        case '#': c.direction = SculptDirection::OutOf; break;
        case 'u': c.direction = SculptDirection::Up; break;
        case 'd': c.direction = SculptDirection::Down; break;
        case 'l': c.direction = SculptDirection::Left; break;
        case 'r': c.direction = SculptDirection::Right; break;
        default: fail(m_pos, "expected a direction ('$', '#', 'u', 'd', 'l' or 'r'), found " + describeHere());
        }
        ++m_pos;
        skipSpace();
        expect('}', "'}' closing the code");
        return c;
    }

    // Unsigned decimal: digits [. digits] [e [+-] digits], or . digits. A sign is refused here so
    // "(-0.5/0)" says "expected a depth" rather than accepting a negative extent.
    double parseNumber(const char* what) {
        const std::size_t start = m_pos;
        auto isDigit = [&](std::size_t i) { return i < m_text.size() && m_text[i] >= '0' && m_text[i] <= '9'; };
        std::size_t i = m_pos;
        bool digits = false;
        while (isDigit(i)) { ++i; digits = true; }
        if (i < m_text.size() && m_text[i] == '.') {
            ++i;
            while (isDigit(i)) { ++i; digits = true; }
        }
        if (!digits) fail(start, std::string("expected ") + what + ", found " + describeHere());
        if (i < m_text.size() && (m_text[i] == 'e' || m_text[i] == 'E')) {
            std::size_t j = i + 1;
            if (j < m_text.size() && (m_text[j] == '+' || m_text[j] == '-')) ++j;
            if (!isDigit(j)) fail(j, "expected the digits of an exponent, found " + describeAt(j));
            while (isDigit(j)) ++j;
            i = j;
        }
        double v = 0.0;
        const std::string token(m_text.substr(start, i - start));
        const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
        if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(v))
            fail(start, "'" + token + "' is not a finite number");
        m_pos = i;
        return v;
    }

    void expect(char c, const char* what) {
        if (m_pos < m_text.size() && m_text[m_pos] == c) {
            ++m_pos;
            return;
        }
        fail(m_pos, std::string("expected ") + what + ", found " + describeHere());
    }

    void skipSpace() {
        while (m_pos < m_text.size() && (m_text[m_pos] == ' ' || m_text[m_pos] == '\t' || m_text[m_pos] == '\r' || m_text[m_pos] == '\n'))
            ++m_pos;
    }

    std::string describeHere() const { return describeAt(m_pos); }
    std::string describeAt(std::size_t i) const {
        if (i >= m_text.size()) return "the end of the code";
        const unsigned char ch = static_cast<unsigned char>(m_text[i]);
        if (ch >= 0x20 && ch < 0x7F) return std::string("'") + m_text[i] + "'";
        char buf[16];
        std::snprintf(buf, sizeof buf, "byte 0x%02X", ch);
        return buf;
    }

    [[noreturn]] void fail(std::size_t at, const std::string& what) const {
        int col = m_column;
        for (std::size_t i = 0; i < at && i < m_text.size(); ++i)
            if ((static_cast<unsigned char>(m_text[i]) & 0xC0) != 0x80) ++col;  // skip UTF-8 continuation bytes
        throw ParseError(m_source, "line " + std::to_string(m_line) + ", column " + std::to_string(col), what);
    }

    std::string_view m_text;
    const std::string& m_source;
    int m_line;
    int m_column;
    std::size_t m_pos = 0;
};

std::string formatNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

double signedArea(const CodedPlanarMesh& mesh, const CodedFace& f) {
    double a = 0.0;
    for (std::size_t i = 0; i < f.vertices.size(); ++i) {
        const Vec2& p = mesh.vertices[static_cast<std::size_t>(f.vertices[i])];
        const Vec2& q = mesh.vertices[static_cast<std::size_t>(f.vertices[(i + 1) % f.vertices.size()])];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

CodedPlanarMesh::Bounds boundsOf(const CodedPlanarMesh& mesh, bool holesOnly) {
    CodedPlanarMesh::Bounds b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    bool any = false;
    auto add = [&](const Vec2& p) {
        b.x0 = std::min(b.x0, p.x);
        b.y0 = std::min(b.y0, p.y);
        b.x1 = std::max(b.x1, p.x);
        b.y1 = std::max(b.y1, p.y);
        any = true;
    };
    if (holesOnly) {
        for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
            if (!mesh.isHoleFace(f)) continue;
            for (int v : mesh.faces[f].vertices)
                if (v >= 0 && static_cast<std::size_t>(v) < mesh.vertices.size()) add(mesh.vertices[static_cast<std::size_t>(v)]);
        }
    } else {
        for (const Vec2& p : mesh.vertices) add(p);
    }
    return any ? b : CodedPlanarMesh::Bounds{};
}

}  // namespace

CodedPlanarMesh::Bounds CodedPlanarMesh::bounds() const { return boundsOf(*this, false); }

CodedPlanarMesh::Bounds CodedPlanarMesh::holeBounds() const {
    for (std::size_t f = 0; f < faces.size(); ++f)
        if (isHoleFace(f)) return boundsOf(*this, true);
    return bounds();
}

bool CodedPlanarMesh::isHoleFace(std::size_t face) const {
    if (face >= faces.size() || faces[face].codes.empty()) return false;
    const FaceCode& c = faces[face].codes.front();
    return c.op == SculptOp::Difference && c.direction == SculptDirection::Into;
}

std::vector<FaceCode> parseFaceCodes(std::string_view text, const std::string& source, int line, int column) {
    return FaceCodeParser(text, source, line, column).parse();
}

std::string formatFaceCodes(const std::vector<FaceCode>& codes) {
    std::string s;
    for (const FaceCode& c : codes) {
        s += '{';
        s += toSymbol(c.op);
        s += '(';
        s += formatNumber(c.depth);
        s += '/';
        s += formatNumber(c.offset);
        s += ')';
        s += toSymbol(c.direction);
        s += '}';
    }
    return s;
}

void validate(const CodedPlanarMesh& mesh, const std::string& source) {
    if (mesh.faces.empty()) throw InvalidArgumentError(source + ": the template has no faces");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
        if (!std::isfinite(mesh.vertices[i].x) || !std::isfinite(mesh.vertices[i].y))
            throw InvalidArgumentError(source + ": vertex " + std::to_string(i) + " is not finite");
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
        const CodedFace& face = mesh.faces[f];
        const std::string where = source + ": face " + std::to_string(f);
        if (face.vertices.size() < 3)
            throw InvalidArgumentError(where + " has " + std::to_string(face.vertices.size()) + " vertices, needs at least 3");
        std::set<int> seen;
        for (int v : face.vertices) {
            if (v < 0 || static_cast<std::size_t>(v) >= mesh.vertices.size())
                throw InvalidArgumentError(where + " refers to vertex " + std::to_string(v) + ", the template has " +
                                           std::to_string(mesh.vertices.size()));
            if (!seen.insert(v).second) throw InvalidArgumentError(where + " uses vertex " + std::to_string(v) + " twice");
        }
        const double a = signedArea(mesh, face);
        if (a == 0.0 || !std::isfinite(a)) throw InvalidArgumentError(where + " has zero area");
        if (a < 0.0) throw InvalidArgumentError(where + " is clockwise; faces must be counter-clockwise (x right, y up)");
        for (std::size_t k = 0; k < face.codes.size(); ++k) {
            const FaceCode& c = face.codes[k];
            const std::string cw = where + ", code " + std::to_string(k + 1);
            if (!(c.depth > 0.0) || !std::isfinite(c.depth)) throw InvalidArgumentError(cw + ": depth must be a finite number > 0 metres");
            if (!(c.offset >= 0.0) || !std::isfinite(c.offset)) throw InvalidArgumentError(cw + ": offset must be a finite number >= 0 metres");
            if (k == 0 && !alongNormal(c.direction))
                throw InvalidArgumentError(cw + ": the first code of a face must go along the face normal ('$' or '#')");
        }
    }
}

CodedPlanarMesh rectangleTemplate(const std::string& name, double width, double height, const std::vector<FaceCode>& codes) {
    if (!(width > 0.0) || !(height > 0.0) || !std::isfinite(width) || !std::isfinite(height))
        throw InvalidArgumentError("template " + name + ": width and height must be finite and > 0 metres");
    CodedPlanarMesh m;
    m.name = name;
    m.vertices = {{0, 0}, {width, 0}, {width, height}, {0, height}};
    m.faces.push_back(CodedFace{{0, 1, 2, 3}, codes});
    validate(m, "template " + name);
    return m;
}

CodedPlanarMesh scaledTemplate(const CodedPlanarMesh& mesh, double sx, double sy, const std::string& name) {
    if (!(sx > 0.0) || !(sy > 0.0) || !std::isfinite(sx) || !std::isfinite(sy))
        throw InvalidArgumentError("template " + mesh.name + ": scale factors must be finite and > 0");
    CodedPlanarMesh m = mesh;
    m.name = name;
    for (Vec2& p : m.vertices) {
        p.x *= sx;
        p.y *= sy;
    }
    return m;
}

}  // namespace fenestra
