#include "model/coded_mesh.h"

#include "model/error.h"

#include <gtest/gtest.h>

#include <string>

using namespace fenestra;

namespace {

// The message of the ParseError parseFaceCodes throws for `text` ("" if it parses).
std::string parseMessage(const std::string& text, int line = 1, int column = 1) {
    try {
        parseFaceCodes(text, "t.offc", line, column);
    } catch (const ParseError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(CodedMesh, ParsesThePapersCodes) {
    const auto window = parseFaceCodes("{-(0.5/0)$}");
    ASSERT_EQ(window.size(), 1u);
    EXPECT_EQ(window[0], (FaceCode{SculptOp::Difference, 0.5, 0.0, SculptDirection::Into}));

    const auto balcony = parseFaceCodes("{+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)$}");
    ASSERT_EQ(balcony.size(), 3u);
    EXPECT_EQ(balcony[0], (FaceCode{SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf}));
    EXPECT_EQ(balcony[1], (FaceCode{SculptOp::Difference, 0.5, 0.05, SculptDirection::Down}));
    EXPECT_EQ(balcony[2], (FaceCode{SculptOp::Difference, 0.1, 0.0, SculptDirection::Into}));
}

TEST(CodedMesh, AcceptsWhitespaceUnicodeMinusAndNumberForms) {
    const auto c = parseFaceCodes("  { \xE2\x88\x92 ( .05 / 2 ) $ }\t{+(1e-2/0.)u} ");
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c[0], (FaceCode{SculptOp::Difference, 0.05, 2.0, SculptDirection::Into}));
    EXPECT_EQ(c[1], (FaceCode{SculptOp::Union, 0.01, 0.0, SculptDirection::Up}));
    EXPECT_TRUE(parseFaceCodes("").empty());
    EXPECT_TRUE(parseFaceCodes("   \t").empty());
    for (char d : std::string("$#udlr")) {
        const std::string text = std::string("{-(1/0)$}{+(1/0)") + d + "}";
        EXPECT_EQ(toSymbol(parseFaceCodes(text)[1].direction), d);
    }
}

TEST(CodedMesh, EveryGrammarErrorNamesLineAndColumn) {
    struct Case {
        const char* text;
        int column;          // 1-based column of the offending character (text starts at column 1)
        const char* expect;  // part of the message
    };
    const Case cases[] = {
        {"x", 1, "expected '{'"},
        {"{", 2, "'+' (union) or '-'"},
        {"{*(1/0)$}", 2, "'+' (union) or '-'"},
        {"{-1/0)$}", 3, "'(' before the depth"},
        {"{-(/0)$}", 4, "expected a depth"},
        {"{-(-1/0)$}", 4, "expected a depth"},
        {"{-(abc/0)$}", 4, "expected a depth"},
        {"{-(0/0)$}", 4, "depth must be > 0"},
        {"{-(1 0)$}", 6, "'/' between"},
        {"{-(1/)$}", 6, "expected an offset"},
        {"{-(1/-0.1)$}", 6, "expected an offset"},
        {"{-(1/0$}", 7, "')' after the offset"},
        {"{-(1/0)x}", 8, "expected a direction"},
        {"{-(1/0)", 8, "found the end of the code"},
        {"{-(1/0)$", 9, "'}' closing the code"},
        {"{-(1/0)$}}", 10, "expected '{'"},
        {"{-(1e/0)$}", 6, "exponent"},
        {"{-(1/0)u}", 1, "along the face normal"},
        {"{-(1/0)$} {+(1/0)u}{", 21, "'+' (union) or '-'"},
    };
    for (const Case& c : cases) {
        const std::string msg = parseMessage(c.text);
        EXPECT_NE(msg.find("t.offc: line 1, column " + std::to_string(c.column) + ":"), std::string::npos) << c.text << " -> " << msg;
        EXPECT_NE(msg.find(c.expect), std::string::npos) << c.text << " -> " << msg;
    }
    // The caller's line and column offset the location; a U+2212 counts as one column.
    EXPECT_NE(parseMessage("{-(1/0)x}", 7, 20).find("line 7, column 27:"), std::string::npos);
    EXPECT_NE(parseMessage("{\xE2\x88\x92(1/0)x}", 1, 1).find("column 8:"), std::string::npos);
    EXPECT_NE(parseMessage(std::string("{-(1/0)\x01}")).find("byte 0x01"), std::string::npos);
}

TEST(CodedMesh, FormatParseRoundTrip) {
    const std::vector<FaceCode> codes = {
        {SculptOp::Union, 0.5, 0.0, SculptDirection::OutOf},    {SculptOp::Difference, 0.5, 0.05, SculptDirection::Down},
        {SculptOp::Difference, 0.1, 0.0, SculptDirection::Into}, {SculptOp::Union, 1.25, 0.125, SculptDirection::Left},
        {SculptOp::Union, 2.0, 0.0, SculptDirection::Right},    {SculptOp::Difference, 0.001, 3.0, SculptDirection::Up},
    };
    const std::string text = formatFaceCodes(codes);
    EXPECT_EQ(text.substr(0, 34), "{+(0.5/0)#}{-(0.5/0.05)d}{-(0.1/0)");
    EXPECT_EQ(parseFaceCodes(text), codes);
    EXPECT_EQ(formatFaceCodes(parseFaceCodes(text)), text);
    EXPECT_EQ(formatFaceCodes({}), "");
}

TEST(CodedMesh, BoundsAndHoleBounds) {
    // A frame (union, outward) around a recessed glass pane: fitting aligns with the pane only.
    CodedPlanarMesh m;
    m.name = "framed";
    m.vertices = {{0, 0}, {2, 0}, {2, 3}, {0, 3}, {0.5, 0.5}, {1.5, 0.5}, {1.5, 2.5}, {0.5, 2.5}};
    m.faces.push_back({{0, 1, 2, 3}, parseFaceCodes("{+(0.1/0)#}")});
    m.faces.push_back({{4, 5, 6, 7}, parseFaceCodes("{-(0.3/0)$}")});
    validate(m, "framed");
    EXPECT_EQ(m.bounds(), (CodedPlanarMesh::Bounds{0, 0, 2, 3}));
    EXPECT_EQ(m.holeBounds(), (CodedPlanarMesh::Bounds{0.5, 0.5, 1.5, 2.5}));
    EXPECT_FALSE(m.isHoleFace(0));
    EXPECT_TRUE(m.isHoleFace(1));
    EXPECT_FALSE(m.isHoleFace(5));
    m.faces.pop_back();
    EXPECT_EQ(m.holeBounds(), m.bounds());  // no hole face: the whole template
}

TEST(CodedMesh, ValidateRefusesBrokenTemplates) {
    const CodedPlanarMesh good = rectangleTemplate("T1", 1.2, 1.5, parseFaceCodes("{-(0.3/0)$}"));
    EXPECT_NO_THROW(validate(good, "T1"));
    EXPECT_EQ(good.bounds(), (CodedPlanarMesh::Bounds{0, 0, 1.2, 1.5}));

    auto refused = [&](CodedPlanarMesh m, const std::string& part) {
        try {
            validate(m, "bad.offc");
        } catch (const InvalidArgumentError& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind("bad.offc: ", 0), 0u) << msg;
            EXPECT_NE(msg.find(part), std::string::npos) << msg;
            return;
        }
        ADD_FAILURE() << "accepted, expected: " << part;
    };
    CodedPlanarMesh m = good;
    m.faces.clear();
    refused(m, "no faces");
    m = good;
    m.faces[0].vertices = {0, 1};
    refused(m, "needs at least 3");
    m = good;
    m.faces[0].vertices = {0, 1, 9};
    refused(m, "refers to vertex 9");
    m = good;
    m.faces[0].vertices = {0, 1, -1};
    refused(m, "refers to vertex -1");
    m = good;
    m.faces[0].vertices = {0, 1, 1, 2};
    refused(m, "twice");
    m = good;
    m.faces[0].vertices = {3, 2, 1, 0};
    refused(m, "clockwise");
    m = good;
    m.vertices = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
    refused(m, "zero area");
    m = good;
    m.vertices[2].x = std::nan("");
    refused(m, "not finite");
    m = good;
    m.faces[0].codes[0].depth = 0.0;
    refused(m, "depth");
    m = good;
    m.faces[0].codes[0].offset = -0.1;
    refused(m, "offset");
    m = good;
    m.faces[0].codes[0].direction = SculptDirection::Left;
    refused(m, "face normal");

    EXPECT_THROW(rectangleTemplate("x", 0.0, 1.0, {}), InvalidArgumentError);
    EXPECT_THROW(rectangleTemplate("x", 1.0, -1.0, {}), InvalidArgumentError);
}

TEST(CodedMesh, ScaledTemplateScalesAboutTheOrigin) {
    const CodedPlanarMesh t = rectangleTemplate("T1", 1.0, 2.0, parseFaceCodes("{-(0.3/0)$}"));
    const CodedPlanarMesh s = scaledTemplate(t, 1.2, 0.8, "T1x");
    EXPECT_EQ(s.name, "T1x");
    EXPECT_DOUBLE_EQ(s.bounds().width(), 1.2);
    EXPECT_DOUBLE_EQ(s.bounds().height(), 1.6);
    EXPECT_EQ(s.faces, t.faces);
    EXPECT_THROW(scaledTemplate(t, 0.0, 1.0, "z"), InvalidArgumentError);
}
