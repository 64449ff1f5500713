#include "io/offc_io.h"

#include "model/atomic_file.h"
#include "model/error.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <utility>
#include <vector>

namespace fenestra {

namespace {

// A garbage count must not make us reserve gigabytes; real templates have tens of vertices.
constexpr std::size_t kMaxCount = 10'000'000;

struct Token {
    std::string_view text;
    int column = 1;  // 1-based
};

// One physical line with its number, split into blank-separated tokens on demand.
struct Line {
    std::string_view text;
    int number = 0;

    std::vector<Token> tokens() const {
        std::vector<Token> out;
        std::size_t i = 0;
        while (i < text.size()) {
            while (i < text.size() && isBlank(text[i])) ++i;
            const std::size_t s = i;
            while (i < text.size() && !isBlank(text[i])) ++i;
            if (i > s) out.push_back({text.substr(s, i - s), static_cast<int>(s) + 1});
        }
        return out;
    }
    static bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
};

class OffcParser {
public:
    OffcParser(std::string_view text, const std::string& source) : m_source(source) {
        int number = 0;
        std::size_t p = 0;
        while (p <= text.size()) {
            const std::size_t e = std::min(text.find('\n', p), text.size());
            ++number;
            const std::string_view l = text.substr(p, e - p);
            std::size_t k = 0;
            while (k < l.size() && Line::isBlank(l[k])) ++k;
            if (k < l.size() && l[k] != '#') m_lines.push_back({l, number});
            if (e == text.size()) break;
            p = e + 1;
        }
        m_lastLine = number;
    }

    CodedPlanarMesh parse(const std::string& name) {
        CodedPlanarMesh mesh;
        mesh.name = name;
        if (m_lines.empty()) throw ParseError(m_source, "", "empty file (a template starts with OFFC)");
        std::vector<Token> head = m_lines[0].tokens();
        if (head.empty() || head[0].text != "OFFC")
            throw ParseError(m_source, where(m_lines[0], head.empty() ? 1 : head[0].column),
                             "not an .offc file (it must start with OFFC)");
        std::size_t next = 1;
        head.erase(head.begin());
        int countsLine = m_lines[0].number;
        if (head.empty()) {
            if (next >= m_lines.size()) throw ParseError(m_source, "line " + std::to_string(m_lastLine), "file ends before the counts 'V F E'");
            head = m_lines[next].tokens();
            countsLine = m_lines[next].number;
            ++next;
        }
        if (head.size() != 3)
            throw ParseError(m_source, "line " + std::to_string(countsLine),
                             "expected the three counts 'V F E', found " + std::to_string(head.size()) + " values");
        const Line countLine{{}, countsLine};
        const std::size_t nv = count(countLine, head[0], "the vertex count");
        const std::size_t nf = count(countLine, head[1], "the face count");
        count(countLine, head[2], "the edge count");
        if (nf == 0) throw ParseError(m_source, where(countLine, head[1].column), "a template needs at least one face");

        mesh.vertices.reserve(std::min(nv, m_lines.size()));
        for (std::size_t i = 0; i < nv; ++i, ++next) {
            if (next >= m_lines.size())
                throw ParseError(m_source, "line " + std::to_string(m_lastLine),
                                 "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
            const Line& l = m_lines[next];
            const std::vector<Token> t = l.tokens();
            const std::string what = "vertex " + std::to_string(i);
            if (t.size() < 2 || t.size() > 3)
                throw ParseError(m_source, where(l, 1), "expected 'x y z' or 'x y' for " + what + ", found " + std::to_string(t.size()) + " values");
            Vec2 v{number(l, t[0], what + " x"), number(l, t[1], what + " y")};
            if (t.size() == 3 && number(l, t[2], what + " z") != 0.0)
                throw ParseError(m_source, where(l, t[2].column), what + " has z != 0; a template lies in its XY plane (z = 0)");
            mesh.vertices.push_back(v);
        }

        mesh.faces.reserve(std::min(nf, m_lines.size()));
        CodedPlanarMesh probe;  // the vertices plus one face, to validate faces one at a time
        probe.vertices = mesh.vertices;
        for (std::size_t f = 0; f < nf; ++f, ++next) {
            if (next >= m_lines.size())
                throw ParseError(m_source, "line " + std::to_string(m_lastLine),
                                 "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
            const Line& l = m_lines[next];
            CodedFace face = parseFace(l, f, mesh.vertices.size());
            probe.faces.assign(1, face);
            try {
                validate(probe, "face " + std::to_string(f));
            } catch (const InvalidArgumentError& e) {
                std::string msg = e.what();
                // validate names the probe's only face "face 0"; name the real one.
                const std::string probeName = "face " + std::to_string(f) + ": face 0";
                if (msg.rfind(probeName, 0) == 0) msg = "face " + std::to_string(f) + msg.substr(probeName.size());
                throw ParseError(m_source, "line " + std::to_string(l.number), msg);
            }
            mesh.faces.push_back(std::move(face));
        }
        if (next < m_lines.size())
            throw ParseError(m_source, where(m_lines[next], 1),
                             "unexpected content after the last of " + std::to_string(nf) + " faces (wrong face count?)");
        return mesh;
    }

private:
    CodedFace parseFace(const Line& l, std::size_t f, std::size_t nv) const {
        const std::string what = "face " + std::to_string(f);
        // Only the leading integers are tokenised; the rest of the line is the code string, whose
        // '#' and blanks belong to it.
        std::size_t i = 0;
        auto nextToken = [&](Token& t) {
            while (i < l.text.size() && Line::isBlank(l.text[i])) ++i;
            const std::size_t s = i;
            while (i < l.text.size() && !Line::isBlank(l.text[i])) ++i;
            t = {l.text.substr(s, i - s), static_cast<int>(s) + 1};
            return i > s;
        };
        Token t;
        if (!nextToken(t)) throw ParseError(m_source, where(l, 1), "expected the vertex count of " + what);
        const std::size_t n = count(l, t, "the vertex count of " + what);
        if (n < 3) throw ParseError(m_source, where(l, t.column), what + " has " + std::to_string(n) + " vertices, needs at least 3");
        CodedFace face;
        for (std::size_t k = 0; k < n; ++k) {
            if (!nextToken(t))
                throw ParseError(m_source, where(l, static_cast<int>(l.text.size()) + 1),
                                 what + " ends after " + std::to_string(k) + " of " + std::to_string(n) + " vertex indices");
            const std::size_t v = count(l, t, "a vertex index of " + what);
            if (v >= nv)
                throw ParseError(m_source, where(l, t.column),
                                 what + " refers to vertex " + std::to_string(v) + ", the file has " + std::to_string(nv));
            face.vertices.push_back(static_cast<int>(v));
        }
        while (i < l.text.size() && Line::isBlank(l.text[i])) ++i;
        std::size_t end = l.text.size();
        while (end > i && Line::isBlank(l.text[end - 1])) --end;
        std::string_view codes = l.text.substr(i, end - i);
        int column = static_cast<int>(i) + 1;
        if (!codes.empty() && codes.front() == '"') {
            if (codes.size() < 2 || codes.back() != '"' || codes.substr(1, codes.size() - 2).find('"') != std::string_view::npos) {
                const std::size_t close = codes.find('"', 1);
                if (close == std::string_view::npos)
                    throw ParseError(m_source, where(l, column), "unterminated quoted face code (no closing '\"')");
                std::size_t extra = close + 1;
                while (extra < codes.size() && Line::isBlank(codes[extra])) ++extra;
                throw ParseError(m_source, where(l, column + static_cast<int>(extra)), "unexpected text after the quoted face code");
            }
            codes = codes.substr(1, codes.size() - 2);
            ++column;
        }
        face.codes = parseFaceCodes(codes, m_source, l.number, column);
        return face;
    }

    std::size_t count(const Line& l, const Token& t, const std::string& what) const {
        std::size_t v = 0;
        const auto [p, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
        if (ec != std::errc() || p != t.text.data() + t.text.size())
            throw ParseError(m_source, where(l, t.column), "expected " + what + " (a non-negative integer), found '" + std::string(t.text) + "'");
        if (v > kMaxCount) throw ParseError(m_source, where(l, t.column), what + " " + std::string(t.text) + " is implausibly large");
        return v;
    }

    double number(const Line& l, const Token& t, const std::string& what) const {
        double v = 0.0;
        const char* b = t.text.data();
        const char* e = b + t.text.size();
        if (b < e && *b == '+') ++b;  // from_chars refuses a leading '+', writers emit it
        const auto [p, ec] = std::from_chars(b, e, v);
        if (ec != std::errc() || p != e || !std::isfinite(v))
            throw ParseError(m_source, where(l, t.column), "expected a finite number for " + what + ", found '" + std::string(t.text) + "'");
        return v;
    }

    static std::string where(const Line& l, int column) {
        return "line " + std::to_string(l.number) + ", column " + std::to_string(column);
    }

    const std::string& m_source;
    std::vector<Line> m_lines;  // without blank and comment lines
    int m_lastLine = 0;
};

std::string shortest(double v) {
    char buf[32];
    const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, p) : std::to_string(v);
}

}  // namespace

CodedPlanarMesh parseCodedMesh(std::string_view text, const std::string& source, const std::string& name) {
    return OffcParser(text, source).parse(name);
}

CodedPlanarMesh readCodedMesh(const std::string& path) {
    const std::string text = readFile(path);
    return parseCodedMesh(text, path, std::filesystem::path(path).stem().string());
}

std::string formatCodedMesh(const CodedPlanarMesh& mesh) {
    validate(mesh, "template " + mesh.name);
    std::set<std::pair<int, int>> edges;
    for (const CodedFace& f : mesh.faces)
        for (std::size_t i = 0; i < f.vertices.size(); ++i) {
            const int a = f.vertices[i], b = f.vertices[(i + 1) % f.vertices.size()];
            edges.insert({std::min(a, b), std::max(a, b)});
        }
    // Built by appending only: GCC 12 reports a false -Wrestrict for "literal" + std::string.
    std::string s = "OFFC\n";
    if (!mesh.name.empty() && mesh.name.find('\n') == std::string::npos) s.append("# ").append(mesh.name).append("\n");
    s.append(std::to_string(mesh.vertices.size())).append(" ").append(std::to_string(mesh.faces.size()));
    s.append(" ").append(std::to_string(edges.size())).append("\n");
    for (const Vec2& v : mesh.vertices) s.append(shortest(v.x)).append(" ").append(shortest(v.y)).append(" 0\n");
    for (const CodedFace& f : mesh.faces) {
        s.append(std::to_string(f.vertices.size()));
        for (int v : f.vertices) s.append(" ").append(std::to_string(v));
        s.append(" \"").append(formatFaceCodes(f.codes)).append("\"\n");
    }
    return s;
}

void writeCodedMesh(const std::string& path, const CodedPlanarMesh& mesh) { writeFileAtomically(path, formatCodedMesh(mesh)); }

}  // namespace fenestra
