#pragma once
// The City view and panel (issue 13): every Building and BuildingPart of the open tile
// (app/city_tile.h) drawn flat shaded with its edges, the picked one highlighted; a left click
// picks through Embree (render/embree_picking.h: one triangle geometry per object, owner = its index
// + 1) and runs city-select with its id; the City tab of the right column shows the tile, the list
// of objects, the picked one's id, type, attributes and surface counts and the button that starts
// the LiDAR workflow on it (city-lidar, Ctrl+L).
//
// Controls (when ImGui does not want the mouse): left click picks (a miss clears), left drag
// orbits, right/middle drag pans, wheel zooms, F fits the tile. Coordinates: world metres, z up,
// relative to the first object's origin for drawing and picking (render::ScanRenderer's rule).

#include "app/view.h"
#include "render/embree_picking.h"
#include "render/scan_camera.h"
#include "render/scan_renderer.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace fenestra {

class CityView : public View {
public:
    explicit CityView(Studio& studio);
    ~CityView() override;
    std::string name() const override { return "City"; }
    void input(const ViewInput& in, const render::ViewRect& rect) override;
    void render(const render::ViewRect& rect, int framebufferHeight) override;
    void toolbar() override;

    /// The City tab's content.
    void panel();

    // For tests and scripts.
    render::ScanCamera& camera() { return m_camera; }
    /// The id of the object under window pixel (x, y) of the last rendered view, if any (none
    /// outside the view's rectangle).
    std::optional<std::string> pickAtWindow(double x, double y);
    /// The rectangle the view was last rendered into (window pixels).
    const render::ViewRect& viewRect() const { return m_rect; }
    /// Where world point `world` (metres) appears: window pixels of the last rendered view, or
    /// nothing when it is behind the camera or outside the depth range.
    std::optional<glm::dvec2> windowPixel(const glm::dvec3& world) const;
    /// Frames the whole tile in the last rendered rectangle: from the current direction, or
    /// straight down (`top`, the Top button).
    void frame(bool top);

private:
    void sync();

    Studio& m_studio;
    std::unique_ptr<render::ScanRenderer> m_renderer;
    std::unique_ptr<render::PickingScene> m_picking;
    ScanLayers m_layers;  // the tile's objects as mesh layers (id = index + 1), drawn by ScanRenderer
    render::ScanCamera m_camera;
    render::ScanDrawSettings m_settings;
    render::ViewRect m_rect;
    glm::dvec3 m_origin{0.0};
    std::uint64_t m_tileVersion = 0;
    bool m_framed = false;
    double m_pressX = 0, m_pressY = 0;
};

/// Registers the City view, its panel and the opener of city model files (.gml .xml .json .jsonl:
/// File › Open, drop and `fenestra FILE` open them as a tile). Unlike the scan viewer, whose opener
/// reads a city model as one merged mesh (open-mesh still does that): the opener goes first.
void registerCityView(StudioExtensions& ext);

}  // namespace fenestra
