#pragma once
// A deliberately small OBJ reader for tests that check what the CLI wrote without going through
// Fenestra's own io layer (the CLI suites link only the model layer): `v` positions and `f` vertex
// indices (0-based; texture/normal indices after '/' are ignored). Vertex is any aggregate with three
// doubles, e.g. a test's own V3 or std::array<double, 3>.

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fenestra::test {

template <class Vertex>
struct ObjFile {
    std::vector<Vertex> vertices;
    std::vector<std::vector<std::uint32_t>> faces;
};

template <class Vertex>
ObjFile<Vertex> readObj(const std::string& path) {
    ObjFile<Vertex> o;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            double x = 0, y = 0, z = 0;
            s >> x >> y >> z;
            o.vertices.push_back(Vertex{x, y, z});
        } else if (tag == "f") {
            std::vector<std::uint32_t> f;
            std::string item;
            while (s >> item) f.push_back(static_cast<std::uint32_t>(std::stoul(item.substr(0, item.find('/')))) - 1);
            o.faces.push_back(std::move(f));
        }
    }
    return o;
}

}  // namespace fenestra::test
