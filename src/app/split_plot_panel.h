#pragma once
// The "Split functions" panel (issue 5; Peethambaran & Wang 2017, Fig. 5 d/f): for the selected
// LiDAR façade (one with a WallFrame) it plots the horizontal splitting function F(L_H) over the
// wall's height with every local minimum marked — accepted ones (floor lines) filled red, the ones
// the 2 m rule rejected hollow grey — and the chosen floor lines, and the vertical binary function
// F(L_V) of the confident floor with its interior zero intervals shaded and their medians (the
// column lines) marked. Axes in metres of the wall frame (x along the wall from its left edge, y up
// from its bottom); hovering shows the value under the cursor.
//
// The functions are computed from the wall's points as facade-resplit computes them
// (wallPointsFromFrame on the visible, registered points of the first point-cloud layer, then
// splitFacade) on a worker thread, cached per (façade, parameters, layer id, state and transform
// version). h, w, alpha and the ground/top flags are inputs; "Apply" or releasing a slider runs the
// facade-resplit action through Studio::runAction: one undo step, undo restores the previous tree.

#include "algo/lidar/facade_split.h"
#include "algo/lidar/wall_mapping.h"
#include "app/view.h"
#include "model/actions/action_registry.h"
#include "model/facade.h"
#include "model/scan_layer.h"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fenestra {

/// One local minimum of F(L_H) as the floor rule judged it.
struct SplitPlotMinimum {
    double y = 0.0;      // metres up the wall
    double value = 0.0;  // F(L_H) there
    bool accepted = false;
    /// Why it was rejected: "edge" (closer than minFloorHeight to the bottom or top), "near" (closer
    /// than minFloorHeight to a deeper accepted minimum); empty when accepted.
    std::string rejected;
};

/// Everything the panel draws, read from a FacadeGrid (pure: no GL, no ImGui; unit-tested).
struct SplitPlotData {
    double width = 0.0, height = 0.0, step = 0.01;  // metres
    std::vector<double> horizontal;  // F(L_H) at y = i · step
    double horizontalMax = 0.0;
    std::vector<SplitPlotMinimum> minima;  // bottom to top
    std::vector<double> floorLines;        // chosen (after the gap-centre move), bottom to top
    int confidentFloor = -1;
    double floorBottom = 0.0, floorTop = 0.0;  // of the confident floor
    std::vector<std::uint8_t> vertical;        // F(L_V) of the confident floor at x = i · step
    std::vector<std::pair<double, double>> zeroIntervals;  // interior zero runs [begin, end], metres
    std::vector<double> columnLines;  // medians of the zero intervals (the confident floor's)
    /// Per floor (grid order: region by region, bottom to top): "region R, floor I [bottom, top] m,
    /// kind: why it was or was not replicated" (FloorRow::replication).
    std::vector<std::string> replication;
};

/// Reads the plot from a split: re-applies the floor rule of splitFacade (deepest minima first,
/// kept when at least params.minFloorHeight from both ends and from every kept one) to tell
/// accepted from rejected minima, and finds F(L_V)'s interior zero runs.
SplitPlotData splitPlotData(const lidar::FacadeGrid& grid, const lidar::SplitParams& params);

/// f at position x of a function sampled at x0 + i·step (nearest sample); NaN outside.
double sampleAt(const std::vector<double>& f, double x0, double step, double x);

/// The 2-D frame of a LiDAR façade for the points of `cloudOrigin`'s cloud, as facade-resplit
/// builds it. Throws InvalidArgumentError for a façade without a WallFrame.
lidar::WallFrame2D resplitFrame(const Facade& facade, const glm::dvec3& cloudOrigin);

/// What the panel computes for one façade and parameter set (on its worker thread).
struct SplitPlotResult {
    lidar::FacadeGrid grid;
    SplitPlotData plot;
    std::size_t wallPoints = 0;
    double ms = 0.0;  // wall points + split, wall-clock milliseconds
    std::string error;  // non-empty when the split failed (too few points …)
};
/// Computes the functions of `facade` from a layer's geometry and state: the points that are
/// neither hidden nor deleted, moved by `transform` (ScanLayer::transform). Never throws: an error
/// ends up in SplitPlotResult::error.
SplitPlotResult computeSplitPlot(const PointCloud& cloud, const std::vector<std::uint8_t>& pointStates, const glm::dmat4& transform,
                                 const Facade& facade, const lidar::SplitParams& params);

/// The facade-resplit arguments of the panel's Apply (h, w, alpha, ground, top; the façade index).
ActionArgs resplitArgs(int facadeIndex, const lidar::SplitParams& params);

/// The façade the panel shows: the one holding the first selected shape if it is a LiDAR façade,
/// else the first LiDAR façade; -1 when there is none.
int splitPlotFacade(const Session& session);

/// The panel. Public so tests can drive it like a user: set parameters, wait for the plot, apply.
class SplitPlotPanel : public Panel {
public:
    explicit SplitPlotPanel(Studio& studio);
    ~SplitPlotPanel() override;
    std::string title() const override { return "Split functions"; }
    void draw() override;

    lidar::SplitParams& params() { return m_params; }
    /// Starts (or reuses from the cache) the computation for the current façade and parameters;
    /// returns the result if it is ready.
    std::shared_ptr<const SplitPlotResult> update();
    /// update(), then blocks until the result for the current key is there (tests). Null without a
    /// LiDAR façade or cloud.
    std::shared_ptr<const SplitPlotResult> waitForResult();
    /// Runs facade-resplit for the shown façade with params() (one undo step). Returns success.
    bool apply();
    /// How many computations ran (cache hits do not count).
    int computations() const { return m_computations; }

private:
    struct Job;
    std::string currentKey(int& facade, const ScanLayer*& layer) const;
    void plotHorizontal(const SplitPlotData& d);
    void plotVertical(const SplitPlotData& d);

    Studio& m_studio;
    lidar::SplitParams m_params;
    std::shared_ptr<Job> m_job;  // the running or last computation
    std::vector<std::pair<std::string, std::shared_ptr<const SplitPlotResult>>> m_cache;  // newest last, a few entries
    int m_computations = 0;
};

/// Registers the panel (app_views.cpp: one line).
void registerSplitPlotPanel(StudioExtensions& ext);

}  // namespace fenestra
