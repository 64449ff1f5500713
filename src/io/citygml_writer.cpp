// CityGML 2.0 writer: plain XML text (no libcitygml, which only reads). Layout per building:
//   gen:*Attribute, bldg typed attributes, lodNSolid / lodNMultiSurface (polygons without a
//   semantic surface inline, the others xlinked), outerBuildingInstallation, boundedBy (each
//   semantic surface with its polygons in lodNMultiSurface and its openings), consistsOfBuildingPart,
//   address — in the element order of building.xsd's AbstractBuildingType.
// gml:ids must be xs:ID (NCName): ids that are not (e.g. starting with a digit) get a '_' prefix
// and duplicates a suffix; surface and polygon ids missing in the model are generated from the
// object id. Windows/Doors nest in the boundary surface named by SemanticSurface::parent; an
// opening without a parent surface gets a WallSurface of its own (boundedBy needs one), and
// LoD1 semantics (not allowed by CityGML) are written as plain polygons.

#include "io/city_formats.h"
#include "io/io_detail.h"
#include "model/atomic_file.h"
#include "model/error.h"

#include <cstdio>
#include <functional>
#include <map>
#include <set>

namespace fenestra::io_detail {
namespace {

using nlohmann::json;

std::string escape(const std::string& s) {
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            case '\'': o += "&apos;"; break;
            default:
                // Control characters are not allowed in XML 1.0.
                if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') continue;
                o += c;
        }
    }
    return o;
}

bool isNcName(const std::string& s) {
    if (s.empty()) return false;
    auto start = [](unsigned char c) { return std::isalpha(c) || c == '_' || c >= 0x80; };
    auto rest = [&](unsigned char c) { return start(c) || std::isdigit(c) || c == '-' || c == '.'; };
    if (!start(static_cast<unsigned char>(s[0]))) return false;
    for (char c : s)
        if (!rest(static_cast<unsigned char>(c))) return false;
    return true;
}

class Ids {
public:
    std::string make(const std::string& wanted) {
        std::string id;
        for (char c : wanted) id += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || static_cast<unsigned char>(c) >= 0x80) ? c : '_';
        if (!isNcName(id)) id = "_" + id;
        if (id != wanted) ++m_changed;
        std::string u = id;
        for (int k = 2; !m_used.insert(u).second; ++k) u = id + "_" + std::to_string(k);
        return u;
    }
    std::size_t changed() const { return m_changed; }

private:
    std::set<std::string> m_used;
    std::size_t m_changed = 0;
};

const std::set<std::string>& boundaryClasses() {
    static const std::set<std::string> s = {"WallSurface",  "RoofSurface",         "GroundSurface",       "ClosureSurface",       "FloorSurface",
                                            "CeilingSurface", "InteriorWallSurface", "OuterCeilingSurface", "OuterFloorSurface"};
    return s;
}

/// Typed bldg: properties of AbstractBuildingType in schema order; other attributes are generic.
const std::vector<std::string>& typedBuildingAttributes() {
    static const std::vector<std::string> a = {"class", "function", "usage", "yearOfConstruction", "yearOfDemolition", "roofType",
                                               "measuredHeight", "storeysAboveGround", "storeysBelowGround"};
    return a;
}

struct Writer {
    std::string out;
    Ids ids;
    std::size_t droppedNull = 0, lod1Semantics = 0, lod0 = 0, sameLodDropped = 0;
    const CityModel& model;

    explicit Writer(const CityModel& m) : model(m) {}

    void posList(const CityGeometry& g, const std::vector<std::uint32_t>& ring) {
        out += "<gml:LinearRing><gml:posList srsDimension=\"3\">";
        char buf[96];
        for (std::size_t i = 0; i <= ring.size(); ++i) {
            const glm::dvec3 w = g.mesh.world(ring[i % ring.size()]);
            std::snprintf(buf, sizeof buf, "%s%.17g %.17g %.17g", i ? " " : "", w.x, w.y, w.z);
            out += buf;
        }
        out += "</gml:posList></gml:LinearRing>";
    }

    void polygon(const CityGeometry& g, std::size_t f, const std::string& id) {
        out += "<gml:Polygon gml:id=\"" + escape(id) + "\"><gml:exterior>";
        posList(g, g.mesh.faces[f]);
        out += "</gml:exterior>";
        if (!g.faceHoles.empty())
            for (const auto& h : g.faceHoles[f]) {
                out += "<gml:interior>";
                posList(g, h);
                out += "</gml:interior>";
            }
        out += "</gml:Polygon>";
    }

    void genericAttribute(const std::string& name, const json& v) {
        const std::string n = escape(name);
        if (v.is_null()) {
            ++droppedNull;
            return;
        }
        if (v.is_number_integer() || v.is_number_unsigned())
            out += "<gen:intAttribute name=\"" + n + "\"><gen:value>" + v.dump() + "</gen:value></gen:intAttribute>\n";
        else if (v.is_number_float())
            out += "<gen:doubleAttribute name=\"" + n + "\"><gen:value>" + v.dump() + "</gen:value></gen:doubleAttribute>\n";
        else if (v.is_string())
            out += "<gen:stringAttribute name=\"" + n + "\"><gen:value>" + escape(v.get<std::string>()) + "</gen:value></gen:stringAttribute>\n";
        else  // booleans, arrays, objects: their JSON text
            out += "<gen:stringAttribute name=\"" + n + "\"><gen:value>" + escape(v.dump()) + "</gen:value></gen:stringAttribute>\n";
    }

    static std::string text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

    /// Per geometry: the gml:ids of its polygons and of its semantic surfaces.
    struct Named {
        const CityGeometry* g;
        int lod;
        std::vector<std::string> polygonIds, surfaceIds;
        bool semantic;  // surfaces are written as boundedBy
    };

    Named name(const CityObject& o, const CityGeometry& in, std::size_t gi) {
        Named n{&in, static_cast<int>(std::floor(in.lodValue() + 1e-9)), {}, {}, false};
        n.lod = std::clamp(n.lod, 0, 4);
        std::string lodText = lodString(in.lodValue());
        std::replace(lodText.begin(), lodText.end(), '.', '_');
        const std::string base = o.id + "_lod" + lodText;  // Ids::make keeps it unique
        (void)gi;
        for (std::size_t f = 0; f < in.mesh.faces.size(); ++f)
            n.polygonIds.push_back(ids.make(!in.faceIds.empty() && !in.faceIds[f].empty() ? in.faceIds[f] : base + "_p" + std::to_string(f)));
        for (std::size_t s = 0; s < in.surfaces.size(); ++s)
            n.surfaceIds.push_back(ids.make(!in.surfaces[s].id.empty() ? in.surfaces[s].id : base + "_s" + std::to_string(s)));
        n.semantic = n.lod >= 2 && !in.faceSurface.empty();
        if (n.lod < 2 && !in.faceSurface.empty()) ++lod1Semantics;
        return n;
    }

    void geometryProperty(const Named& n, const std::string& prefix) {
        const CityGeometry& g = *n.g;
        const std::string lod = "lod" + std::to_string(n.lod);
        auto member = [&](std::size_t f) {
            if (n.semantic && g.faceSurface[f] >= 0)
                out += "<gml:surfaceMember xlink:href=\"#" + escape(n.polygonIds[f]) + "\"/>";
            else {
                out += "<gml:surfaceMember>";
                polygon(g, f, n.polygonIds[f]);
                out += "</gml:surfaceMember>";
            }
            out += "\n";
        };
        const bool solid = g.type == "Solid" || g.type == "MultiSolid" || g.type == "CompositeSolid";
        if (solid && n.lod >= 1) {
            // Interior shells (faceShell > 0) and further solids are written as further solids'
            // exteriors would be invalid; one exterior shell holds all faces of shell 0, others
            // go to gml:interior.
            out += "<" + prefix + ":" + lod + "Solid><gml:Solid><gml:exterior><gml:CompositeSurface>\n";
            for (std::size_t f = 0; f < g.mesh.faces.size(); ++f)
                if (g.faceShell.empty() || g.faceShell[f] == 0) member(f);
            out += "</gml:CompositeSurface></gml:exterior>";
            std::set<std::uint32_t> inner;
            for (auto s : g.faceShell)
                if (s) inner.insert(s);
            for (auto s : inner) {
                out += "<gml:interior><gml:CompositeSurface>\n";
                for (std::size_t f = 0; f < g.mesh.faces.size(); ++f)
                    if (g.faceShell[f] == s) member(f);
                out += "</gml:CompositeSurface></gml:interior>";
            }
            out += "</gml:Solid></" + prefix + ":" + lod + "Solid>\n";
            return;
        }
        // MultiSurface: only the polygons without semantics stay on the object itself.
        bool any = false;
        for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) any = any || !(n.semantic && g.faceSurface[f] >= 0);
        if (!any) return;
        out += "<" + prefix + ":" + lod + "MultiSurface><gml:MultiSurface>\n";
        for (std::size_t f = 0; f < g.mesh.faces.size(); ++f)
            if (!(n.semantic && g.faceSurface[f] >= 0)) member(f);
        out += "</gml:MultiSurface></" + prefix + ":" + lod + "MultiSurface>\n";
    }

    void surfacePolygons(const Named& n, int s, const std::string& lod) {
        const CityGeometry& g = *n.g;
        bool any = false;
        for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) any = any || g.faceSurface[f] == s;
        if (!any) return;
        out += "<bldg:" + lod + "MultiSurface><gml:MultiSurface>\n";
        for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) {
            if (g.faceSurface[f] != s) continue;
            out += "<gml:surfaceMember>";
            polygon(g, f, n.polygonIds[f]);
            out += "</gml:surfaceMember>\n";
        }
        out += "</gml:MultiSurface></bldg:" + lod + "MultiSurface>\n";
    }

    /// gml:name / gml:description (kept by libcitygml as attributes of those names) come first in
    /// every feature; `done` lists what was written that way.
    void gmlProperties(const json& attributes) {
        if (!attributes.is_object()) return;
        for (const char* k : {"gml:description", "gml:name"})
            if (attributes.contains(k) && !attributes[k].is_null())
                out += std::string("<") + k + ">" + escape(text(attributes[k])) + "</" + k + ">\n";
    }
    static bool isGmlProperty(const std::string& k) { return k == "gml:name" || k == "gml:description"; }

    void surfaceAttributes(const SemanticSurface& s) {
        if (!s.attributes.is_object()) return;
        gmlProperties(s.attributes);
        for (const auto& [k, v] : s.attributes.items())
            if (k != "id" && !isGmlProperty(k)) genericAttribute(k, v);
    }

    void boundedBy(const Named& n) {
        if (!n.semantic) return;
        const CityGeometry& g = *n.g;
        const std::string lod = "lod" + std::to_string(n.lod);
        std::vector<std::vector<int>> openings(g.surfaces.size());
        std::vector<int> orphanOpenings;
        for (std::size_t s = 0; s < g.surfaces.size(); ++s) {
            if (!isOpeningClass(g.surfaces[s].type)) continue;
            const int p = g.surfaces[s].parent;
            if (p >= 0 && boundaryClasses().count(g.surfaces[static_cast<std::size_t>(p)].type))
                openings[static_cast<std::size_t>(p)].push_back(static_cast<int>(s));
            else
                orphanOpenings.push_back(static_cast<int>(s));
        }
        auto opening = [&](int o) {
            const auto& s = g.surfaces[static_cast<std::size_t>(o)];
            out += "<bldg:opening><bldg:" + s.type + " gml:id=\"" + escape(n.surfaceIds[static_cast<std::size_t>(o)]) + "\">\n";
            surfaceAttributes(s);
            // Openings exist at LoD3 and LoD4 only.
            surfacePolygons(n, o, n.lod >= 3 ? lod : "lod3");
            out += "</bldg:" + s.type + "></bldg:opening>\n";
        };
        for (std::size_t s = 0; s < g.surfaces.size(); ++s) {
            const auto& ss = g.surfaces[s];
            if (isOpeningClass(ss.type)) continue;
            const std::string type = boundaryClasses().count(ss.type) ? ss.type : "WallSurface";
            out += "<bldg:boundedBy><bldg:" + type + " gml:id=\"" + escape(n.surfaceIds[s]) + "\">\n";
            surfaceAttributes(ss);
            surfacePolygons(n, static_cast<int>(s), lod);
            for (int o : openings[s]) opening(o);
            out += "</bldg:" + type + "></bldg:boundedBy>\n";
        }
        for (int o : orphanOpenings) {
            out += "<bldg:boundedBy><bldg:WallSurface gml:id=\"" + ids.make(n.surfaceIds[static_cast<std::size_t>(o)] + "_wall") + "\">\n";
            opening(o);
            out += "</bldg:WallSurface></bldg:boundedBy>\n";
        }
    }

    void address(const CityObject& o) {
        if (!o.extra.contains("address") || !o.extra["address"].is_array()) return;
        for (const auto& a : o.extra["address"]) {
            if (!a.is_object()) continue;
            auto get = [&](const char* k) { return a.contains(k) ? escape(text(a[k])) : std::string(); };
            out += "<bldg:address><core:Address><core:xalAddress><xAL:AddressDetails><xAL:Country>";
            if (a.contains("CountryName")) out += "<xAL:CountryName>" + get("CountryName") + "</xAL:CountryName>";
            out += "<xAL:Locality Type=\"Town\">";
            if (a.contains("LocalityName")) out += "<xAL:LocalityName>" + get("LocalityName") + "</xAL:LocalityName>";
            if (a.contains("ThoroughfareName") || a.contains("ThoroughfareNumber")) {
                out += "<xAL:Thoroughfare Type=\"Street\">";
                if (a.contains("ThoroughfareNumber")) out += "<xAL:ThoroughfareNumber>" + get("ThoroughfareNumber") + "</xAL:ThoroughfareNumber>";
                if (a.contains("ThoroughfareName")) out += "<xAL:ThoroughfareName>" + get("ThoroughfareName") + "</xAL:ThoroughfareName>";
                out += "</xAL:Thoroughfare>";
            }
            if (a.contains("PostalCode")) out += "<xAL:PostalCode><xAL:PostalCodeNumber>" + get("PostalCode") + "</xAL:PostalCodeNumber></xAL:PostalCode>";
            out += "</xAL:Locality></xAL:Country></xAL:AddressDetails></core:xalAddress></core:Address></bldg:address>\n";
        }
    }

    void building(const CityObject& o, const std::string& element, std::set<std::string>& written) {
        written.insert(o.id);
        out += "<bldg:" + element + " gml:id=\"" + escape(ids.make(o.id)) + "\">\n";
        gmlProperties(o.attributes);
        const auto& typed = typedBuildingAttributes();
        for (const auto& [k, v] : o.attributes.items())
            if (std::find(typed.begin(), typed.end(), k) == typed.end() && !isGmlProperty(k)) genericAttribute(k, v);
        for (const auto& k : typed) {
            if (!o.attributes.contains(k) || o.attributes[k].is_null()) continue;
            const json& v = o.attributes[k];
            if (k == "measuredHeight") {
                if (v.is_number()) out += "<bldg:measuredHeight uom=\"m\">" + v.dump() + "</bldg:measuredHeight>\n";
                else genericAttribute(k, v);
            } else if (k == "yearOfConstruction" || k == "yearOfDemolition") {
                const std::string t = text(v);
                if (t.size() == 4 && std::all_of(t.begin(), t.end(), ::isdigit)) out += "<bldg:" + k + ">" + t + "</bldg:" + k + ">\n";
                else genericAttribute(k, v);
            } else if (k == "storeysAboveGround" || k == "storeysBelowGround") {
                if (v.is_number_integer() && v.get<long long>() >= 0) out += "<bldg:" + k + ">" + v.dump() + "</bldg:" + k + ">\n";
                else genericAttribute(k, v);
            } else {
                out += "<bldg:" + k + ">" + escape(text(v)) + "</bldg:" + k + ">\n";
            }
        }
        std::vector<Named> named;
        for (std::size_t gi = 0; gi < o.geometries.size(); ++gi) {
            o.geometries[gi].validate(o.id + " geometry " + std::to_string(gi));
            if (o.geometries[gi].mesh.faces.empty()) continue;
            if (o.geometries[gi].lodValue() < 1.0) {
                ++lod0;  // LoD0 footprints/roof edges: not part of bldg:AbstractBuilding in 2.0
                continue;
            }
            named.push_back(name(o, o.geometries[gi], gi));
        }
        // CityGML has one lodNSolid/lodNMultiSurface per LoD: of CityJSON's LoD 1.2 and 1.3 the
        // finer is written.
        std::stable_sort(named.begin(), named.end(), [](const Named& a, const Named& b) {
            return a.lod != b.lod ? a.lod < b.lod : a.g->lodValue() > b.g->lodValue();
        });
        named.erase(std::unique(named.begin(), named.end(), [&](const Named& a, const Named& b) {
                        const bool same = a.lod == b.lod;
                        if (same) ++sameLodDropped;
                        return same;
                    }),
                    named.end());
        for (const auto& n : named)
            if (n.lod <= 2) geometryProperty(n, "bldg");
        for (const auto& c : o.children) {
            const CityObject* child = model.find(c);
            if (!child || child->type != "BuildingInstallation") continue;
            out += "<bldg:outerBuildingInstallation>\n";
            installation(*child, written);
            out += "</bldg:outerBuildingInstallation>\n";
        }
        for (const auto& n : named) boundedBy(n);
        for (const auto& n : named)
            if (n.lod >= 3) geometryProperty(n, "bldg");
        for (const auto& c : o.children) {
            const CityObject* child = model.find(c);
            if (!child || child->type != "BuildingPart" || written.count(c)) continue;
            out += "<bldg:consistsOfBuildingPart>\n";
            building(*child, "BuildingPart", written);
            out += "</bldg:consistsOfBuildingPart>\n";
        }
        address(o);
        out += "</bldg:" + element + ">\n";
    }

    void installation(const CityObject& o, std::set<std::string>& written) {
        written.insert(o.id);
        out += "<bldg:BuildingInstallation gml:id=\"" + escape(ids.make(o.id)) + "\">\n";
        gmlProperties(o.attributes);
        for (const auto& [k, v] : o.attributes.items())
            if (!isGmlProperty(k)) genericAttribute(k, v);
        // BuildingInstallation: lod2Geometry/lod3Geometry (any GML geometry), boundedBy at LoD2+.
        std::vector<Named> named;
        for (std::size_t gi = 0; gi < o.geometries.size(); ++gi) {
            o.geometries[gi].validate(o.id + " geometry " + std::to_string(gi));
            if (!o.geometries[gi].mesh.faces.empty() && o.geometries[gi].lodValue() >= 2.0) named.push_back(name(o, o.geometries[gi], gi));
        }
        std::sort(named.begin(), named.end(), [](const Named& a, const Named& b) { return a.lod < b.lod; });
        for (auto& n : named) {
            const CityGeometry& g = *n.g;
            const std::string lod = "lod" + std::to_string(n.lod);
            bool any = false;
            for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) any = any || !(n.semantic && g.faceSurface[f] >= 0);
            if (!any) continue;
            out += "<bldg:" + lod + "Geometry><gml:MultiSurface>\n";
            for (std::size_t f = 0; f < g.mesh.faces.size(); ++f) {
                if (n.semantic && g.faceSurface[f] >= 0) continue;
                out += "<gml:surfaceMember>";
                polygon(g, f, n.polygonIds[f]);
                out += "</gml:surfaceMember>\n";
            }
            out += "</gml:MultiSurface></bldg:" + lod + "Geometry>\n";
        }
        for (const auto& n : named) boundedBy(n);
        out += "</bldg:BuildingInstallation>\n";
    }
};

}  // namespace

void writeCityGmlModel(const CityModel& model, const std::string& path, std::vector<std::string>* notes) {
    Writer w(model);
    std::string srs = model.crs;
    if (srs.rfind("http", 0) == 0 || srs.rfind("EPSG:", 0) == 0) {
        const int code = crsEpsgCode(srs);
        if (code) srs = "urn:ogc:def:crs:EPSG::" + std::to_string(code);
    }
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& o : model.objects)
        for (const auto& g : o.geometries)
            for (std::size_t v = 0; v < g.mesh.vertices.size(); ++v) {
                lo = glm::min(lo, g.mesh.world(static_cast<std::uint32_t>(v)));
                hi = glm::max(hi, g.mesh.world(static_cast<std::uint32_t>(v)));
            }
    std::string& out = w.out;
    out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
          "<core:CityModel xmlns:core=\"http://www.opengis.net/citygml/2.0\" xmlns:bldg=\"http://www.opengis.net/citygml/building/2.0\" "
          "xmlns:gen=\"http://www.opengis.net/citygml/generics/2.0\" xmlns:gml=\"http://www.opengis.net/gml\" "
          "xmlns:xlink=\"http://www.w3.org/1999/xlink\" xmlns:xAL=\"urn:oasis:names:tc:ciq:xsdschema:xAL:2.0\" "
          "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
          "xsi:schemaLocation=\"http://www.opengis.net/citygml/building/2.0 http://schemas.opengis.net/citygml/building/2.0/building.xsd "
          "http://www.opengis.net/citygml/generics/2.0 http://schemas.opengis.net/citygml/generics/2.0/generics.xsd\">\n";
    if (model.metadata.is_object() && model.metadata.contains("title") && model.metadata["title"].is_string())
        out += "<gml:name>" + escape(model.metadata["title"].get<std::string>()) + "</gml:name>\n";
    if (isFinite(lo)) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "<gml:lowerCorner>%.17g %.17g %.17g</gml:lowerCorner><gml:upperCorner>%.17g %.17g %.17g</gml:upperCorner>", lo.x,
                      lo.y, lo.z, hi.x, hi.y, hi.z);
        out += "<gml:boundedBy><gml:Envelope srsDimension=\"3\"" + (srs.empty() ? std::string() : " srsName=\"" + escape(srs) + "\"") + ">" + buf +
               "</gml:Envelope></gml:boundedBy>\n";
    }
    std::set<std::string> written;
    std::size_t skipped = 0;
    for (const auto& o : model.objects) {
        if (written.count(o.id)) continue;
        if (!o.parents.empty() && model.find(o.parents[0])) continue;  // written inside its parent
        if (o.type == "Building" || o.type == "BuildingPart") {
            out += "<core:cityObjectMember>\n";
            w.building(o, "Building", written);
            out += "</core:cityObjectMember>\n";
        } else {
            ++skipped;  // other feature types (terrain, vegetation, …) are outside this writer
        }
    }
    out += "</core:CityModel>\n";
    writeFileAtomically(path, out);
    if (notes) {
        auto note = [&](std::size_t n, const std::string& what) {
            if (n) notes->push_back(std::to_string(n) + " " + what);
        };
        note(skipped, "city objects that are not buildings not written (CityGML writer: buildings only)");
        note(w.lod0, "LoD0 geometries not written (CityGML 2.0 buildings have none)");
        note(w.sameLodDropped, "geometries dropped where an object has several of one LoD (the finest kept, e.g. 1.3 of 1.2/1.3)");
        note(w.lod1Semantics, "LoD1 geometries written without semantics (CityGML 2.0 has no LoD1 thematic surfaces)");
        note(w.droppedNull, "null attributes not written");
        note(w.ids.changed(), "ids changed to be valid gml:ids (xs:ID)");
    }
}

}  // namespace fenestra::io_detail
