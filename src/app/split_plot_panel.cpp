#include "app/split_plot_panel.h"

#include "app/studio.h"
#include "model/error.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

namespace fenestra {

SplitPlotData splitPlotData(const lidar::FacadeGrid& g, const lidar::SplitParams& p) {
    SplitPlotData d;
    d.width = g.width;
    d.height = g.height;
    d.step = g.functions.step > 0 ? g.functions.step : p.sampleStep;
    d.horizontal = g.functions.horizontal;
    for (double v : d.horizontal) d.horizontalMax = std::max(d.horizontalMax, v);
    d.floorLines = g.floorLines;
    // The floor rule of splitFacade, replayed to tell which minima it kept: deepest first, a
    // minimum is kept when it is minFloorHeight from the ends and from every kept one.
    std::vector<std::size_t> order(g.functions.minima.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto value = [&](double y) { return sampleAt(d.horizontal, g.functions.y0, d.step, y); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return value(g.functions.minima[a]) < value(g.functions.minima[b]); });
    std::vector<double> kept;
    d.minima.resize(order.size());
    for (std::size_t k : order) {
        const double y = g.functions.minima[k];
        SplitPlotMinimum& m = d.minima[k];
        m.y = y;
        m.value = value(y);
        if (y < p.minFloorHeight || g.height - y < p.minFloorHeight) {
            m.rejected = "edge";
            continue;
        }
        bool ok = true;
        for (double q : kept) ok = ok && std::abs(q - y) >= p.minFloorHeight;
        if (!ok) {
            m.rejected = "near";
            continue;
        }
        m.accepted = true;
        kept.push_back(y);
    }
    d.confidentFloor = g.confidentFloor;
    if (g.confidentFloor >= 0 && g.confidentFloor < static_cast<int>(g.floors.size())) {
        d.floorBottom = g.floors[static_cast<std::size_t>(g.confidentFloor)].bottom;
        d.floorTop = g.floors[static_cast<std::size_t>(g.confidentFloor)].top;
    }
    d.vertical = g.functions.vertical;
    d.columnLines = g.columnLines;
    for (std::size_t i = 0; i < g.floors.size(); ++i) {
        const lidar::FloorRow& fl = g.floors[i];
        char head[128];
        std::snprintf(head, sizeof head, "region %d, floor %zu [%.2f, %.2f] m, %s: ", fl.region, i, fl.bottom, fl.top, lidar::toString(fl.kind));
        d.replication.push_back(head + fl.replication);
    }
    // Interior zero runs: after a 1→0 and before a 0→1 transition (zeroIntervalMedians' runs).
    const auto& f = d.vertical;
    std::size_t i = 0;
    while (i < f.size() && f[i] == 0) ++i;
    while (i < f.size()) {
        if (f[i]) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < f.size() && f[j] == 0) ++j;
        if (j < f.size()) d.zeroIntervals.emplace_back(g.functions.x0 + d.step * static_cast<double>(i), g.functions.x0 + d.step * static_cast<double>(j - 1));
        i = j;
    }
    return d;
}

double sampleAt(const std::vector<double>& f, double x0, double step, double x) {
    if (f.empty() || !(step > 0)) return std::numeric_limits<double>::quiet_NaN();
    const double k = std::round((x - x0) / step);
    if (!(k >= 0) || k >= static_cast<double>(f.size())) return std::numeric_limits<double>::quiet_NaN();
    return f[static_cast<std::size_t>(k)];
}

lidar::WallFrame2D resplitFrame(const Facade& f, const glm::dvec3& cloudOrigin) {
    if (!f.wallFrame) throw InvalidArgumentError("façade " + f.name + " is not a LiDAR wall (it has no wall frame)");
    // Exactly facade-resplit's frame (algo/lidar_actions.cpp), so the plot shows what Apply splits.
    lidar::WallFrame2D fr;
    fr.origin = f.wallFrame->origin + (f.wallFrame->heightMetres - f.imageHeight * f.metresPerUnit) * f.wallFrame->v - cloudOrigin;
    fr.u = f.wallFrame->u;
    fr.v = f.wallFrame->v;
    fr.normal = f.wallFrame->normal;
    fr.width = f.imageWidth * f.metresPerUnit;
    fr.height = f.imageHeight * f.metresPerUnit;
    return fr;
}

SplitPlotResult computeSplitPlot(const PointCloud& cloud, const std::vector<std::uint8_t>& states, const glm::dmat4& transform,
                                 const Facade& facade, const lidar::SplitParams& params) {
    SplitPlotResult r;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        // The same points facade-resplit splits: visible ones, moved by the layer's registration.
        PointCloud pts;
        pts.origin = cloud.origin;
        pts.positions.reserve(cloud.size());
        const bool move = transform != glm::dmat4(1.0);
        const glm::dmat4 m = transformAbout(transform, cloud.origin);
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!states.empty() && (states[i] & (kPointHidden | kPointDeleted))) continue;
            pts.positions.push_back(move ? glm::vec3(m * glm::dvec4(glm::dvec3(cloud.positions[i]), 1.0)) : cloud.positions[i]);
        }
        const lidar::WallFrame2D fr = resplitFrame(facade, cloud.origin);
        const auto wall = lidar::wallPointsFromFrame(pts, fr);
        r.wallPoints = wall.size();
        r.grid = lidar::splitFacade(wall, fr.width, fr.height, params);
        r.plot = splitPlotData(r.grid, params);
    } catch (const std::exception& e) {
        r.error = e.what();
    }
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

ActionArgs resplitArgs(int facadeIndex, const lidar::SplitParams& p) {
    ActionArgs a;
    a.positional = {std::to_string(facadeIndex)};
    char buf[64];
    for (const auto& [key, v] : {std::pair{"h", p.h}, std::pair{"w", p.w}, std::pair{"alpha", p.alpha}}) {
        std::snprintf(buf, sizeof buf, "%.17g", v);
        a.named[key] = buf;
    }
    // One char each (GCC 12 reports a false -Wrestrict for assigning a ?: of literals).
    a.named.insert_or_assign("ground", std::string(1, p.groundFloor ? '1' : '0'));
    a.named.insert_or_assign("top", std::string(1, p.topFloor ? '1' : '0'));
    return a;
}

int splitPlotFacade(const Session& s) {
    const Document& doc = s.document();
    if (!s.selection().empty()) {
        const int i = doc.facadeIndexOf(s.selection().front());
        if (i >= 0 && doc.facades()[static_cast<std::size_t>(i)].wallFrame) return i;
    }
    for (std::size_t i = 0; i < doc.facades().size(); ++i)
        if (doc.facades()[i].wallFrame) return static_cast<int>(i);
    return -1;
}

// ---- the panel -----------------------------------------------------------------------------------

struct SplitPlotPanel::Job {
    std::string key;
    std::thread worker;
    std::mutex mutex;
    std::shared_ptr<const SplitPlotResult> result;  // set by the worker
    ~Job() {
        if (worker.joinable()) worker.join();
    }
    std::shared_ptr<const SplitPlotResult> done() {
        std::lock_guard<std::mutex> lock(mutex);
        return result;
    }
};

SplitPlotPanel::SplitPlotPanel(Studio& studio) : m_studio(studio) {}

SplitPlotPanel::~SplitPlotPanel() = default;

namespace {

const ScanLayer* firstCloud(const Document& doc) {
    // facade-resplit without scan= uses the first point-cloud layer: so does the plot.
    for (const ScanLayer& l : doc.scans().all())
        if (l.isCloud()) return &l;
    return nullptr;
}

}  // namespace

std::string SplitPlotPanel::currentKey(int& facade, const ScanLayer*& layer) const {
    const Document& doc = m_studio.session().document();
    facade = splitPlotFacade(m_studio.session());
    layer = firstCloud(doc);
    if (facade < 0 || !layer) return {};
    const Facade& f = doc.facades()[static_cast<std::size_t>(facade)];
    const WallFrame& w = *f.wallFrame;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%d|%.17g,%.17g,%.17g|%.17g,%.17g,%.17g|%.17g|%dx%d@%.17g|%.17g,%.17g,%.17g,%d,%d|%u,%llu,%llu", facade, w.origin.x,
                  w.origin.y, w.origin.z, w.u.x, w.u.y, w.u.z, w.heightMetres, f.imageWidth, f.imageHeight, f.metresPerUnit, m_params.h, m_params.w,
                  m_params.alpha, m_params.groundFloor ? 1 : 0, m_params.topFloor ? 1 : 0, layer->id,
                  static_cast<unsigned long long>(layer->stateVersion), static_cast<unsigned long long>(layer->transformVersion));
    return buf;
}

std::shared_ptr<const SplitPlotResult> SplitPlotPanel::update() {
    int facade = -1;
    const ScanLayer* layer = nullptr;
    const std::string key = currentKey(facade, layer);
    if (key.empty()) return nullptr;
    for (const auto& [k, r] : m_cache)
        if (k == key) return r;
    if (m_job) {
        if (auto r = m_job->done()) {
            m_cache.emplace_back(m_job->key, r);
            if (m_cache.size() > 8) m_cache.erase(m_cache.begin());
            const bool current = m_job->key == key;
            m_job.reset();
            if (current) return r;
        } else {
            return nullptr;  // still running; a newer key starts when it is done
        }
    }
    // The geometry is immutable and shared; states and the façade are copied, so the worker never
    // reads the document while the UI edits it.
    auto job = std::make_shared<Job>();
    job->key = key;
    std::shared_ptr<const PointCloud> cloud = layer->cloud;
    std::vector<std::uint8_t> states = layer->pointStates;
    const glm::dmat4 transform = layer->transform;
    const Facade f = m_studio.session().document().facades()[static_cast<std::size_t>(facade)];
    const lidar::SplitParams params = m_params;
    Job* raw = job.get();
    job->worker = std::thread([raw, cloud, states = std::move(states), transform, f, params] {
        auto r = std::make_shared<SplitPlotResult>(computeSplitPlot(*cloud, states, transform, f, params));
        std::lock_guard<std::mutex> lock(raw->mutex);
        raw->result = std::move(r);
    });
    ++m_computations;
    m_job = std::move(job);
    return nullptr;
}

std::shared_ptr<const SplitPlotResult> SplitPlotPanel::waitForResult() {
    for (int i = 0; i < 4; ++i) {
        if (auto r = update()) return r;
        if (!m_job) return nullptr;
        if (m_job->worker.joinable()) m_job->worker.join();
    }
    return update();
}

bool SplitPlotPanel::apply() {
    const int facade = splitPlotFacade(m_studio.session());
    if (facade < 0) return false;
    return m_studio.runAction("facade-resplit", resplitArgs(facade, m_params));
}

namespace {

// A "nice" tick spacing (1, 2, 5 × 10^k) giving about `count` ticks over `range`.
double tickStep(double range, int count) {
    if (!(range > 0)) return 1.0;
    const double raw = range / std::max(1, count);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10.0 * p;
}

constexpr ImU32 kAxis = IM_COL32(150, 150, 150, 255);
constexpr ImU32 kCurve = IM_COL32(230, 230, 230, 255);
constexpr ImU32 kAccepted = IM_COL32(235, 70, 60, 255);
constexpr ImU32 kRejected = IM_COL32(140, 140, 140, 255);
constexpr ImU32 kColumn = IM_COL32(80, 160, 255, 255);
constexpr ImU32 kZero = IM_COL32(80, 160, 255, 60);

}  // namespace

void SplitPlotPanel::plotHorizontal(const SplitPlotData& d) {
    // Fig. 5 d: height up the plot (as on the wall), F(L_H) to the right.
    const float left = 34, bottom = 16;
    const ImVec2 size(std::max(120.0f, ImGui::GetContentRegionAvail().x), 230.0f);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##fh", size);
    const bool hovered = ImGui::IsItemHovered();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 a(p0.x + left, p0.y + 4), b(p0.x + size.x - 4, p0.y + size.y - bottom);
    dl->AddRectFilled(a, b, IM_COL32(30, 30, 34, 255));
    const double H = std::max(d.height, d.step), F = d.horizontalMax > 0 ? d.horizontalMax : 1.0;
    const auto X = [&](double v) { return a.x + static_cast<float>(v / F) * (b.x - a.x); };
    const auto Y = [&](double y) { return b.y - static_cast<float>(y / H) * (b.y - a.y); };
    // Axes and ticks in metres.
    char buf[64];
    const double ts = tickStep(H, 6);
    for (double y = 0; y <= H + 1e-9; y += ts) {
        dl->AddLine(ImVec2(a.x - 3, Y(y)), ImVec2(a.x, Y(y)), kAxis);
        std::snprintf(buf, sizeof buf, "%g", y);
        dl->AddText(ImVec2(p0.x, Y(y) - 7), kAxis, buf);
    }
    dl->AddLine(ImVec2(a.x, a.y), ImVec2(a.x, b.y), kAxis);
    dl->AddLine(ImVec2(a.x, b.y), ImVec2(b.x, b.y), kAxis);
    std::snprintf(buf, sizeof buf, "F(L_H) 0 … %.3g   (y: m)", F);
    dl->AddText(ImVec2(a.x + 2, b.y + 1), kAxis, buf);
    // The curve, one min/max pair per pixel row so narrow minima stay visible.
    const int rows = std::max(1, static_cast<int>(b.y - a.y));
    const std::size_t n = d.horizontal.size();
    ImVec2 prev(0, 0);
    for (int r = 0; r <= rows && n > 0; ++r) {
        const std::size_t i0 = static_cast<std::size_t>(double(r) / (rows + 1) * double(n));
        const std::size_t i1 = std::max(i0 + 1, static_cast<std::size_t>(double(r + 1) / (rows + 1) * double(n)));
        double lo = 1e300, hi = -1e300;
        for (std::size_t i = i0; i < std::min(i1, n); ++i) lo = std::min(lo, d.horizontal[i]), hi = std::max(hi, d.horizontal[i]);
        const float y = Y(d.step * double(i0));
        const ImVec2 q(X(lo), y);
        if (r > 0) dl->AddLine(prev, q, kCurve);
        if (hi > lo) dl->AddLine(ImVec2(X(lo), y), ImVec2(X(hi), y), kCurve);
        prev = ImVec2(X(hi), y);
    }
    for (double y : d.floorLines) dl->AddLine(ImVec2(a.x, Y(y)), ImVec2(b.x, Y(y)), kAccepted, 1.5f);
    for (const SplitPlotMinimum& m : d.minima) {
        if (m.accepted) dl->AddCircleFilled(ImVec2(X(m.value), Y(m.y)), 3.5f, kAccepted);
        else dl->AddCircle(ImVec2(X(m.value), Y(m.y)), 3.5f, kRejected);
    }
    if (d.confidentFloor >= 0) {
        dl->AddRectFilled(ImVec2(b.x - 5, Y(d.floorTop)), ImVec2(b.x, Y(d.floorBottom)), kColumn);
    }
    if (hovered) {
        const ImVec2 mp = ImGui::GetIO().MousePos;
        const double y = std::clamp((b.y - mp.y) / (b.y - a.y), 0.0f, 1.0f) * H;
        const double v = sampleAt(d.horizontal, 0.0, d.step, y);
        dl->AddLine(ImVec2(a.x, Y(y)), ImVec2(b.x, Y(y)), IM_COL32(255, 255, 255, 70));
        const SplitPlotMinimum* near = nullptr;
        for (const SplitPlotMinimum& m : d.minima)
            if (std::abs(Y(m.y) - mp.y) < 5 && (!near || std::abs(m.y - y) < std::abs(near->y - y))) near = &m;
        if (near)
            ImGui::SetTooltip("y %.2f m  F(L_H) %.4g\nminimum %s", near->y, near->value,
                              near->accepted ? "accepted (floor line)" : near->rejected == "edge" ? "rejected: < 2 m from the wall's edge" : "rejected: < 2 m from a deeper line");
        else
            ImGui::SetTooltip("y %.2f m  F(L_H) %.4g", y, v);
    }
}

void SplitPlotPanel::plotVertical(const SplitPlotData& d) {
    // Fig. 5 f: x along the wall, F(L_V) ∈ {0, 1} up; zero intervals shaded, medians as lines.
    const float left = 34, bottom = 16;
    const ImVec2 size(std::max(120.0f, ImGui::GetContentRegionAvail().x), 80.0f);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##fv", size);
    const bool hovered = ImGui::IsItemHovered();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 a(p0.x + left, p0.y + 4), b(p0.x + size.x - 4, p0.y + size.y - bottom);
    dl->AddRectFilled(a, b, IM_COL32(30, 30, 34, 255));
    const double W = std::max(d.width, d.step);
    const auto X = [&](double x) { return a.x + static_cast<float>(x / W) * (b.x - a.x); };
    const float y0 = b.y - 2, y1 = a.y + 4;
    char buf[64];
    const double ts = tickStep(W, 5);
    for (double x = 0; x <= W + 1e-9; x += ts) {
        dl->AddLine(ImVec2(X(x), b.y), ImVec2(X(x), b.y + 3), kAxis);
        std::snprintf(buf, sizeof buf, "%g", x);
        dl->AddText(ImVec2(X(x) - 4, b.y + 2), kAxis, buf);
    }
    dl->AddText(ImVec2(p0.x, y1 - 2), kAxis, "1");
    dl->AddText(ImVec2(p0.x, y0 - 12), kAxis, "0");
    dl->AddText(ImVec2(p0.x, b.y + 2), kAxis, "x m");
    for (const auto& [x0, x1] : d.zeroIntervals) dl->AddRectFilled(ImVec2(X(x0), y1), ImVec2(X(x1 + d.step), y0), kZero);
    // The step function, one run at a time.
    const std::size_t n = d.vertical.size();
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j < n && d.vertical[j] == d.vertical[i]) ++j;
        const float y = d.vertical[i] ? y1 : y0;
        dl->AddLine(ImVec2(X(d.step * double(i)), y), ImVec2(X(d.step * double(j)), y), kCurve, 1.5f);
        if (j < n) dl->AddLine(ImVec2(X(d.step * double(j)), y0), ImVec2(X(d.step * double(j)), y1), kCurve);
        i = j;
    }
    for (double x : d.columnLines) dl->AddLine(ImVec2(X(x), a.y), ImVec2(X(x), b.y), kColumn, 1.5f);
    if (hovered) {
        const ImVec2 mp = ImGui::GetIO().MousePos;
        const double x = std::clamp((mp.x - a.x) / (b.x - a.x), 0.0f, 1.0f) * W;
        const double k = std::round(x / d.step);
        const int v = k >= 0 && k < double(n) ? d.vertical[static_cast<std::size_t>(k)] : -1;
        const double* col = nullptr;
        for (const double& c : d.columnLines)
            if (std::abs(X(c) - mp.x) < 4) col = &c;
        if (col) ImGui::SetTooltip("x %.2f m  F(L_V) %d\ncolumn line (median of a zero interval) at %.3f m", x, v, *col);
        else ImGui::SetTooltip("x %.2f m  F(L_V) %d", x, v);
    }
}

void SplitPlotPanel::draw() {
    Session& s = m_studio.session();
    const int facade = splitPlotFacade(s);
    if (facade < 0) {
        ImGui::TextWrapped("No LiDAR façade. Run facade-split on a scan (Split › Split scanned façades) and select one of its walls.");
        return;
    }
    const Facade& f = s.document().facades()[static_cast<std::size_t>(facade)];
    ImGui::Text("%s (façade %d)", f.name.c_str(), facade);
    bool release = false;
    float h = static_cast<float>(m_params.h), w = static_cast<float>(m_params.w), alpha = static_cast<float>(m_params.alpha);
    ImGui::SetNextItemWidth(150);
    if (ImGui::SliderFloat("h m", &h, 0.5f, 6.0f, "%.2f")) m_params.h = h;
    release = release || ImGui::IsItemDeactivatedAfterEdit();
    ImGui::SetNextItemWidth(150);
    if (ImGui::SliderFloat("w m", &w, 0.05f, 3.0f, "%.2f")) m_params.w = w;
    release = release || ImGui::IsItemDeactivatedAfterEdit();
    ImGui::SetNextItemWidth(150);
    if (ImGui::SliderFloat("alpha m", &alpha, 0.0f, 0.5f, alpha <= 0 ? "auto" : "%.3f")) m_params.alpha = alpha;
    release = release || ImGui::IsItemDeactivatedAfterEdit();
    release = ImGui::Checkbox("ground floor", &m_params.groundFloor) || release;
    ImGui::SameLine();
    release = ImGui::Checkbox("top floor", &m_params.topFloor) || release;
    ImGui::SameLine();
    if (ImGui::Button("Apply") || release) apply();
    if (!firstCloud(s.document())) {
        ImGui::TextWrapped("The scan of this wall is not open (open-scan PATH): no points to plot.");
        return;
    }
    const auto r = update();
    if (!r) {
        ImGui::TextUnformatted("computing the splitting functions…");
        m_studio.requestRedraw();
        return;
    }
    if (!r->error.empty()) {
        ImGui::TextWrapped("%s", r->error.c_str());
        return;
    }
    const SplitPlotData& d = r->plot;
    ImGui::Text("%zu wall points, %zu floor lines, %zu columns (%.0f ms)", r->wallPoints, d.floorLines.size(), d.columnLines.size(), r->ms);
    plotHorizontal(d);
    ImGui::TextDisabled("F(L_H): red = floor lines, grey rings = rejected minima; blue bar = confident floor");
    plotVertical(d);
    ImGui::TextDisabled("F(L_V) of floor %d: blue = zero intervals and their medians", d.confidentFloor);
    if (ImGui::CollapsingHeader("Replication per floor"))
        for (const std::string& line : d.replication) ImGui::TextWrapped("%s", line.c_str());
}

void registerSplitPlotPanel(StudioExtensions& ext) {
    ext.panels.push_back([](Studio& s) { return std::make_unique<SplitPlotPanel>(s); });
}

}  // namespace fenestra
