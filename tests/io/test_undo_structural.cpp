// Undo checked independently of the project serialiser (issue 15): random sequences of EVERY
// command type are undone to the start and redone to the end, and the document is compared by
// sameDocument() below — field by field over the in-memory model (façades, every shape, groups,
// templates, scan layers with their point states and transforms, the id counters) — never through
// documentToJson/canonicalDump, which would share any blind spot of the writer. The final document
// is also saved, loaded (scan layers re-read from their files) and compared again, which catches
// state the writer leaves out. Lives in the io suite because the round trip re-reads scan files.

#include "io/point_cloud_io.h"
#include "io/scan_layer_io.h"
#include "common/document_compare.h"
#include "io_test_util.h"
#include "io/offc_io.h"

#include "model/commands/point_commands.h"
#include "model/commands/scan_transform.h"
#include "model/commands/template_commands.h"
#include "model/editing.h"
#include "model/error.h"
#include "model/project_file.h"
#include "model/session.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <random>

using namespace fenestra;
using namespace fenestra::test;

namespace {

// The command types the random sequences draw from; the test asserts every one was applied.
enum Edit {
    SplitAt, SplitRelative, AutoSplit, MoveLine, RemoveLine, Attributes_, AddPolygon, SetPolygon, RemovePolygon,
    CreateGroup, CreateSyncGroup, DeleteGroup, RenameGroup, AddToGroup, SubtractFromGroup, UnionGroups, AddFacade,
    AddTemplate, RemoveTemplate, ReplaceTemplate, RenameTemplate, TemplateWeight, AssignTemplate, AssignmentWeight,
    ScanTransform, SelectPoints, HidePoints, ShowPoints, DeletePoints, AddLayer, RemoveLayer, kEditCount
};
const char* kEditNames[kEditCount] = {
    "splitAt", "splitRelative", "applyAutoSplit", "moveSplitLine", "removeSplitLine", "setAttributes", "addPolygon", "setPolygon",
    "removePolygon", "createGroup", "createSyncGroup", "deleteGroup", "renameGroup", "addToGroup", "subtractFromGroup",
    "unionGroups", "addFacade", "addTemplate", "removeTemplate", "replaceTemplate", "renameTemplate", "setTemplateWeight",
    "assignTemplate", "setAssignmentWeight", "SetScanTransform", "select points", "hide points", "show points",
    "delete points", "AddScanLayer", "RemoveScanLayer"};

struct Fixture {
    TempDir dir;
    std::string cloudPath;
    std::shared_ptr<const PointCloud> cloud;
    CodedPlanarMesh window;

    Fixture() {
        PointCloud c;
        for (int i = 0; i < 200; ++i) c.positions.push_back({0.05f * static_cast<float>(i % 20), 0.0f, 0.1f * static_cast<float>(i / 20)});
        cloudPath = dir.file("wall.ply");
        writePointCloud(cloudPath, c);
        cloud = std::make_shared<const PointCloud>(readPointCloud(cloudPath));
        window = readCodedMesh(std::string(FENESTRA_SOURCE_DIR) + "/assets/templates/sample_window.offc");
    }

    ScanLayer layer(const std::string& name) const {
        ScanLayer l;
        l.name = name;
        l.sourcePath = cloudPath;
        l.cloud = cloud;
        return l;
    }
};

class RandomEditor {
public:
    RandomEditor(Session& s, const Fixture& f, unsigned seed) : m_s(s), m_f(f), m_rng(seed) {}

    /// One random gesture of a random type; returns the type if it was applied, kEditCount if refused.
    int step(std::array<int, kEditCount>& applied) {
        const Document& doc = m_s.document();
        const Document before = doc;  // copy: the refused-edit check compares against it
        const std::size_t steps = m_s.undoStack().size();
        const int kind = static_cast<int>(m_rng() % kEditCount);
        try {
            if (!apply(kind)) return kEditCount;
        } catch (const Error&) {
            const std::string diff = firstDifference(before, doc);
            EXPECT_EQ(diff, "") << "a refused " << kEditNames[kind] << " changed the document";
            EXPECT_EQ(m_s.undoStack().size(), steps) << kEditNames[kind];
            return kEditCount;
        }
        EXPECT_EQ(m_s.undoStack().size(), steps + 1) << kEditNames[kind] << " is not exactly one undo step";
        m_s.pruneSelection();
        ++applied[static_cast<std::size_t>(kind)];
        return kind;
    }

private:
    double unit() { return std::uniform_real_distribution<double>(0.05, 0.95)(m_rng); }
    template <class T>
    const T& pick(const std::vector<T>& v) { return v[m_rng() % v.size()]; }
    std::vector<NodeId> allShapes() const {
        std::vector<NodeId> all;
        for (const Facade& f : m_s.document().facades())
            for (NodeId n : m_s.document().tree().subtree(f.root)) all.push_back(n);
        return all;
    }
    std::vector<NodeId> someLeaves(std::size_t most) {
        const Document& doc = m_s.document();
        std::vector<NodeId> leaves = doc.tree().leaves(pick(doc.facades()).root);
        std::shuffle(leaves.begin(), leaves.end(), m_rng);
        leaves.resize(std::min(leaves.size(), most));
        return leaves;
    }
    GroupId someGroup() {
        const auto& g = m_s.document().groups();
        return g.empty() ? kNoGroup : g[m_rng() % g.size()].id;
    }
    std::string someTemplate() {
        const auto& t = m_s.document().templates().all();
        return t.empty() ? std::string("none") : t[m_rng() % t.size()].name();
    }
    ScanLayerId someLayer() {
        const auto& l = m_s.document().scans().all();
        return l.empty() ? kNoScanLayer : l[m_rng() % l.size()].id;
    }
    std::vector<std::uint32_t> somePoints() {
        std::vector<std::uint32_t> idx;
        const std::uint32_t a = static_cast<std::uint32_t>(m_rng() % 200), n = static_cast<std::uint32_t>(1 + m_rng() % 60);
        for (std::uint32_t i = a; i < std::min<std::uint32_t>(200, a + n); ++i) idx.push_back(i);
        return idx;
    }

    bool apply(int kind) {
        UndoStack& st = m_s.undoStack();
        const Document& doc = m_s.document();
        const std::vector<NodeId> all = allShapes();
        const NodeId n = pick(all);
        const Shape& sh = doc.tree().shape(n);
        const SplitDirection d = m_rng() % 2 ? SplitDirection::Horizontal : SplitDirection::Vertical;
        const SyncScope scope = m_s.syncScope();
        switch (kind) {
            case SplitAt: splitAt(st, n, d, sh.rect.start(d) + unit() * sh.rect.extent(d), scope); return true;
            case SplitRelative: splitRelative(st, someLeaves(3), d, {0.3, 0.6}, "group split"); return true;
            case AutoSplit: {
                if (!sh.isLeaf()) return false;
                AutoSplitApplication r;
                r.node = n;
                r.direction = d;
                r.positions = {sh.rect.start(d) + 0.25 * sh.rect.extent(d), sh.rect.start(d) + 0.75 * sh.rect.extent(d)};
                r.labels = {0, 1, 0};
                applyAutoSplit(st, {r}, 2, "auto-split");
                return true;
            }
            case MoveLine:
                if (sh.isLeaf()) return false;
                moveSplitLine(st, n, int(m_rng() % (sh.children.size() - 1)),
                              sh.rect.start(sh.splitDirection) + unit() * sh.rect.extent(sh.splitDirection), scope);
                return true;
            case RemoveLine:
                if (sh.isLeaf()) return false;
                removeSplitLine(st, n, int(m_rng() % (sh.children.size() - 1)), scope);
                return true;
            case Attributes_: {
                AttributeEdit e;
                switch (m_rng() % 4) {
                    case 0: e.depth = m_rng() % 2 ? std::optional<double>(unit() * 10) : std::optional<double>(); break;
                    case 1: e.material = std::optional<int>(int(m_rng() % 5)); break;
                    case 2: e.color = std::optional<Color>(Color{float(unit()), float(unit()), float(unit())}); break;
                    default: break;
                }
                e.semantic = static_cast<SemanticClass>(m_rng() % 12);
                if (m_rng() % 2) e.extraSet = {{"k" + std::to_string(m_rng() % 3), "v" + std::to_string(m_rng() % 100)}};
                else e.extraErase = {"k" + std::to_string(m_rng() % 3)};
                setAttributes(st, {n}, e);
                return true;
            }
            case AddPolygon: addPolygon(st, n, Polygon{{{0, 0}, {1, 0}, {unit(), 1}}}, scope); return true;
            case SetPolygon:
                if (sh.polygons.empty()) return false;
                setPolygon(st, n, 0, Polygon{{{unit(), 0}, {1, unit()}, {0, 1}, {0, 0.5}}}, scope);
                return true;
            case RemovePolygon:
                if (sh.polygons.empty()) return false;
                removePolygon(st, n, int(m_rng() % sh.polygons.size()), scope);
                return true;
            case CreateGroup: createGroup(st, "g" + std::to_string(m_rng() % 1000), {n}); return true;
            case CreateSyncGroup: m_s.setActiveSyncGroup(createSyncGroup(st, "sync" + std::to_string(m_rng() % 1000), someLeaves(3))); return true;
            case DeleteGroup: deleteGroup(st, someGroup()); return true;
            case RenameGroup: renameGroup(st, someGroup(), "r" + std::to_string(m_rng() % 1000)); return true;
            case AddToGroup: addToGroup(st, someGroup(), {n}); return true;
            case SubtractFromGroup: subtractFromGroup(st, someGroup(), {n}); return true;
            case UnionGroups: unionGroups(st, someGroup(), someGroup(), "u" + std::to_string(m_rng() % 1000)); return true;
            case AddFacade: {
                if (doc.facades().size() >= 3) return false;
                Facade f;
                f.name = "f" + std::to_string(doc.facades().size());
                f.imagePath = m_f.dir.file("image" + std::to_string(doc.facades().size()) + ".png");
                f.imageWidth = 300 + int(m_rng() % 300);
                f.imageHeight = 200 + int(m_rng() % 300);
                f.metresPerUnit = 0.01 + 0.001 * double(m_rng() % 10);
                addFacade(st, f);
                return true;
            }
            case AddTemplate: {
                TemplateEntry e;
                e.mesh = m_f.window;
                e.mesh.name = "T" + std::to_string(m_rng() % 4);
                e.weight = 0.5 + unit();
                addTemplate(st, e);
                return true;
            }
            case RemoveTemplate: removeTemplate(st, someTemplate(), m_rng() % 2 == 0); return true;
            case ReplaceTemplate: {
                const std::string name = someTemplate();
                const TemplateEntry* old = doc.templates().find(name);
                if (!old) return false;
                TemplateEntry e = *old;
                e.mesh.vertices[0].x += 0.01;
                e.weight = 0.5 + unit();
                replaceTemplate(st, name, e);
                return true;
            }
            case RenameTemplate: renameTemplate(st, someTemplate(), "R" + std::to_string(m_rng() % 4)); return true;
            case TemplateWeight: setTemplateWeight(st, someTemplate(), 0.25 + unit()); return true;
            case AssignTemplate: {
                std::optional<TemplateAssignment> a;
                if (m_rng() % 4) {
                    a = TemplateAssignment{someTemplate(), {unit() * 10, unit() * 10}, 0.5 + unit(), std::nullopt};
                    if (m_rng() % 2) a->score = unit();
                }
                assignTemplate(st, {n}, a, scope);
                return true;
            }
            case AssignmentWeight: setAssignmentWeight(st, {n}, 0.25 + unit(), scope); return true;
            case ScanTransform: {
                const ScanLayerId l = someLayer();
                st.push(std::make_unique<SetScanTransform>(l, yawAndTranslate(unit() * 20 - 10, {unit(), unit(), 0.0}, {0, 0, 0}), "nudge"));
                return true;
            }
            case SelectPoints:
                st.push(std::make_unique<SetPointStates>(someLayer(), somePoints(), PointStateChange{kPointSelected, 0}, "select"));
                return true;
            case HidePoints:
                st.push(std::make_unique<SetPointStates>(someLayer(), somePoints(), PointStateChange{kPointHidden, kPointSelected}, "hide"));
                return true;
            case ShowPoints:
                st.push(SetPointStates::forAll(someLayer(), kPointHidden, PointStateChange{0, kPointHidden}, "show all"));
                return true;
            case DeletePoints:
                st.push(SetPointStates::forAll(someLayer(), kPointSelected, PointStateChange{kPointDeleted, kPointSelected}, "delete selection"));
                return true;
            case AddLayer:
                if (doc.scans().size() >= 3) return false;
                st.push(std::make_unique<AddScanLayer>(m_f.layer("wall " + std::to_string(m_rng() % 100) + ".ply")));
                return true;
            case RemoveLayer:
                st.push(std::make_unique<RemoveScanLayer>(someLayer()));
                return true;
        }
        return false;
    }

    Session& m_s;
    const Fixture& m_f;
    std::mt19937 m_rng;
};

Session startSession(const Fixture& f) {
    Session s;
    Facade facade;
    facade.name = "front";
    facade.imagePath = f.dir.file("front.png");
    facade.imageWidth = 1000;
    facade.imageHeight = 800;
    addFacade(s.undoStack(), facade);
    s.undoStack().push(std::make_unique<AddScanLayer>(f.layer("wall.ply")));
    s.undoStack().clear();
    return s;
}

}  // namespace

TEST(UndoStructural, EveryCommandTypeUndoesToTheStartRedoesToTheEndAndSurvivesSaveAndLoad) {
    const Fixture f;
    std::array<int, kEditCount> applied{};
    for (unsigned seed = 1; seed <= 30; ++seed) {
        Session s = startSession(f);
        const Document initial = s.document();
        RandomEditor editor(s, f, seed);
        for (int i = 0; i < 150; ++i) editor.step(applied);
        const Document final = s.document();
        const std::size_t steps = s.undoStack().size();
        while (s.undoStack().canUndo()) s.undoStack().undo();
        // Undo need not give id counters back (ids stay unique), everything else it must.
        ASSERT_EQ(firstDifference(s.document(), initial, {.counters = false}), "") << "seed " << seed << " after undoing " << steps;
        while (s.undoStack().canRedo()) s.undoStack().redo();
        ASSERT_EQ(firstDifference(s.document(), final), "") << "seed " << seed << " after redoing " << steps;

        const std::string path = f.dir.file("seed" + std::to_string(seed) + ".fenestra");
        saveProject(s.document(), path);
        std::unique_ptr<Document> loaded = loadProject(path);
        const std::vector<std::string> problems = resolveScanLayers(*loaded);
        ASSERT_TRUE(problems.empty()) << problems.front();
        ASSERT_EQ(firstDifference(*loaded, final, {.layerIds = false, .selectionBits = false}), "") << "seed " << seed << " after save and load";
    }
    std::string counts;
    for (int k = 0; k < kEditCount; ++k) {
        EXPECT_GE(applied[static_cast<std::size_t>(k)], 3) << kEditNames[k] << " was (almost) never applied";
        counts += std::string(k ? ", " : "") + kEditNames[k] + " " + std::to_string(applied[static_cast<std::size_t>(k)]);
    }
    std::cout << "applied over 30 sequences: " << counts << "\n";
}

TEST(UndoStructural, AScanLayerWithoutAFileIsRefusedBySaveNotDropped) {
    // The writer names layers by their file; a layer generated in memory used to vanish from the
    // saved project without a word (project_file.cpp). Now the save refuses and writes nothing.
    const Fixture f;
    Session s = startSession(f);
    ScanLayer generated = f.layer("synthetic scan");
    generated.sourcePath.clear();
    s.undoStack().push(std::make_unique<AddScanLayer>(generated));
    const std::string path = f.dir.file("generated.fenestra");
    EXPECT_THROW(saveProject(s.document(), path), InvalidStateError);
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_NE(messageOf<InvalidStateError>([&] { saveProject(s.document(), path); }).find("'synthetic scan'"), std::string::npos);
    s.undoStack().undo();
    saveProject(s.document(), path);  // without it the document saves and loads as before
    EXPECT_EQ(loadProject(path)->scans().pending().size(), 1u);
}

TEST(UndoStructural, TheComparisonSeesAOneFieldChange) {
    // The comparison itself must not be blind: each of these one-field changes is reported.
    const Fixture f;
    Session s = startSession(f);
    splitAt(s.undoStack(), s.document().facades()[0].root, SplitDirection::Horizontal, 400);
    const Document base = s.document();
    auto differs = [&](const std::function<void(Document&)>& change) {
        Document d = base;
        change(d);
        return firstDifference(base, d);
    };
    const NodeId leaf = base.tree().shape(base.facades()[0].root).children[0];
    EXPECT_EQ(differs([&](Document& d) { d.tree().edit(leaf).attributes.extra["x"] = "1"; }), "shape " + std::to_string(leaf) + ": extra attributes");
    EXPECT_EQ(differs([&](Document& d) { d.tree().edit(leaf).clusterId = 9; }), "shape " + std::to_string(leaf) + ": cluster id -1 vs 9");
    EXPECT_EQ(differs([&](Document& d) { d.facades()[0].metresPerUnit = 0.02; }), "façade 0: metres per unit");
    EXPECT_EQ(differs([&](Document& d) { d.scans().edit(d.scans().all()[0].id).transform[3][0] = 1.0; }), "scan layer 0: transform");
    EXPECT_EQ(differs([&](Document& d) {
                  ScanLayer& l = d.scans().edit(d.scans().all()[0].id);
                  l.ensureStates();
                  l.pointStates[7] = kPointHidden;
              }),
              "scan layer 0: state of point 7: 0 vs 2");
}
