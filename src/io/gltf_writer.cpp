// glTF 2.0 binary (.glb) through tinygltf (Debian's libtinygltf, image support unused).
// One node per top-level city object (named by its id; id, type and attributes in the node's
// extras), its descendants' geometry merged into it; one primitive per semantic class, each with
// its own material, so a viewer can colour or hide windows. Each object's highest LoD is written.
// Coordinates: glTF is y-up, right-handed, in metres: (x, y, z)_world → (x, z, -y) relative to a
// whole-metre offset near the model's centre, recorded in the scene's extras "fenestra_origin"
// (float positions keep millimetres for models within a few km of it). Polygons (with holes)
// are triangulated by ear clipping in their plane; normals are flat per face.

#include "io/city_formats.h"
#include "io/formats.h"
#include "io/image_io.h"
#include "io/io_detail.h"
#include "io/textured_glb.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <tiny_gltf.h>

#include <cstring>
#include <map>
#include <sstream>

namespace fenestra::io_detail {
namespace {

struct ClassStyle {
    const char* name;
    float r, g, b, a;
};

// Colours in the convention of CityGML viewers (light walls, red roofs, blue glass).
const ClassStyle kStyles[] = {
    {"WallSurface", 0.85f, 0.83f, 0.78f, 1.0f},       {"RoofSurface", 0.70f, 0.25f, 0.18f, 1.0f},
    {"GroundSurface", 0.35f, 0.35f, 0.35f, 1.0f},     {"Window", 0.35f, 0.60f, 0.85f, 0.6f},
    {"Door", 0.45f, 0.30f, 0.18f, 1.0f},              {"ClosureSurface", 0.80f, 0.80f, 0.80f, 0.3f},
    {"OuterFloorSurface", 0.60f, 0.55f, 0.45f, 1.0f}, {"OuterCeilingSurface", 0.65f, 0.62f, 0.55f, 1.0f},
    {"", 0.75f, 0.75f, 0.75f, 1.0f},
};

const ClassStyle& styleOf(const std::string& cls) {
    for (const auto& s : kStyles)
        if (cls == s.name) return s;
    return kStyles[sizeof kStyles / sizeof kStyles[0] - 1];
}

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

/// Ear clipping of one simple (possibly keyhole) polygon given in 2-D, counter-clockwise.
/// Returns triangles as indices into `p`. A polygon that cannot be clipped (self-touching beyond
/// what keyholes do) falls back to a fan for what is left.
std::vector<std::array<std::size_t, 3>> earClip(const std::vector<glm::dvec2>& p) {
    std::vector<std::array<std::size_t, 3>> tris;
    std::vector<std::size_t> idx(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) idx[i] = i;
    std::size_t guard = 0;
    while (idx.size() > 3 && guard < 4 * p.size() * p.size() + 16) {
        bool clipped = false;
        for (std::size_t i = 0; i < idx.size(); ++i, ++guard) {
            const std::size_t a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
            if (cross2(p[a], p[b], p[c]) <= 1e-12) continue;  // reflex or degenerate
            bool inside = false;
            for (std::size_t k : idx) {
                if (k == a || k == b || k == c || p[k] == p[a] || p[k] == p[b] || p[k] == p[c]) continue;
                if (cross2(p[a], p[b], p[k]) >= 0 && cross2(p[b], p[c], p[k]) >= 0 && cross2(p[c], p[a], p[k]) >= 0) {
                    inside = true;
                    break;
                }
            }
            if (inside) continue;
            tris.push_back({a, b, c});
            idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
            clipped = true;
            break;
        }
        if (!clipped) break;
    }
    if (idx.size() == 3) {
        tris.push_back({idx[0], idx[1], idx[2]});
    } else if (idx.size() > 3) {
        for (std::size_t i = 1; i + 1 < idx.size(); ++i) tris.push_back({idx[0], idx[i], idx[i + 1]});
    }
    return tris;
}

struct Primitive {
    std::vector<float> positions, normals;
    std::vector<std::uint32_t> indices;
};

void addFace(Primitive& prim, const std::vector<glm::dvec3>& pts, const glm::dvec3& offset) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const glm::dvec3& a = pts[i];
        const glm::dvec3& b = pts[(i + 1) % pts.size()];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    if (glm::length(n) < 1e-12) return;
    n = glm::normalize(n);
    const glm::dvec3 u = glm::normalize(std::abs(n.z) < 0.9 ? glm::cross(glm::dvec3(0, 0, 1), n) : glm::cross(glm::dvec3(1, 0, 0), n));
    const glm::dvec3 v = glm::cross(n, u);  // (u, v, n) right-handed: the polygon is CCW in (u, v)
    std::vector<glm::dvec2> p2;
    for (const auto& q : pts) p2.emplace_back(glm::dot(q - pts[0], u), glm::dot(q - pts[0], v));
    const auto base = static_cast<std::uint32_t>(prim.positions.size() / 3);
    for (const auto& q : pts) {
        const glm::dvec3 l = q - offset;
        prim.positions.insert(prim.positions.end(), {static_cast<float>(l.x), static_cast<float>(l.z), static_cast<float>(-l.y)});
        prim.normals.insert(prim.normals.end(), {static_cast<float>(n.x), static_cast<float>(n.z), static_cast<float>(-n.y)});
    }
    for (const auto& t : earClip(p2))
        for (auto k : t) prim.indices.push_back(base + static_cast<std::uint32_t>(k));
}

tinygltf::Value toValue(const nlohmann::json& j) {
    if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
    if (j.is_number_integer()) return tinygltf::Value(static_cast<int>(j.get<long long>()));
    if (j.is_number()) return tinygltf::Value(j.get<double>());
    if (j.is_string()) return tinygltf::Value(j.get<std::string>());
    if (j.is_array()) {
        tinygltf::Value::Array a;
        for (const auto& e : j) a.push_back(toValue(e));
        return tinygltf::Value(std::move(a));
    }
    if (j.is_object()) {
        tinygltf::Value::Object o;
        for (const auto& [k, v] : j.items()) o[k] = toValue(v);
        return tinygltf::Value(std::move(o));
    }
    return {};
}


// Appends `n` bytes as a buffer view of buffer 0 (4-byte aligned, as accessors need); target 0 = none
// (images). Returns the view's index.
int addBufferView(tinygltf::Model& gm, const void* data, std::size_t n, int target) {
    auto& bytes = gm.buffers[0].data;
    while (bytes.size() % 4) bytes.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = bytes.size();
    bv.byteLength = n;
    bv.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bytes.insert(bytes.end(), p, p + n);
    gm.bufferViews.push_back(bv);
    return static_cast<int>(gm.bufferViews.size()) - 1;
}

// A float VEC2/VEC3 vertex attribute; `bounds`: with min/max (POSITION needs them).
int addFloatAccessor(tinygltf::Model& gm, const std::vector<float>& v, int components, bool bounds) {
    tinygltf::Accessor a;
    a.bufferView = addBufferView(gm, v.data(), v.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = components == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3;
    a.count = v.size() / static_cast<std::size_t>(components);
    if (bounds) {
        a.minValues.assign(static_cast<std::size_t>(components), 1e30);
        a.maxValues.assign(static_cast<std::size_t>(components), -1e30);
        for (std::size_t i = 0; i < v.size(); ++i) {
            const std::size_t c = i % static_cast<std::size_t>(components);
            a.minValues[c] = std::min(a.minValues[c], static_cast<double>(v[i]));
            a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(v[i]));
        }
    }
    gm.accessors.push_back(a);
    return static_cast<int>(gm.accessors.size()) - 1;
}

int addIndexAccessor(tinygltf::Model& gm, const std::vector<std::uint32_t>& indices) {
    tinygltf::Accessor a;
    a.bufferView = addBufferView(gm, indices.data(), indices.size() * sizeof(std::uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = indices.size();
    gm.accessors.push_back(a);
    return static_cast<int>(gm.accessors.size()) - 1;
}

void writeGlb(tinygltf::Model& gm, const std::string& path) {
    auto& bytes = gm.buffers[0].data;
    while (!bytes.empty() && bytes.size() % 4) bytes.push_back(0);
    if (bytes.empty()) gm.buffers.clear();
    tinygltf::TinyGLTF writer;
    std::ostringstream os;
    if (!writer.WriteGltfSceneToStream(&gm, os, false, true)) throw IoError(path, "tinygltf could not encode the glTF model");
    writeFileAtomically(path, os.str());
}

}  // namespace

void writeGlbModel(const CityModel& model, const std::string& path) {
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& o : model.objects)
        for (const auto& g : o.geometries)
            for (std::size_t v = 0; v < g.mesh.vertices.size(); ++v) {
                lo = glm::min(lo, g.mesh.world(static_cast<std::uint32_t>(v)));
                hi = glm::max(hi, g.mesh.world(static_cast<std::uint32_t>(v)));
            }
    const glm::dvec3 offset = isFinite(lo) ? glm::round((lo + hi) * 0.5) : glm::dvec3(0.0);

    tinygltf::Model gm;
    gm.asset.version = "2.0";
    gm.asset.generator = "Fenestra";
    gm.buffers.emplace_back();
    std::map<std::string, int> materialOf;
    auto material = [&](const std::string& cls) {
        const auto it = materialOf.find(cls);
        if (it != materialOf.end()) return it->second;
        const ClassStyle& s = styleOf(cls);
        tinygltf::Material m;
        m.name = cls.empty() ? "Unclassified" : cls;
        m.pbrMetallicRoughness.baseColorFactor = {s.r, s.g, s.b, s.a};
        m.pbrMetallicRoughness.metallicFactor = 0.0;
        m.pbrMetallicRoughness.roughnessFactor = cls == "Window" ? 0.1 : 0.9;
        if (s.a < 1.0f) m.alphaMode = "BLEND";
        m.doubleSided = false;
        gm.materials.push_back(m);
        return materialOf[cls] = static_cast<int>(gm.materials.size()) - 1;
    };
    auto view = [&](const void* data, std::size_t n, int target) { return addBufferView(gm, data, n, target); };
    tinygltf::Scene scene;
    for (const auto& o : model.objects) {
        if (!o.parents.empty() && model.find(o.parents[0])) continue;  // merged into its top-level object
        std::map<std::string, Primitive> prims;
        for (const auto& id : model.withDescendants(o.id)) {
            const CityObject& d = *model.find(id);
            const CityGeometry* g = d.highestLod();
            if (!g) continue;
            g->validate(d.id + " geometry");
            for (std::size_t f = 0; f < g->mesh.faces.size(); ++f) {
                std::vector<glm::dvec3> pts;
                for (auto v : g->mesh.faces[f]) pts.push_back(g->mesh.world(v));
                if (!g->faceHoles.empty() && !g->faceHoles[f].empty()) {
                    std::vector<std::size_t> outer(pts.size());
                    for (std::size_t k = 0; k < pts.size(); ++k) outer[k] = k;
                    std::vector<std::vector<std::size_t>> holes;
                    for (const auto& h : g->faceHoles[f]) {
                        holes.emplace_back();
                        for (auto v : h) holes.back().push_back(pts.size()), pts.push_back(g->mesh.world(v));
                    }
                    std::vector<glm::dvec3> keyhole;
                    for (auto k : bridgeHoles(pts, outer, holes)) keyhole.push_back(pts[k]);
                    pts = std::move(keyhole);
                }
                addFace(prims[g->mesh.faceLabels.empty() ? std::string() : g->mesh.faceLabels[f]], pts, offset);
            }
        }
        tinygltf::Mesh mesh;
        mesh.name = o.id;
        for (auto& [cls, p] : prims) {
            if (p.indices.empty()) continue;
            tinygltf::Primitive prim;
            prim.attributes["POSITION"] = addFloatAccessor(gm, p.positions, 3, true);
            prim.attributes["NORMAL"] = addFloatAccessor(gm, p.normals, 3, false);
            prim.indices = addIndexAccessor(gm, p.indices);
            prim.material = material(cls);
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.extras = tinygltf::Value(tinygltf::Value::Object{{"semantic", tinygltf::Value(cls.empty() ? std::string("none") : cls)}});
            mesh.primitives.push_back(prim);
        }
        tinygltf::Node node;
        node.name = o.id;
        tinygltf::Value::Object extras{{"id", tinygltf::Value(o.id)}, {"type", tinygltf::Value(o.type)}};
        if (!o.attributes.empty()) extras["attributes"] = toValue(o.attributes);
        node.extras = tinygltf::Value(std::move(extras));
        if (!mesh.primitives.empty()) {
            gm.meshes.push_back(mesh);
            node.mesh = static_cast<int>(gm.meshes.size()) - 1;
        }
        gm.nodes.push_back(node);
        scene.nodes.push_back(static_cast<int>(gm.nodes.size()) - 1);
    }
    scene.extras = tinygltf::Value(tinygltf::Value::Object{
        {"fenestra_origin", tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(offset.x), tinygltf::Value(offset.y), tinygltf::Value(offset.z)})},
        {"crs", tinygltf::Value(model.crs)}});
    gm.scenes.push_back(scene);
    gm.defaultScene = 0;
    writeGlb(gm, path);
}

}  // namespace fenestra::io_detail

namespace fenestra {

void writeTexturedGlb(const std::vector<TexturedGlbMesh>& meshes, const std::string& path, const nlohmann::json& sceneExtras) {
    using io_detail::addFloatAccessor;
    tinygltf::Model gm;
    gm.asset.version = "2.0";
    gm.asset.generator = "Fenestra";
    gm.buffers.emplace_back();
    tinygltf::Scene scene;
    for (const TexturedGlbMesh& m : meshes) {
        const std::string what = path + ": mesh '" + m.name + "'";
        if (m.texcoords.size() != m.positions.size()) throw InvalidArgumentError(what + ": one texcoord per position needed");
        if (m.triangles.size() % 3 != 0) throw InvalidArgumentError(what + ": the triangle list is not a multiple of 3");
        for (std::uint32_t i : m.triangles)
            if (i >= m.positions.size()) throw InvalidArgumentError(what + ": triangle index " + std::to_string(i) + " out of range");
        tinygltf::Node node;
        node.name = m.name;
        if (!m.extras.empty()) node.extras = io_detail::toValue(m.extras);
        if (!m.triangles.empty()) {
            std::vector<glm::dvec3> normals(m.positions.size(), glm::dvec3(0.0));
            for (std::size_t t = 0; t < m.triangles.size(); t += 3) {
                const glm::dvec3 &a = m.positions[m.triangles[t]], &b = m.positions[m.triangles[t + 1]], &c = m.positions[m.triangles[t + 2]];
                const glm::dvec3 n = glm::cross(b - a, c - a);
                for (int k = 0; k < 3; ++k) normals[m.triangles[t + static_cast<std::size_t>(k)]] += n;
            }
            std::vector<float> pos, nor, uv;
            for (std::size_t i = 0; i < m.positions.size(); ++i) {
                // A vertex of no (or only degenerate) triangles still needs a unit normal to validate.
                const double len = glm::length(normals[i]);
                const glm::dvec3 n = len > 1e-300 ? normals[i] / len : glm::dvec3(0.0, 0.0, 1.0);
                pos.insert(pos.end(), {static_cast<float>(m.positions[i].x), static_cast<float>(m.positions[i].y), static_cast<float>(m.positions[i].z)});
                nor.insert(nor.end(), {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)});
                uv.insert(uv.end(), {static_cast<float>(m.texcoords[i].x), static_cast<float>(m.texcoords[i].y)});
            }
            tinygltf::Material mat;
            mat.name = m.name;
            mat.pbrMetallicRoughness.metallicFactor = 0.0;
            mat.pbrMetallicRoughness.roughnessFactor = 1.0;
            if (!m.texture.empty()) {
                const std::string png = encodePngBytes(m.texture, what + " texture");
                tinygltf::Image img;
                img.name = m.name;
                img.mimeType = "image/png";
                img.bufferView = io_detail::addBufferView(gm, png.data(), png.size(), 0);
                gm.images.push_back(img);
                if (gm.samplers.empty()) {
                    tinygltf::Sampler s;
                    s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
                    s.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
                    s.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
                    s.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
                    gm.samplers.push_back(s);
                }
                tinygltf::Texture tex;
                tex.source = static_cast<int>(gm.images.size()) - 1;
                tex.sampler = 0;
                gm.textures.push_back(tex);
                mat.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(gm.textures.size()) - 1;
                mat.pbrMetallicRoughness.baseColorTexture.texCoord = 0;
            }
            gm.materials.push_back(mat);
            tinygltf::Primitive prim;
            prim.attributes["POSITION"] = addFloatAccessor(gm, pos, 3, true);
            prim.attributes["NORMAL"] = addFloatAccessor(gm, nor, 3, false);
            prim.attributes["TEXCOORD_0"] = addFloatAccessor(gm, uv, 2, false);
            prim.indices = io_detail::addIndexAccessor(gm, m.triangles);
            prim.material = static_cast<int>(gm.materials.size()) - 1;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            tinygltf::Mesh mesh;
            mesh.name = m.name;
            mesh.primitives.push_back(prim);
            gm.meshes.push_back(mesh);
            node.mesh = static_cast<int>(gm.meshes.size()) - 1;
        }
        gm.nodes.push_back(node);
        scene.nodes.push_back(static_cast<int>(gm.nodes.size()) - 1);
    }
    if (!sceneExtras.empty()) scene.extras = io_detail::toValue(sceneExtras);
    gm.scenes.push_back(scene);
    gm.defaultScene = 0;
    io_detail::writeGlb(gm, path);
}

}  // namespace fenestra
