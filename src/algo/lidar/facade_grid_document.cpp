#include "algo/lidar/facade_grid_document.h"

#include "model/commands/add_facade.h"
#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace fenestra::lidar {
namespace {

// Keeps lines strictly inside (lo, hi) and at least `gap` from each other and the ends.
std::vector<double> cleanLines(std::vector<double> lines, double lo, double hi, double gap) {
    std::sort(lines.begin(), lines.end());
    std::vector<double> out;
    double prev = lo;
    for (double l : lines)
        if (l - prev >= gap && hi - l >= gap) {
            out.push_back(l);
            prev = l;
        }
    return out;
}

std::string num(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

}  // namespace

ImageRgb8 rasterizeWall(const std::vector<glm::dvec2>& points, const std::vector<double>& depths, double width, double height,
                        double m) {
    if (!(width > 0) || !(height > 0) || !(m > 0)) throw InvalidArgumentError("wall raster: size and metres per pixel must be positive");
    const int W = std::max(1, static_cast<int>(std::ceil(width / m))), H = std::max(1, static_cast<int>(std::ceil(height / m)));
    std::vector<int> count(static_cast<std::size_t>(W) * H, 0);
    std::vector<double> depth(count.size(), 0.0);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const int px = static_cast<int>(points[i].x / m), py = static_cast<int>((H * m - points[i].y) / m);
        if (px < 0 || py < 0 || px >= W || py >= H) continue;
        const std::size_t k = static_cast<std::size_t>(py) * W + px;
        ++count[k];
        if (!depths.empty()) depth[k] += depths[i];
    }
    ImageRgb8 img(W, H);
    // Points sparser than the pixels would leave a dark speckle: each filled pixel is splatted over
    // the neighbourhood a point stands for (half the point spacing), so walls read as surfaces and
    // openings and shadows as the holes they are.
    const int r = std::max(0, static_cast<int>(std::lround(0.5 * estimateSpacing(points) / m)));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t k = static_cast<std::size_t>(y) * W + x;
            if (count[k] == 0) continue;
            const double dm = depth[k] / count[k];
            const auto red = static_cast<std::uint8_t>(std::min(255, 96 + 40 * count[k]));
            const auto green = static_cast<std::uint8_t>(std::clamp(128.0 + 255.0 * dm, 0.0, 255.0));
            for (int yy = std::max(0, y - r); yy <= std::min(H - 1, y + r); ++yy)
                for (int xx = std::max(0, x - r); xx <= std::min(W - 1, x + r); ++xx) {
                    std::uint8_t* px = &img.data[3 * (static_cast<std::size_t>(yy) * W + xx)];
                    px[0] = std::max(px[0], red);
                    px[1] = green;
                    px[2] = 255;
                }
        }
    return img;
}

TreeLayout layoutOf(const FacadeGrid& grid, int imageWidth, int imageHeight, double m) {
    TreeLayout t;
    // Pixel rows of the floor lines (y down), then the bands top to bottom.
    std::vector<double> rows;
    for (double y : grid.floorLines) rows.push_back((grid.height - y) / m);
    t.rows = cleanLines(rows, 0.0, imageHeight, 1.0);
    std::vector<double> bandEdges{0.0};
    bandEdges.insert(bandEdges.end(), t.rows.begin(), t.rows.end());
    bandEdges.push_back(imageHeight);
    for (std::size_t b = 0; b + 1 < bandEdges.size(); ++b) {
        // The floor whose middle lies in this band.
        const double yMid = grid.height - 0.5 * (bandEdges[b] + bandEdges[b + 1]) * m;
        const FloorRow* floor = nullptr;
        for (const FloorRow& f : grid.floors)
            if (yMid >= f.bottom && yMid <= f.top) floor = &f;
        std::vector<double> cols;
        if (floor)
            for (double x : floor->columnLines) cols.push_back(x / m);
        t.columns.push_back(cleanLines(cols, 0.0, imageWidth, 1.0));
    }
    return t;
}

SplitLayout wallLayout(const FacadeGrid& grid, int imageWidth, int imageHeight, double m) {
    if (grid.regions.size() > 1) {
        // regions → floors → tiles: the root split vertically at the region cuts, each region
        // horizontally at its floors (and at its top when the outline is lower than the raster:
        // the band above is outside the wall, kind "outside"), each floor vertically at its columns.
        std::vector<double> cuts;
        for (std::size_t r = 1; r < grid.regions.size(); ++r) cuts.push_back(grid.regions[r].x0 / m);
        SplitLayout root;
        root.direction = SplitDirection::Vertical;
        root.positions = cleanLines(cuts, 0.0, imageWidth, 1.0);
        std::vector<double> xe{0.0};
        xe.insert(xe.end(), root.positions.begin(), root.positions.end());
        xe.push_back(imageWidth);
        for (std::size_t c = 0; c + 1 < xe.size(); ++c) {
            const double xMid = 0.5 * (xe[c] + xe[c + 1]) * m;
            const FacadeRegion* reg = nullptr;
            for (const FacadeRegion& r : grid.regions)
                if (xMid >= r.x0 && xMid <= r.x1) reg = &r;
            SplitLayout region;
            region.direction = SplitDirection::Horizontal;
            region.extra["region"] = num(static_cast<double>(reg ? reg - grid.regions.data() : -1));
            if (!reg) {
                root.children.push_back(std::move(region));
                continue;
            }
            std::vector<double> rows;
            for (double y : reg->floorLines) rows.push_back((grid.height - y) / m);
            if (reg->top < grid.height - m) rows.push_back((grid.height - reg->top) / m);
            region.positions = cleanLines(rows, 0.0, imageHeight, 1.0);
            std::vector<double> be{0.0};
            be.insert(be.end(), region.positions.begin(), region.positions.end());
            be.push_back(imageHeight);
            for (std::size_t b = 0; b + 1 < be.size(); ++b) {
                const double yMid = grid.height - 0.5 * (be[b] + be[b + 1]) * m;
                SplitLayout band;
                band.direction = SplitDirection::Vertical;
                const FloorRow* fl = nullptr;
                for (int i = reg->firstFloor; i < reg->firstFloor + reg->floorCount; ++i)
                    if (yMid >= grid.floors[static_cast<std::size_t>(i)].bottom && yMid <= grid.floors[static_cast<std::size_t>(i)].top) fl = &grid.floors[static_cast<std::size_t>(i)];
                if (fl) {
                    std::vector<double> cols;
                    for (double x : fl->columnLines) cols.push_back(x / m);
                    band.positions = cleanLines(cols, xe[c], xe[c + 1], 1.0);
                    band.extra["kind"] = toString(fl->kind);
                    band.extra["confidence"] = num(fl->confidence);
                    band.extra["replicated"] = fl->replicated ? "true" : "false";
                } else {
                    band.extra["kind"] = "outside";
                }
                region.children.push_back(std::move(band));
            }
            if (region.positions.empty()) {
                SplitLayout only = region.children.front();
                only.extra["region"] = region.extra["region"];
                region = std::move(only);
            }
            root.children.push_back(std::move(region));
        }
        return root;
    }
    const TreeLayout t = layoutOf(grid, imageWidth, imageHeight, m);
    SplitLayout top;
    std::vector<double> bandEdges{0.0};
    bandEdges.insert(bandEdges.end(), t.rows.begin(), t.rows.end());
    bandEdges.push_back(imageHeight);
    for (std::size_t b = 0; b + 1 < bandEdges.size(); ++b) {
        SplitLayout band;
        band.direction = SplitDirection::Vertical;
        band.positions = t.columns[b];
        const double yMid = grid.height - 0.5 * (bandEdges[b] + bandEdges[b + 1]) * m;
        for (const FloorRow& fl : grid.floors)
            if (yMid >= fl.bottom && yMid <= fl.top) {
                band.extra["kind"] = toString(fl.kind);
                band.extra["confidence"] = num(fl.confidence);
                band.extra["replicated"] = fl.replicated ? "true" : "false";
                break;
            }
        top.children.push_back(std::move(band));
    }
    if (t.rows.empty()) {
        // One floor: the root itself is split into tiles.
        SplitLayout only = top.children.front();
        only.extra.clear();
        return only;
    }
    top.direction = SplitDirection::Horizontal;
    top.positions = t.rows;
    return top;
}

NodeId addWallFacade(UndoStack& stack, const std::string& name, const std::string& imagePath, int imageWidth, int imageHeight, double m,
                     const WallFrame2D& frame, const glm::dvec3& worldOrigin, const FacadeGrid& grid) {
    Transaction tx(stack, "LiDAR façade " + name);
    const NodeId root = appendWallFacade(tx, name, imagePath, imageWidth, imageHeight, m, frame, worldOrigin, grid);
    tx.commit();
    return root;
}

std::vector<double> wallDepths(const MappedWall& wall, const PointCloud& cloud) {
    std::vector<double> d;
    d.reserve(wall.pointIndices.size());
    for (std::uint32_t i : wall.pointIndices) d.push_back(wall.frame.depthOf(glm::dvec3(cloud.positions[i])));
    return d;
}

std::vector<NodeId> addWallFacades(UndoStack& stack, const PipelineResult& result, const PointCloud& cloud, const std::string& projectPath,
                                   const std::string& namePrefix, double m) {
    namespace fs = std::filesystem;
    const fs::path proj = fs::absolute(fs::path(projectPath)).lexically_normal();
    struct Raster {
        std::string path;
        int w, h;
    };
    std::vector<Raster> rasters;
    for (std::size_t i = 0; i < result.walls.size(); ++i) {
        const WallResult& wr = result.walls[i];
        const ImageRgb8 img = rasterizeWall(wr.wall.points, wallDepths(wr.wall, cloud), wr.wall.frame.width, wr.wall.frame.height, m);
        const fs::path png = proj.parent_path() / (proj.stem().string() + "_wall_" + std::to_string(i) + ".png");
        saveImage(png.string(), img);
        rasters.push_back({png.string(), img.width, img.height});
    }
    Transaction tx(stack, "LiDAR façade split (" + std::to_string(result.walls.size()) + " wall(s))");
    std::vector<NodeId> roots;
    for (std::size_t i = 0; i < result.walls.size(); ++i)
        roots.push_back(appendWallFacade(tx, namePrefix + " " + std::to_string(i), rasters[i].path, rasters[i].w, rasters[i].h, m,
                                         result.walls[i].wall.frame, cloud.origin, result.walls[i].grid));
    tx.commit();
    return roots;
}

NodeId appendWallFacade(Transaction& tx, const std::string& name, const std::string& imagePath, int imageWidth, int imageHeight, double m,
                        const WallFrame2D& frame, const glm::dvec3& worldOrigin, const FacadeGrid& grid) {
    if (imageWidth <= 0 || imageHeight <= 0) throw InvalidArgumentError("LiDAR façade " + name + ": the raster is empty");
    Facade f;
    f.name = name;
    f.imagePath = imagePath;
    f.imageWidth = imageWidth;
    f.imageHeight = imageHeight;
    f.metresPerUnit = m;
    WallFrame wf;
    wf.origin = worldOrigin + frame.origin;
    wf.u = frame.u;
    wf.v = frame.v;
    wf.normal = frame.normal;
    wf.heightMetres = imageHeight * m;  // the raster's top edge (≥ the wall's height by < 1 pixel)
    f.wallFrame = wf;
    // The raster's pixel rows count down from heightMetres; keep FG's lines in the same frame.
    FacadeGrid g = grid;
    g.height = wf.heightMetres;

    auto add = std::make_unique<AddFacade>(f);
    AddFacade* addRaw = add.get();
    tx.add(std::move(add));
    const NodeId root = addRaw->root();
    tx.add(std::make_unique<ReplaceChildren>(root, wallLayout(g, imageWidth, imageHeight, m), "Split LiDAR wall " + name));
    return root;
}

}  // namespace fenestra::lidar
