// Real city models from ../shared/data/citymodels (README there; skipped when absent): building
// counts, field-by-field round trips through every writer, and schema validation of the output.

#include "common/city_validators.h"
#include "io/city_model_io.h"
#include "io_test_util.h"

#include <nlohmann/json.hpp>

#include <map>

using namespace fenestra;
using namespace fenestra::test;

namespace {

const char* kBag99 = "citymodels/3dbag/3dbag_v210908_tile5908_delft_99bldg.v2.city.json";
const char* kBag99Seq = "citymodels/3dbag/3dbag_v210908_tile5908_delft_99bldg_cjdb.city.jsonl";
const char* kBag10Seq = "citymodels/3dbag/3dbag_v20240420_delft_10bldg.city.jsonl";
const char* kDenBosch = "citymodels/3dbag/3dbag_v2103_denbosch_10bldg_multilod.city.json";
const char* kRotterdam = "citymodels/cityjson-other/rotterdam_delfshaven_16bldg_textured.city.json";

std::size_t totalFaces(const CityModel& m) {
    std::size_t n = 0;
    for (const auto& o : m.objects)
        for (const auto& g : o.geometries) n += g.mesh.faces.size();
    return n;
}

}  // namespace

TEST(CityModelData, Bag99BuildingsRoundTripAndValidate) {
    if (!haveSharedData(kBag99)) GTEST_SKIP() << "no shared data";
    const CityModel m = readCityModel(sharedData(kBag99));
    EXPECT_EQ(m.sourceFormat, "CityJSON 2.0");
    EXPECT_EQ(countObjects(m, "Building"), 99u);
    EXPECT_EQ(countObjects(m, "BuildingPart"), 100u);
    EXPECT_EQ(m.buildingIds().size(), 99u);
    EXPECT_EQ(crsEpsgCode(m.crs), 7415);
    // Each part hangs under its building; LoD 0 footprint on the building, 1.2/1.3/2.2 on the part.
    const CityObject* part = m.find("NL.IMBAG.Pand.0503100000000215-0");
    ASSERT_NE(part, nullptr);
    EXPECT_EQ(part->parents, std::vector<std::string>{"NL.IMBAG.Pand.0503100000000215"});
    ASSERT_EQ(part->geometries.size(), 3u);
    EXPECT_EQ(part->highestLod()->lod, "2.2");
    EXPECT_EQ(part->highestLod()->type, "Solid");
    EXPECT_GT(countSurfaces(m, "RoofSurface", 2.2), 99u);
    TempDir dir;
    writeCityModel(m, dir.file("out.city.json"));
    const CityModel r = readCityModel(dir.file("out.city.json"));
    EXPECT_EQ(r.metadata, m.metadata);
    EXPECT_EQ(r.transform->scale, m.transform->scale);
    EXPECT_EQ(r.transform->translate, m.transform->translate);
    expectSameDescription(describe(m), describe(r));
    FENESTRA_ORACLE_OR_SKIP(modules, "ajv-cli");
    FENESTRA_SCHEMAS_OR_SKIP();
    const auto v = ajvCityJson(modules.parent_path(), dir.file("out.city.json"));
    EXPECT_EQ(v.exitCode, 0) << v.output.substr(0, 2000);
}

TEST(CityModelData, Bag99SeqIsTheSameCityAsTheCollectedFile) {
    if (!haveSharedData(kBag99Seq) || !haveSharedData(kBag99)) GTEST_SKIP() << "no shared data";
    const CityModel seq = readCityModel(sharedData(kBag99Seq));
    EXPECT_EQ(seq.sourceFormat, "CityJSONSeq 1.1");
    EXPECT_EQ(countObjects(seq, "Building"), 99u);
    EXPECT_EQ(countObjects(seq, "BuildingPart"), 100u);
    EXPECT_EQ(crsEpsgCode(seq.crs), 7415);
    const CityModel file = readCityModel(sharedData(kBag99));
    // The derived 2.0 file differs only in metadata and the removed "+noise-*" attributes.
    CityModel stripped = seq;
    for (auto& o : stripped.objects) {
        o.attributes.erase("+noise-buildingHabitants");
        o.attributes.erase("+noise-buildingAppartments");
    }
    expectSameDescription(describe(stripped), describe(file));
    // The 1.1 sequence (legacy 1.0 metadata keys, numeric lods) written as CityJSON 2.0 is valid 2.0.
    TempDir dir;
    writeCityModel(seq, dir.file("seq.city.json"));
    const auto doc = nlohmann::json::parse(readBytes(dir.file("seq.city.json")));
    EXPECT_EQ(doc["metadata"]["identifier"], "3DBAG_v210908_fd2cee53_5908");
    EXPECT_EQ(doc["metadata"]["referenceSystem"], "https://www.opengis.net/def/crs/EPSG/0/7415");
    writeCityModel(seq, dir.file("seq.city.jsonl"));
    const CityModel back = readCityModel(dir.file("seq.city.jsonl"));
    expectSameDescription(describe(seq), describe(back));
    FENESTRA_ORACLE_OR_SKIP(modules, "ajv-cli");
    FENESTRA_SCHEMAS_OR_SKIP();
    const auto v = ajvCityJson(modules.parent_path(), dir.file("seq.city.json"));
    EXPECT_EQ(v.exitCode, 0) << v.output.substr(0, 2000);
}

TEST(CityModelData, Bag10Seq2024AndMultiLodAndTexturedFiles) {
    if (!haveSharedData(kBag10Seq) || !haveSharedData(kDenBosch) || !haveSharedData(kRotterdam)) GTEST_SKIP() << "no shared data";
    const CityModel bag = readCityModel(sharedData(kBag10Seq));
    EXPECT_EQ(countObjects(bag, "Building"), 10u);
    EXPECT_EQ(countObjects(bag, "BuildingPart"), 10u);
    const CityModel bosch = readCityModel(sharedData(kDenBosch));
    EXPECT_EQ(countObjects(bosch, "Building"), 10u);
    EXPECT_TRUE(bosch.crs.empty());  // the file names none
    for (const auto& id : bosch.buildingIds()) EXPECT_EQ(bosch.find(id)->geometries.size(), 3u) << id;
    const CityModel rdam = readCityModel(sharedData(kRotterdam));
    EXPECT_EQ(countObjects(rdam, "Building"), 16u);
    EXPECT_FALSE(rdam.notes.empty());  // the appearance is not kept, and the reader says so
    TempDir dir;
    for (const auto* m : {&bag, &bosch, &rdam}) {
        writeCityModel(*m, dir.file("o.city.json"));
        const CityModel r = readCityModel(dir.file("o.city.json"));
        expectSameDescription(describe(*m), describe(r));
        EXPECT_EQ(totalFaces(*m), totalFaces(r));
        if (std::filesystem::exists(oracleModules() / "ajv-cli") && std::filesystem::exists(schemaDir())) {
            const auto v = ajvCityJson(oracleModules(), dir.file("o.city.json"));
            EXPECT_EQ(v.exitCode, 0) << m->sourceFormat << ": " << v.output.substr(0, 2000);
        }
    }
}

TEST(CityModelData, Bag99AsCityGmlAndGlbValidates) {
    if (!haveSharedData(kBag99)) GTEST_SKIP() << "no shared data";
    const CityModel m = readCityModel(sharedData(kBag99));
    TempDir dir;
    writeCityModel(m, dir.file("bag.gml"));
    writeCityModel(m, dir.file("bag.glb"));
    const std::string xml = readBytes(dir.file("bag.gml"));
    std::size_t buildings = 0, parts = 0;
    for (auto p = xml.find("<bldg:Building "); p != std::string::npos; p = xml.find("<bldg:Building ", p + 1)) ++buildings;
    for (auto p = xml.find("<bldg:BuildingPart "); p != std::string::npos; p = xml.find("<bldg:BuildingPart ", p + 1)) ++parts;
    EXPECT_EQ(buildings, 99u);
    EXPECT_EQ(parts, 100u);
    EXPECT_NE(xml.find("srsName=\"urn:ogc:def:crs:EPSG::7415\""), std::string::npos);
    FENESTRA_SCHEMAS_OR_SKIP();
    const auto v = xmllintCityGml(dir.file("bag.gml"));
    EXPECT_EQ(v.exitCode, 0) << v.output.substr(0, 2000);
    FENESTRA_ORACLE_OR_SKIP(validator, "gltf-validator");
    const auto g = gltfValidate(dir.file("bag.glb"));
    EXPECT_EQ(g.exitCode, 0) << g.output.substr(0, 2000);
    EXPECT_NE(g.output.find("\"errors\":0"), std::string::npos) << g.output.substr(0, 2000);
}

namespace {
const char* kNrw1 = "citymodels/citygml-de/nrw_LoD2_32_280_5657_1_NW.citygml1.gml";
const char* kNrw2 = "citymodels/citygml-de/nrw_LoD2_32_280_5657_1_NW.citygml2.gml";
const char* kBerlin = "citymodels/citygml-de/berlin_Block020023_4bldg.gml";
const char* kFzk3 = "citymodels/lod2-lod3-pairs/fzk_haus/fzk_haus_lod3_v2.gml";
const char* kFzk2 = "citymodels/lod2-lod3-pairs/fzk_haus/fzk_haus_lod2_v2.gml";
}  // namespace

TEST(CityModelData, NrwTileCityGml1And2) {
    if (!haveSharedData(kNrw1) || !haveSharedData(kNrw2)) GTEST_SKIP() << "no shared data";
    const CityModel m1 = readCityModel(sharedData(kNrw1));
    const CityModel m2 = readCityModel(sharedData(kNrw2));
    EXPECT_EQ(m1.sourceFormat, "CityGML 1.0");
    EXPECT_EQ(m2.sourceFormat, "CityGML 2.0");
    for (const auto* m : {&m1, &m2}) {
        EXPECT_EQ(countObjects(*m, "Building"), 83u);
        EXPECT_EQ(countObjects(*m, "BuildingPart"), 50u);
        EXPECT_EQ(m->buildingIds().size(), 83u);
        EXPECT_EQ(countSurfaces(*m, "WallSurface", 2), 708u);
        EXPECT_EQ(countSurfaces(*m, "RoofSurface", 2), 170u);
        EXPECT_EQ(countSurfaces(*m, "GroundSurface", 2), 113u);
        EXPECT_EQ(countSurfaces(*m, "ClosureSurface", 2), 78u);
        EXPECT_EQ(crsEpsgCode(m->crs), 25832);
    }
    expectSameDescription(describe(m1), describe(m2));  // the two files hold the same buildings
    // Round trips through both writers keep ids, attributes and surfaces (with their gml:ids).
    TempDir dir;
    writeCityModel(m2, dir.file("nrw.city.json"));
    writeCityModel(m2, dir.file("nrw.gml"));
    const CityModel viaJson = readCityModel(dir.file("nrw.city.json"));
    const CityModel viaGml = readCityModel(dir.file("nrw.gml"));
    expectSameDescription(describe(m2), describe(viaJson));
    expectSameDescription(describe(m2, false), describe(viaGml, false));  // surfaces without a gml:id get one on writing
    const auto* b = m2.find(m2.buildingIds()[0]);
    ASSERT_NE(b, nullptr);
    EXPECT_TRUE(b->attributes.contains("measuredHeight")) << b->attributes.dump();
    EXPECT_TRUE(b->attributes.contains("DatenquelleDachhoehe")) << b->attributes.dump();
    FENESTRA_SCHEMAS_OR_SKIP();
    const auto x = xmllintCityGml(dir.file("nrw.gml"));
    EXPECT_EQ(x.exitCode, 0) << x.output.substr(0, 2000);
    FENESTRA_ORACLE_OR_SKIP(modules, "ajv-cli");
    const auto v = ajvCityJson(modules.parent_path(), dir.file("nrw.city.json"));
    EXPECT_EQ(v.exitCode, 0) << v.output.substr(0, 2000);
}

TEST(CityModelData, FzkHausLod3Has11WindowsAnd2Doors) {
    if (!haveSharedData(kFzk3) || !haveSharedData(kFzk2)) GTEST_SKIP() << "no shared data";
    const CityModel m = readCityModel(sharedData(kFzk3));
    ASSERT_EQ(m.buildingIds().size(), 1u);
    const CityObject& b = *m.find(m.buildingIds()[0]);
    const CityGeometry* g = b.geometryAt(3);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(countSurfaces(m, "Window", 3), 11u);
    EXPECT_EQ(countSurfaces(m, "Door", 3), 2u);
    EXPECT_EQ(countSurfaces(m, "WallSurface", 3), 4u);
    EXPECT_EQ(countSurfaces(m, "RoofSurface", 3), 2u);
    EXPECT_EQ(countSurfaces(m, "GroundSurface", 3), 1u);
    for (const auto& s : g->surfaces)
        if (isOpeningClass(s.type)) {
            ASSERT_GE(s.parent, 0) << s.id;
            EXPECT_EQ(g->surfaces[static_cast<std::size_t>(s.parent)].type, "WallSurface") << s.id;
        }
    // Our own writers keep them: CityJSON and CityGML written and read back.
    TempDir dir;
    writeCityModel(m, dir.file("fzk.city.json"));
    writeCityModel(m, dir.file("fzk.gml"));
    for (const char* f : {"fzk.city.json", "fzk.gml"}) {
        const CityModel r = readCityModel(dir.file(f));
        EXPECT_EQ(countSurfaces(r, "Window", 3), 11u) << f;
        EXPECT_EQ(countSurfaces(r, "Door", 3), 2u) << f;
        expectSameDescription(describe(m), describe(r));
    }
    const CityModel lod2 = readCityModel(sharedData(kFzk2));
    EXPECT_EQ(countSurfaces(lod2, "WallSurface", 2), 4u);
    EXPECT_EQ(countSurfaces(lod2, "Window", 2), 0u);
    FENESTRA_SCHEMAS_OR_SKIP();
    const auto x = xmllintCityGml(dir.file("fzk.gml"));
    EXPECT_EQ(x.exitCode, 0) << x.output.substr(0, 2000);
}

TEST(CityModelData, BerlinBlockInvalidInputGivesValidOutput) {
    if (!haveSharedData(kBerlin)) GTEST_SKIP() << "no shared data";
    const CityModel m = readCityModel(sharedData(kBerlin));
    EXPECT_EQ(countObjects(m, "Building"), 4u);
    EXPECT_EQ(crsEpsgCode(m.crs), 25833);
    TempDir dir;
    writeCityModel(m, dir.file("berlin.gml"));
    expectSameDescription(describe(m), describe(readCityModel(dir.file("berlin.gml"))));
    FENESTRA_SCHEMAS_OR_SKIP();
    // The published file lacks measuredHeight's uom; ours is schema-valid.
    EXPECT_NE(xmllintCityGml(sharedData(kBerlin)).exitCode, 0);
    const auto x = xmllintCityGml(dir.file("berlin.gml"));
    EXPECT_EQ(x.exitCode, 0) << x.output.substr(0, 2000);
}
