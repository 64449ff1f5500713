// The LoD3 solids the city-model writers write are ISO 19107 solids as val3dity checks them
// (checkMesh: closed, 2-manifold, outward, planar within 1 cm, no self-intersections, no
// duplicate vertices within 1 mm) — after a round trip through CityJSON 2.0 and CityGML 2.0,
// i.e. what a reader of our files gets.

#include "algo/sculpt/sculpt.h"
#include "common/city_test_model.h"
#include "common/temp_dir.h"
#include "io/city_model_io.h"

#include <gtest/gtest.h>

using namespace fenestra;
using namespace fenestra::test;
using fenestra::sculpt::checkMesh;
using fenestra::sculpt::MeshCheck;

TEST(CityModelValidity, WrittenLod3SolidsAreIso19107Solids) {
    const CityModel m = smallCityModel();
    const MeshCheck before = checkMesh(m.find("DEBW_B1")->geometryAt(3)->mesh);
    EXPECT_TRUE(before.ok()) << before.summary();
    EXPECT_NEAR(before.volume, 10.0 * 6.0 * 8.0 - 0.2 * (1.2 * 1.5 * 2 + 1.1 * 2.15), 1e-6);
    TempDir dir;
    for (const char* name : {"m.city.json", "m.gml", "m.city.jsonl"}) {
        writeCityModel(m, dir.file(name));
        const CityModel r = readCityModel(dir.file(name));
        for (const auto& o : r.objects)
            for (const auto& g : o.geometries) {
                if (g.type != "Solid") continue;
                const MeshCheck c = checkMesh(g.mesh);
                EXPECT_TRUE(c.ok()) << name << " " << o.id << " lod " << g.lod << ": " << c.summary();
                EXPECT_LT(c.maxPlaneDistance, 1e-6) << name;
            }
        const CityGeometry* lod3 = r.find("DEBW_B1")->geometryAt(3);
        ASSERT_NE(lod3, nullptr) << name;
        EXPECT_NEAR(checkMesh(lod3->mesh).volume, before.volume, 1e-3) << name;
    }
}
