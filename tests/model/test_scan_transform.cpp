// Scan registration (issue 5): SetScanTransform with undo/redo, nudge matrices, the transformed
// points, and the transform in project files (old files without it load with the identity).
#include "model/commands/point_commands.h"
#include "model/commands/scan_transform.h"
#include "model/atomic_file.h"
#include "model/error.h"
#include "model/project_file.h"
#include "model/session.h"

#include "common/temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <memory>

using namespace fenestra;
using namespace fenestra::test;

namespace {

ScanLayerId addCloud(Session& s, const std::string& source = {}) {
    auto cloud = std::make_shared<PointCloud>();
    cloud->origin = {500000.0, 4000000.0, 10.0};  // a georeferenced shift, as in real scans
    for (int i = 0; i < 10; ++i) cloud->positions.emplace_back(float(i), 1.f, 2.f);
    ScanLayer l;
    l.name = "line.ply";
    l.sourcePath = source;
    l.cloud = cloud;
    auto add = std::make_unique<AddScanLayer>(std::move(l));
    AddScanLayer* raw = add.get();
    s.undoStack().push(std::move(add));
    return raw->id();
}

glm::dmat4 someTransform() { return yawAndTranslate(3.0, {0.25, -0.5, 0.125}, {500004.0, 4000001.0, 12.0}); }

}  // namespace

TEST(ScanTransform, SetUndoRedoRestoresExactly) {
    Session s;
    const ScanLayerId id = addCloud(s);
    const glm::dmat4 t = someTransform();
    const std::uint64_t v0 = s.document().scans().get(id).transformVersion;
    s.undoStack().push(std::make_unique<SetScanTransform>(id, t, "Nudge"));
    EXPECT_EQ(s.document().scans().get(id).transform, t);
    EXPECT_GT(s.document().scans().get(id).transformVersion, v0);
    const glm::dmat4 t2 = yawAndTranslate(0.0, {1.0, 0, 0}, {}) * t;
    s.undoStack().push(std::make_unique<SetScanTransform>(id, t2, "Nudge"));
    s.undoStack().undo();
    EXPECT_EQ(s.document().scans().get(id).transform, t);  // bit-exact, not recomputed
    s.undoStack().undo();
    EXPECT_EQ(s.document().scans().get(id).transform, glm::dmat4(1.0));
    EXPECT_FALSE(s.document().scans().get(id).hasTransform());
    s.undoStack().redo();
    s.undoStack().redo();
    EXPECT_EQ(s.document().scans().get(id).transform, t2);
}

TEST(ScanTransform, BadOrUnchangedTransformLeavesNoStep) {
    Session s;
    const ScanLayerId id = addCloud(s);
    const std::size_t steps = s.undoStack().size();
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetScanTransform>(id, glm::dmat4(1.0), "x")), InvalidStateError);
    glm::dmat4 bad(1.0);
    bad[3][0] = std::nan("");
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetScanTransform>(id, bad, "x")), InvalidArgumentError);
    glm::dmat4 projective(1.0);
    projective[0][3] = 0.5;
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetScanTransform>(id, projective, "x")), InvalidArgumentError);
    EXPECT_THROW(s.undoStack().push(std::make_unique<SetScanTransform>(99, someTransform(), "x")), InvalidArgumentError);
    EXPECT_EQ(s.undoStack().size(), steps);
    EXPECT_FALSE(s.document().scans().get(id).hasTransform());
}

TEST(ScanTransform, YawAboutPivotAndTransformedPoints) {
    const glm::dvec3 pivot(10.0, 20.0, 0.0);
    const glm::dmat4 m = yawAndTranslate(90.0, {1.0, 0.0, 0.5}, pivot);
    const glm::dvec3 p(m * glm::dvec4(11.0, 20.0, 3.0, 1.0));  // 1 m east of the pivot → 1 m north, then moved
    EXPECT_NEAR(p.x, 11.0, 1e-12);
    EXPECT_NEAR(p.y, 21.0, 1e-12);
    EXPECT_NEAR(p.z, 3.5, 1e-12);
    const glm::dvec3 q(m * glm::dvec4(pivot, 1.0));
    EXPECT_NEAR(glm::length(q - (pivot + glm::dvec3(1.0, 0.0, 0.5))), 0.0, 1e-12);

    Session s;
    const ScanLayerId id = addCloud(s);
    s.undoStack().push(std::make_unique<SetScanTransform>(id, someTransform(), "Nudge"));
    const ScanLayer& l = s.document().scans().get(id);
    const PointCloud moved = transformedPoints(l, false);
    ASSERT_EQ(moved.size(), l.pointCount());
    EXPECT_EQ(moved.origin, l.cloud->origin);
    for (std::size_t i = 0; i < l.pointCount(); ++i) {
        const glm::dvec3 want(someTransform() * glm::dvec4(l.cloud->world(i), 1.0));
        EXPECT_LT(glm::length(moved.world(i) - want), 1e-5);  // float positions near the origin
        EXPECT_LT(glm::length(l.transformedWorld(i) - want), 1e-9);
    }
    // Hidden points are dropped from the visible copy.
    s.undoStack().push(std::make_unique<SetPointStates>(id, std::vector<std::uint32_t>{0, 1}, PointStateChange{kPointHidden, 0}, "Hide"));
    EXPECT_EQ(transformedPoints(s.document().scans().get(id), true).size(), l.pointCount() - 2);
}

TEST(ScanTransform, ProjectFileRoundTrip) {
    TempDir dir;
    Session s;
    const ScanLayerId id = addCloud(s, dir.file("line.ply"));
    s.undoStack().push(std::make_unique<SetScanTransform>(id, someTransform(), "Nudge"));
    saveProject(s.document(), dir.file("p.fenestra"));
    const auto j = nlohmann::json::parse(readFile(dir.file("p.fenestra")));
    ASSERT_TRUE(j["scans"][0].contains("transform"));
    EXPECT_EQ(j["scans"][0]["transform"].size(), 4u);
    auto loaded = loadProject(dir.file("p.fenestra"));
    ASSERT_EQ(loaded->scans().pending().size(), 1u);
    EXPECT_EQ(loaded->scans().pending()[0].transform, someTransform());  // JSON doubles round-trip exactly
    // Resolving the reference (what io/scan_layer_io does) gives the layer its transform back.
    ScanLayer fresh;
    fresh.cloud = s.document().scans().get(id).cloud;
    applyScanLayerRef(fresh, loaded->scans().pending()[0]);
    EXPECT_EQ(fresh.transform, someTransform());
    // Saving the unresolved project again keeps it.
    saveProject(*loaded, dir.file("q.fenestra"));
    EXPECT_EQ(loadProject(dir.file("q.fenestra"))->scans().pending()[0].transform, someTransform());
}

TEST(ScanTransform, OldFilesLoadWithIdentityAndBadMatricesAreRejected) {
    TempDir dir;
    Session s;
    addCloud(s, dir.file("line.ply"));
    saveProject(s.document(), dir.file("p.fenestra"));
    auto j = nlohmann::json::parse(readFile(dir.file("p.fenestra")));
    EXPECT_FALSE(j["scans"][0].contains("transform")) << "an unregistered layer writes no transform";
    EXPECT_EQ(loadProject(dir.file("p.fenestra"))->scans().pending()[0].transform, glm::dmat4(1.0));
    for (const char* bad : {R"([[1,0,0,0],[0,1,0,0],[0,0,1,0]])", R"([[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,2]])",
                            R"([[1,0,0,0],[0,1,0,0],[0,0,1,"x"],[0,0,0,1]])", R"("identity")"}) {
        j["scans"][0]["transform"] = nlohmann::json::parse(bad);
        writeFileAtomically(dir.file("bad.fenestra"), j.dump());
        EXPECT_THROW(loadProject(dir.file("bad.fenestra")), ParseError) << bad;
    }
}
