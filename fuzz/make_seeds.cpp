// Writes the fuzz seed corpus: `fuzz_make_seeds DIR` fills DIR/<format>/ with a few small, valid
// files per parser. Point clouds and meshes come from one synthetic house (a 10 x 6 x 8 m box with a
// gable roof and a sampled front wall), written by Fenestra's own writers (PLY, XYZ, OBJ, OFF, .offc,
// projects, images) or, for formats Fenestra only reads, formatted here from the same geometry (LAS
// through the tests' LAS writer, PCD, CSV, CityGML, CityJSON). Small on purpose: the fuzzer mutates
// them many thousand times a second.

#if __has_include("io/image_io.h")  // image IO moves from algo/ to io/ (issue 10)
#include "io/image_io.h"
#else
#include "algo/image.h"
#endif
#include "algo/photo/facade_generator.h"
#include "io/las_test_writer.h"
#include "io/mesh_io.h"
#include "io/offc_io.h"
#include "io/point_cloud_io.h"
#include "model/atomic_file.h"
#include "model/editing.h"
#include "model/project_file.h"
#include "model/session.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace fenestra;
namespace fs = std::filesystem;

namespace {

fs::path g_root;

std::string out(const std::string& format, const std::string& name) {
    fs::create_directories(g_root / format);
    return (g_root / format / name).string();
}

void put(const std::string& format, const std::string& name, const std::string& content) {
    writeFileAtomically(out(format, name), content);
}

/// 24 points on the front wall (y = 0) with normals, colours and intensity.
PointCloud wallCloud() {
    PointCloud c;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 4; ++j) {
            c.positions.push_back({1.5f * i, 0.0f, 2.0f * j});
            c.normals.push_back({0, -1, 0});
            c.colors.push_back({static_cast<unsigned char>(40 * i), static_cast<unsigned char>(60 * j), 128});
            c.intensity.push_back(static_cast<float>(100 * i + j));
        }
    return c;
}

Mesh house() {
    Mesh m;
    m.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 6, 0}, {0, 6, 0}, {0, 0, 8}, {10, 0, 8}, {10, 6, 8}, {0, 6, 8}, {0, 3, 11}, {10, 3, 11}};
    m.faces = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 9, 8}, {6, 7, 8, 9}, {5, 6, 9}, {7, 4, 8}};
    m.faceLabels = {"GroundSurface", "WallSurface", "WallSurface", "WallSurface", "WallSurface",
                    "RoofSurface",   "RoofSurface", "WallSurface", "WallSurface"};
    return m;
}

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", v);
    return b;
}

void pointSeeds() {
    const PointCloud c = wallCloud();
    writePointCloud(out("ply", "cloud_binary.ply"), c);
    writeMesh(out("ply", "house_mesh.ply"), house());
    std::string ascii = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(c.size()) +
                        "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                        "property uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (std::size_t i = 0; i < c.size(); ++i)
        ascii += num(c.positions[i].x) + " " + num(c.positions[i].y) + " " + num(c.positions[i].z) + " " + std::to_string(c.colors[i].x) +
                 " " + std::to_string(c.colors[i].y) + " " + std::to_string(c.colors[i].z) + "\n";
    put("ply", "ascii_with_face.ply", ascii + "3 0 1 2\n");

    writePointCloud(out("xyz", "cloud.xyz"), c);
    std::string csv = "x,y,z,intensity\n";
    for (std::size_t i = 0; i < c.size(); ++i)
        csv += num(c.positions[i].x) + "," + num(c.positions[i].y) + "," + num(c.positions[i].z) + "," + num(c.intensity[i]) + "\n";
    put("xyz", "cloud.csv", csv);

    for (int format : {0, 2, 6, 7}) {
        test::LasSpec spec;
        spec.minor = format >= 6 ? 4 : 2;
        spec.format = format;
        spec.offset = {690000.0, 5336000.0, 500.0};
        for (std::size_t i = 0; i < c.size(); ++i) {
            spec.points.push_back(spec.offset + glm::dvec3(c.positions[i]));
            spec.intensity.push_back(static_cast<std::uint16_t>(c.intensity[i]));
            spec.rgb.push_back({static_cast<std::uint16_t>(c.colors[i].x * 257), static_cast<std::uint16_t>(c.colors[i].y * 257),
                                static_cast<std::uint16_t>(c.colors[i].z * 257)});
            spec.classification.push_back(6);
        }
        if (format == 6) {
            test::LasExtraDim d;
            d.name = "range";
            d.type = 4;
            d.scale = 0.01;
            for (std::size_t i = 0; i < c.size(); ++i) d.values.push_back(static_cast<double>(i));
            spec.extras.push_back(d);
        }
        put("las", "format" + std::to_string(format) + ".las", test::makeLas(spec));
    }
    writePointCloud(out("laz", "cloud.laz"), c);  // Fenestra's LAZ writer (compressor 3)

    const std::string head = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
                             std::to_string(c.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(c.size()) + "\nDATA ";
    std::string pcdAscii = head + "ascii\n", pcdBinary = head + "binary\n";
    for (std::size_t i = 0; i < c.size(); ++i) {
        pcdAscii += num(c.positions[i].x) + " " + num(c.positions[i].y) + " " + num(c.positions[i].z) + " " + num(c.intensity[i]) + "\n";
        const float v[4] = {c.positions[i].x, c.positions[i].y, c.positions[i].z, c.intensity[i]};
        pcdBinary.append(reinterpret_cast<const char*>(v), sizeof v);
    }
    put("pcd", "ascii.pcd", pcdAscii);
    put("pcd", "binary.pcd", pcdBinary);
}

std::string gmlRing(const Mesh& m, const std::vector<std::uint32_t>& f) {
    std::string s = "<gml:LinearRing><gml:posList>";
    for (std::size_t i = 0; i <= f.size(); ++i) {
        const auto p = m.vertices[f[i % f.size()]] + glm::dvec3(690000, 5336000, 500);
        s += num(p.x) + " " + num(p.y) + " " + num(p.z) + " ";
    }
    return s + "</gml:posList></gml:LinearRing>";
}

void meshSeeds() {
    const Mesh m = house();
    writeMesh(out("obj", "house.obj"), m);
    writeMesh(out("off", "house.off"), m);

    std::string gml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" "
                      "xmlns:bldg=\"http://www.opengis.net/citygml/building/2.0\" xmlns:gml=\"http://www.opengis.net/gml\">\n"
                      "<core:cityObjectMember><bldg:Building gml:id=\"B1\">";
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        const std::string& t = m.faceLabels[f];
        gml += "<bldg:boundedBy><bldg:" + t + "><bldg:lod2MultiSurface><gml:MultiSurface><gml:surfaceMember><gml:Polygon><gml:exterior>" +
               gmlRing(m, m.faces[f]) + "</gml:exterior>";
        if (f == 1) {  // a window hole in the front wall
            Mesh h;
            h.vertices = {{4, 0, 2}, {4, 0, 4}, {6, 0, 4}, {6, 0, 2}};
            gml += "<gml:interior>" + gmlRing(h, {0, 1, 2, 3}) + "</gml:interior>";
        }
        gml += "</gml:Polygon></gml:surfaceMember></gml:MultiSurface></bldg:lod2MultiSurface></bldg:" + t + "></bldg:boundedBy>";
    }
    put("citygml", "house_lod2.gml", gml + "</bldg:Building></core:cityObjectMember></core:CityModel>\n");

    std::string cj = R"({"type": "CityJSON", "version": "2.0", "transform": {"scale": [0.001, 0.001, 0.001], "translate": [690000.0, 5336000.0, 500.0]},
"metadata": {"referenceSystem": "https://www.opengis.net/def/crs/EPSG/0/25832"},
"CityObjects": {"b1": {"type": "Building", "geometry": [{"type": "Solid", "lod": "2.2", "boundaries": [[)";
    std::string sem;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        cj += f ? ", [[" : "[[";
        for (std::size_t i = 0; i < m.faces[f].size(); ++i) cj += (i ? "," : "") + std::to_string(m.faces[f][i]);
        cj += "]]";
        sem += (f ? "," : "") + std::string(m.faceLabels[f] == "GroundSurface" ? "0" : m.faceLabels[f] == "RoofSurface" ? "1" : "2");
    }
    cj += R"(]], "semantics": {"surfaces": [{"type": "GroundSurface"}, {"type": "RoofSurface"}, {"type": "WallSurface"}], "values": [[)" + sem +
          "]]}}]}},\n\"vertices\": [";
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        cj += (v ? "," : "") + std::string("[") + std::to_string(static_cast<int>(m.vertices[v].x * 1000)) + "," +
              std::to_string(static_cast<int>(m.vertices[v].y * 1000)) + "," + std::to_string(static_cast<int>(m.vertices[v].z * 1000)) + "]";
    put("cityjson", "house.city.json", cj + "]}\n");
}

void modelSeeds(const fs::path& source) {
    // Templates: the bundled sample window, as Fenestra's own writer formats it.
    put("offc", "sample_window.offc", formatCodedMesh(readCodedMesh((source / "assets/templates/sample_window.offc").string())));
    put("offc", "arch_door.offc", formatCodedMesh(readCodedMesh((source / "assets/templates/arch_door.offc").string())));

    // A project: one façade split into floors and bays, attributes, a polygon, a group and a sync-group.
    Session s;
    Facade f;
    f.name = "seed";
    f.imagePath = (g_root / "project" / "facade.png").string();
    f.imageWidth = 400;
    f.imageHeight = 300;
    const NodeId root = addFacade(s.undoStack(), f);
    splitAt(s.undoStack(), root, SplitDirection::Horizontal, 150);
    const auto& doc = s.document();
    const NodeId top = doc.tree().shape(root).children.at(0), bottom = doc.tree().shape(root).children.at(1);
    splitAt(s.undoStack(), top, SplitDirection::Vertical, 200);
    AttributeEdit e;
    e.depth = std::optional<double>(-0.2);
    e.semantic = SemanticClass::Window;
    e.extraSet = {{"note", "seed"}};
    setAttributes(s.undoStack(), {bottom}, e);
    addPolygon(s.undoStack(), bottom, Polygon{{{0.1, 0.2}, {0.4, 0.2}, {0.25, 0.8}}});
    createGroup(s.undoStack(), "floors", {top, bottom});
    const auto& bays = doc.tree().shape(top).children;
    createSyncGroup(s.undoStack(), "bays", {bays.at(0), bays.at(1)});
    saveProject(s.document(), out("project", "facade.fenestra"));

    put("script", "session.txt", readFile((source / "assets/sample_session.txt").string()));
    put("script", "quoted.txt", "# quotes and named arguments\nopen-image \"my facade.png\" metres-per-pixel=0.012\nautosplit 0 dir=h k=3\n"
                                "select-cluster 0/1 level=1\nset class=window depth=-6 note=\"two words\"\n");

    FacadeParams p;
    p.width = 48;
    p.height = 36;
    p.floors = 2;
    p.columns = 2;
    p.marginTop = p.marginBottom = p.marginLeft = p.marginRight = 4;
    p.windowWidth = 12;
    p.windowHeight = 10;
    p.frameWidth = 1;
    const ImageRgb8 img = generateFacade(p).image;
    saveImage(out("image", "facade.png"), img);
    saveImage(out("image", "facade.jpg"), img);
    saveImage(out("image", "facade.bmp"), img);
    ImageGray8 gray(16, 12);
    for (std::size_t i = 0; i < gray.data.size(); ++i) gray.data[i] = static_cast<std::uint8_t>(i * 7);
    saveImage(out("image", "gray.png"), gray);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: fuzz_make_seeds OUT_DIR SOURCE_DIR\n");
        return 2;
    }
    g_root = argv[1];
    try {
        pointSeeds();
        meshSeeds();
        modelSeeds(argv[2]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz_make_seeds: %s\n", e.what());
        return 1;
    }
    return 0;
}
