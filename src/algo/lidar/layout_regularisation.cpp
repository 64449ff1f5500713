#include "algo/lidar/layout_regularisation.h"

#include "model/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace fenestra::lidar {

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One axis of Eq. 8: lines z_k (k over the grid indices that hold placements, ascending) fitted to
// the box centres, with z_{k+1} − 2 z_k + z_{k−1} = (s_{k+1} − s_{k−1}) / 2 for every three
// consecutive grid indices (the equal-gap constraint rearranged; s = box size along the axis).
struct Axis {
    std::vector<int> index;               // grid indices, ascending
    std::vector<std::vector<double>> c;   // centres per index
    std::vector<double> size;             // median box size per index
};

struct AxisSolution {
    std::vector<double> lines;
    bool constrained = false;
};

AxisSolution solveAxis(const Axis& a, const RegularisationParams& p) {
    const int n = static_cast<int>(a.index.size());
    AxisSolution s;
    s.lines.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        double m = 0.0;
        for (double v : a.c[static_cast<std::size_t>(k)]) m += v;
        s.lines[static_cast<std::size_t>(k)] = m / static_cast<double>(a.c[static_cast<std::size_t>(k)].size());
    }
    std::vector<int> triples;  // k such that index[k-1], index[k], index[k+1] are consecutive
    for (int k = 1; k + 1 < n; ++k)
        if (a.index[static_cast<std::size_t>(k)] - a.index[static_cast<std::size_t>(k - 1)] == 1 &&
            a.index[static_cast<std::size_t>(k + 1)] - a.index[static_cast<std::size_t>(k)] == 1)
            triples.push_back(k);
    if (!p.equalSpacing || triples.empty()) return s;
    if (p.maxGapSpread > 0.0) {
        // The gaps of the unconstrained lines along each chain of consecutive indices.
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k + 1 < n; ++k) {
            if (a.index[static_cast<std::size_t>(k + 1)] - a.index[static_cast<std::size_t>(k)] != 1) continue;
            const double g = (s.lines[static_cast<std::size_t>(k + 1)] - 0.5 * a.size[static_cast<std::size_t>(k + 1)]) -
                             (s.lines[static_cast<std::size_t>(k)] + 0.5 * a.size[static_cast<std::size_t>(k)]);
            lo = std::min(lo, g);
            hi = std::max(hi, g);
        }
        if (hi - lo > p.maxGapSpread) return s;  // really unequal gaps: keep only the alignment
    }
    // Equality-constrained least squares by its KKT system:
    //   [2W  Cᵀ] [z]   [2W m]
    //   [C   0 ] [λ] = [d   ]   with W = diag(count per line), m the unconstrained means.
    const int q = static_cast<int>(triples.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + q);
    for (int k = 0; k < n; ++k) {
        const double w = static_cast<double>(a.c[static_cast<std::size_t>(k)].size());
        K(k, k) = 2.0 * w;
        rhs(k) = 2.0 * w * s.lines[static_cast<std::size_t>(k)];
    }
    for (int r = 0; r < q; ++r) {
        const int k = triples[static_cast<std::size_t>(r)];
        K(n + r, k - 1) = K(k - 1, n + r) = 1.0;
        K(n + r, k) = K(k, n + r) = -2.0;
        K(n + r, k + 1) = K(k + 1, n + r) = 1.0;
        rhs(n + r) = 0.5 * (a.size[static_cast<std::size_t>(k + 1)] - a.size[static_cast<std::size_t>(k - 1)]);
    }
    const Eigen::VectorXd z = K.fullPivLu().solve(rhs);
    if (!z.allFinite()) return s;
    for (int k = 0; k < n; ++k) s.lines[static_cast<std::size_t>(k)] = z(k);
    s.constrained = true;
    return s;
}

}  // namespace

RegularisationResult regulariseLayout(const FacadeGrid& grid, const std::vector<CodedPlanarMesh>& templates,
                                      const std::vector<TemplatePlacement>& placements, const RegularisationParams& params) {
    RegularisationResult r;
    r.placements = placements;
    std::map<int, std::vector<std::size_t>> byColumn, byRow;
    for (std::size_t i = 0; i < placements.size(); ++i) {
        const TemplatePlacement& tp = placements[i];
        if (tp.templateIndex < 0 || static_cast<std::size_t>(tp.templateIndex) >= templates.size())
            throw InvalidArgumentError("layout regularisation: placement " + std::to_string(i) + " refers to template " +
                                       std::to_string(tp.templateIndex) + " of " + std::to_string(templates.size()));
        if (tp.floor < 0 || static_cast<std::size_t>(tp.floor) >= grid.floors.size())
            throw InvalidArgumentError("layout regularisation: placement " + std::to_string(i) + " refers to floor " + std::to_string(tp.floor) +
                                       " of " + std::to_string(grid.floors.size()));
        if (grid.floors[static_cast<std::size_t>(tp.floor)].kind != FloorKind::Regular) continue;
        // A column is a tile index within its region (issue 11): region r's column c is key r·1000 + c,
        // so columns of different gables are never pulled onto one line.
        byColumn[grid.floors[static_cast<std::size_t>(tp.floor)].region * 1000 + tp.column].push_back(i);
        // Elements standing on the wall's bottom edge (doors to the ground; facade_split extends a door's
        // box to it) get a row line of their own (issue 11): one line for a shop front's doors and its shop
        // windows on a sill moved each 0.2-0.3 m. Key 100000 + floor: never consecutive with a window row.
        const auto hb = templates[static_cast<std::size_t>(tp.templateIndex)].holeBounds();
        const bool standing = tp.y + hb.y0 <= 0.15;
        byRow[(standing ? 100000 : 0) + tp.floor].push_back(i);
    }
    if (byColumn.empty()) return r;

    auto hole = [&](std::size_t i) { return templates[static_cast<std::size_t>(placements[i].templateIndex)].holeBounds(); };
    Axis ax, ay;
    for (const auto& [col, ids] : byColumn) {
        ax.index.push_back(col);
        std::vector<double> cs, ws;
        for (std::size_t i : ids) {
            const auto b = hole(i);
            cs.push_back(placements[i].x + 0.5 * (b.x0 + b.x1));
            ws.push_back(b.width());
        }
        ax.c.push_back(cs);
        ax.size.push_back(median(ws));
    }
    for (const auto& [row, ids] : byRow) {
        ay.index.push_back(row);
        std::vector<double> cs, hs;
        for (std::size_t i : ids) {
            const auto b = hole(i);
            cs.push_back(placements[i].y + 0.5 * (b.y0 + b.y1));
            hs.push_back(b.height());
        }
        ay.c.push_back(cs);
        ay.size.push_back(median(hs));
    }
    AxisSolution sx = solveAxis(ax, params), sy = solveAxis(ay, params);
    // Bounds of Eq. 8: a box stays on the façade, and inside its floor band.
    for (std::size_t k = 0; k < sx.lines.size(); ++k) {
        const double h = 0.5 * ax.size[k];
        if (grid.width > 2.0 * h) sx.lines[k] = std::clamp(sx.lines[k], h, grid.width - h);
    }
    for (std::size_t k = 0; k < sy.lines.size(); ++k) {
        const FloorRow& f = grid.floors[static_cast<std::size_t>(ay.index[k] % 100000)];
        const double h = 0.5 * ay.size[k];
        if (f.top - f.bottom > 2.0 * h) sy.lines[k] = std::clamp(sy.lines[k], f.bottom + h, f.top - h);
    }
    r.columns = ax.index;
    r.columnLines = sx.lines;
    for (int key : ay.index) r.rows.push_back(key % 100000);
    r.rowLines = sy.lines;
    r.columnSpacingEqual = sx.constrained;
    r.rowSpacingEqual = sy.constrained;
    for (std::size_t k = 0; k < ax.index.size(); ++k)
        for (std::size_t i : byColumn[ax.index[k]]) {
            const auto b = hole(i);
            const double nx = sx.lines[k] - 0.5 * (b.x0 + b.x1);
            r.maxShift = std::max(r.maxShift, std::abs(nx - r.placements[i].x));
            r.placements[i].x = nx;
        }
    for (std::size_t k = 0; k < ay.index.size(); ++k)
        for (std::size_t i : byRow[ay.index[k]]) {
            const auto b = hole(i);
            const double ny = sy.lines[k] - 0.5 * (b.y0 + b.y1);
            r.maxShift = std::max(r.maxShift, std::abs(ny - r.placements[i].y));
            r.placements[i].y = ny;
        }
    return r;
}

}  // namespace fenestra::lidar
