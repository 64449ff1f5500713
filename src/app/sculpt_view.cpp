#include "app/sculpt_view.h"

#include "algo/lidar/enhance_pipeline.h"
#include "algo/lidar/wall_mapping.h"
#include "algo/sculpt/sculpt.h"
#include "algo/sculpt/sculpt_preview.h"
#include "app/background_task.h"
#include "app/studio.h"
#include "app/template_studio.h"
#include "model/error.h"

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <set>
#include <thread>

namespace fenestra {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool hasLidarFacade(const Document& doc) {
    for (const Facade& f : doc.facades())
        if (f.wallFrame) return true;
    return false;
}

}  // namespace

Mesh templateBlockMesh(const CodedPlanarMesh& mesh, double depthScale) {
    validate(mesh, mesh.name.empty() ? "template" : mesh.name);
    const CodedPlanarMesh::Bounds b = mesh.bounds();
    const double margin = 0.3;
    double depth = 0;
    for (const CodedFace& f : mesh.faces)
        for (const FaceCode& c : f.codes) depth += c.depth * depthScale;
    const double W = b.width() + 2 * margin, H = b.height() + 2 * margin, T = std::max(1.0, depth + 0.5);
    // The block: front face on the plane y = 0 facing −y (the street), +Z up, the building at +y.
    sculpt::SculptBox block;
    block.base = {{W, 0, 0}, {0, 0, 0}, {0, 0, H}, {W, 0, H}};  // counter-clockwise seen from +y
    block.extrusion = {0, T, 0};
    const Mesh coarse = sculpt::boxMesh(block);
    sculpt::PlacedElement e;
    e.cpm = mesh;
    e.frame.origin = {0, 0, 0};
    e.frame.u = {1, 0, 0};
    e.frame.v = {0, 0, 1};
    e.frame.normal = {0, -1, 0};
    e.frame.width = W;
    e.frame.height = H;
    e.position = {margin - b.x0, margin - b.y0};
    e.depthScale = depthScale;
    return sculpt::sculpt(coarse, std::vector<sculpt::PlacedElement>{e}).mesh;
}

// The coarse model, keyed by the scan layers it came from.
struct SculptView::Coarse {
    std::string key;
    std::shared_ptr<const Mesh> mesh;
    std::string problem;
    BackgroundTasks fitting;  // the box fitted to a scan's wall planes, when there is no mesh layer
    std::shared_ptr<Mesh> fitted = std::make_shared<Mesh>();
};

struct SculptView::Exact {
    BackgroundTasks tasks;
    std::uint64_t revision = ~0ull;  // of the running or finished job
    bool ready = false;
    Mesh mesh;
    std::string path;
    std::string problem;
    double ms = 0.0;
    struct Result {
        Mesh mesh;
        sculpt::SculptStats stats;
    };
    std::shared_ptr<Result> result;
};

SculptView::SculptView(Studio& studio) : m_studio(studio), m_coarse(std::make_unique<Coarse>()), m_exact(std::make_unique<Exact>()) {}

SculptView::~SculptView() = default;

bool SculptView::animating() const {
    // Waiting for data: the exact mesh, the coarse box, or a job of the template studio.
    return m_exact->tasks.busy() || m_coarse->fitting.busy() || m_studio.templateStudio().tasks().busy();
}

const Mesh& SculptView::shownMesh() const {
    static const Mesh empty;
    if (m_showingExact) return m_exact->mesh;
    return m_preview ? m_preview->mesh() : empty;
}

std::size_t SculptView::elementCount() const { return m_preview ? m_preview->elements().size() : 0; }

std::string SculptView::statusText() const {
    char buf[200];
    if (!m_problem.empty()) return m_problem;
    if (!m_preview) return "nothing to sculpt";
    if (m_showingExact)
        std::snprintf(buf, sizeof buf, "exact, %zu elements, %.0f ms (%s)", elementCount(), m_exact->ms, m_exact->path.c_str());
    else
        std::snprintf(buf, sizeof buf, "preview, %zu elements, %.1f ms%s", elementCount(), m_previewMs, m_exact->tasks.busy() ? "; exact mesh computing…" : "");
    return buf;
}

bool SculptView::syncCoarse() {
    Coarse& c = *m_coarse;
    const Document& doc = m_studio.session().document();
    // Same rule as the sculpt action: the first mesh layer, else the box of the first scan.
    const ScanLayer* meshLayer = nullptr;
    const ScanLayer* cloudLayer = nullptr;
    for (const ScanLayer& l : doc.scans().all()) {
        if (l.isMesh() && !meshLayer) meshLayer = &l;
        if (l.isCloud() && !cloudLayer) cloudLayer = &l;
    }
    const std::string key = meshLayer ? "mesh " + std::to_string(meshLayer->id) : cloudLayer ? "box " + std::to_string(cloudLayer->id) : "";
    if (key.empty()) {
        c.key.clear();
        c.mesh.reset();
        m_problem = "no coarse model: open the building's mesh or its scan";
        return false;
    }
    if (key != c.key) {
        c.key = key;
        c.mesh.reset();
        c.problem.clear();
        if (meshLayer) {
            c.mesh = meshLayer->mesh;
        } else if (!c.fitting.busy()) {
            auto cloud = cloudLayer->cloud;
            auto out = c.fitted;
            c.fitting.start("fit the coarse box", [cloud, out](TaskProgress&) -> TaskApply {
                lidar::PlaneSegmentationParams seg;
                const auto segments = lidar::detectVerticalPlanes(*cloud, seg);
                if (segments.empty()) throw InvalidArgumentError("no vertical wall plane found in the scan to fit a box to");
                *out = lidar::boxFromSegments(*cloud, segments);
                return [](Session&) {};
            });
        }
    }
    if (auto done = c.fitting.poll()) {
        if (done->status == TaskOutcome::Status::Finished)
            c.mesh = std::make_shared<const Mesh>(*c.fitted);
        else
            c.problem = "coarse box: " + done->error;
        m_revision = ~0ull;  // rebuild with it
    }
    if (!c.problem.empty()) {
        m_problem = c.problem;
        return false;
    }
    if (!c.mesh) {
        m_problem = "fitting the coarse box to the scan…";
        return false;
    }
    return true;
}

void SculptView::rebuild() {
    const Document& doc = m_studio.session().document();
    m_problem.clear();
    m_showingExact = false;
    m_dragApplied = false;
    if (!hasLidarFacade(doc)) {
        m_preview.reset();
        m_problem = doc.facades().empty() ? "no façade yet: open a scan and run Enhance (Ctrl+Shift+E) or facade-split"
                                          : "no LiDAR façade: the sculpted model needs walls from facade-split or enhance";
        return;
    }
    if (!syncCoarse()) {
        m_preview.reset();
        return;
    }
    try {
        const auto t0 = std::chrono::steady_clock::now();
        lidar::DocumentSculptInput in = lidar::sculptInputFromDocument(doc, *m_coarse->mesh);
        m_elementShapes.clear();
        m_elementTemplates.clear();
        m_elementWeights.clear();
        for (const lidar::DocumentElement& w : in.where) {
            m_elementShapes.push_back(w.shape);
            m_elementTemplates.push_back(w.templateName);
            const auto& a = doc.tree().shape(w.shape).attributes.templateAssignment;
            m_elementWeights.push_back(a ? a->weight : 1.0);
        }
        m_preview = std::make_unique<sculpt::SculptPreview>(in.rectified, in.elements);
        m_previewMs = msSince(t0);
        ++m_previewBuilds;
        ++m_meshVersion;
        // The exact mesh of this revision, off the UI thread on a copy of the input.
        Exact& x = *m_exact;
        x.ready = false;
        x.revision = doc.revision();
        if (x.tasks.busy()) x.tasks.cancel();  // superseded; started again once it has ended
        if (!x.tasks.busy()) {
            auto input = std::make_shared<lidar::DocumentSculptInput>(std::move(in));
            x.result = std::make_shared<Exact::Result>();
            auto result = x.result;
            x.tasks.start("exact sculpt", [input, result](TaskProgress& p) -> TaskApply {
                sculpt::SculptResult r = lidar::sculptDocumentInput(*input);
                p.checkCancelled();
                result->mesh = std::move(r.mesh);
                result->stats = r.stats;
                return [](Session&) {};
            });
        }
    } catch (const Error& e) {
        m_preview.reset();
        m_problem = e.what();
    }
}

void SculptView::applyDrag() {
    const DepthDrag& d = m_studio.templateStudio().depthDrag();
    if (!m_preview) return;
    if (!d.active) {
        if (m_dragApplied) m_revision = ~0ull;  // a drag that ended without an edit: back to the document's depths
        return;
    }
    const Session& s = m_studio.session();
    const Document& doc = s.document();
    // The shapes a placements drag acts on, as the commit will (template-shape-weight): the selection's placed shapes and
    // their sync counterparts, else every placed shape.
    std::set<NodeId> targets;
    if (d.placements) {
        for (NodeId n : s.selection())
            if (doc.tree().contains(n))
                for (NodeId c : correspondingShapes(doc, n, s.syncScope()))
                    if (doc.tree().shape(c).attributes.templateAssignment) targets.insert(c);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto& elements = m_preview->elements();
    bool changed = false;
    for (std::size_t i = 0; i < elements.size(); ++i) {
        const TemplateEntry* e = doc.templates().find(m_elementTemplates[i]);
        const double lib = e ? e->weight : 1.0;
        double scale = elements[i].depthScale;
        if (d.placements && (targets.empty() || targets.count(m_elementShapes[i]))) scale = lib * d.value;
        if (!d.placements && m_elementTemplates[i] == d.templateName) scale = d.value * m_elementWeights[i];
        if (std::abs(scale - elements[i].depthScale) > 1e-12) {
            try {
                m_preview->setDepthScale(i, scale);
                changed = true;
            } catch (const Error& err) {
                m_problem = err.what();
            }
        }
    }
    if (changed) {
        m_previewMs = msSince(t0);
        ++m_previewUpdates;
        ++m_meshVersion;
        m_showingExact = false;
        m_dragApplied = true;
    }
}

void SculptView::update() {
    const Document& doc = m_studio.session().document();
    // A coarse box that finished fitting (collected by syncCoarse in rebuild) asks for a rebuild.
    if (m_coarse->fitting.busy() && !m_coarse->fitting.running()) m_revision = ~0ull;
    if (!m_studio.templateStudio().depthDrag().active && doc.revision() != m_revision) {
        m_revision = doc.revision();
        rebuild();
    }
    applyDrag();
    Exact& x = *m_exact;
    if (auto out = x.tasks.poll()) {
        const bool current = x.revision == m_revision && out->status == TaskOutcome::Status::Finished;
        if (current) {
            x.mesh = std::move(x.result->mesh);
            x.path = x.result->stats.path;
            x.ms = x.result->stats.msTotal;
            m_exactMs = x.ms;
            x.ready = true;
            x.problem.clear();
            if (!m_studio.templateStudio().depthDrag().active && !m_dragApplied) {
                m_showingExact = true;
                ++m_meshVersion;
            }
        } else if (out->status == TaskOutcome::Status::Failed && x.revision == m_revision) {
            x.problem = out->error;
            m_problem = "exact sculpt failed (the preview stays): " + out->error;
        } else if (x.revision == m_revision) {
            m_revision = ~0ull;  // the job that ended was superseded: start the current one
        }
        m_studio.requestRedraw();
    }
}

bool SculptView::waitForExact() {
    for (int i = 0; i < 100000; ++i) {
        update();
        if (m_showingExact) return true;
        if (!m_exact->tasks.busy() && !m_coarse->fitting.busy() && (!m_preview || !m_exact->problem.empty())) return false;
        if (!m_exact->tasks.busy() && !m_coarse->fitting.busy() && m_exact->ready) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

void SculptView::input(const ViewInput& in, const render::ViewRect&) {
    if (in.down[0] && (in.dx != 0 || in.dy != 0)) {
        m_camera.orbit(float(-in.dx * 0.01), float(in.dy * 0.01));
        m_studio.requestRedraw();
    }
    if ((in.down[1] || in.down[2]) && (in.dx != 0 || in.dy != 0)) {
        const glm::mat4 v = m_camera.view();
        const glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
        const float s = m_camera.distance * 0.0015f;
        m_camera.target += (-float(in.dx) * right + float(in.dy) * up) * s;
        m_studio.requestRedraw();
    }
    if (in.wheel != 0 && in.hovered) {
        m_camera.dolly(float(std::pow(0.88, in.wheel)));
        m_studio.requestRedraw();
    }
    if (in.doubleClicked) m_framePending = true;
}

void SculptView::render(const render::ViewRect& rect, int) {
    update();
    if (!m_renderer) m_renderer = std::make_unique<render::MeshPreviewRenderer>();
    const Mesh& mesh = shownMesh();
    if (mesh.empty()) return;
    m_renderer->setMesh(mesh, m_meshVersion);
    if (m_framePending) {
        m_renderer->frame(m_camera, float(rect.width) / float(std::max(1, rect.height)));
        m_framePending = false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    m_renderer->draw(m_camera, rect, m_showingExact ? glm::vec3(0.82f, 0.78f, 0.70f) : glm::vec3(0.72f, 0.76f, 0.84f));
    if (measureDraw) glFinish();  // llvmpipe: the draw is CPU work; without this we would time the queueing
    m_drawMs = msSince(t0);
}

namespace {

class TemplatesPanel : public Panel {
public:
    explicit TemplatesPanel(Studio& s) : m_studio(s) {}
    std::string title() const override { return "Templates"; }
    void draw() override { m_studio.templateStudio().libraryContents(); }

private:
    Studio& m_studio;
};

}  // namespace

void registerTemplateStudio(StudioExtensions& ext) {
    ext.views.push_back([](Studio& s) { return std::make_unique<SculptView>(s); });
    ext.panels.push_back([](Studio& s) { return std::make_unique<TemplatesPanel>(s); });
    ext.openers.push_back({[](const std::string& e) { return e == ".offc" || e == "offc"; },
                           [](Studio& s, const std::string& path) {
                               if (!s.runAction("template-load", ActionArgs{{path}, {}, {}}))
                                   throw InvalidArgumentError("could not load the template (see the log)");
                               s.runAction("template-library", ActionArgs{{"on"}, {}, {}});
                           }});
}

}  // namespace fenestra
