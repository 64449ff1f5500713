#pragma once
// Small value types shared by every layer.
//
// 2-D façade coordinates ("façade units"): for a photo these are image pixels, origin at the
// top-left corner, x to the right, y DOWN. For a LiDAR wall they are pixels of the wall's raster,
// which its FacadeFrame maps to metres (see facade.h). Rectangles are half-open: [x, x+w) × [y, y+h).

#include <algorithm>
#include <cmath>

namespace fenestra {

struct Vec2 {
    double x = 0.0;
    double y = 0.0;
    friend bool operator==(const Vec2&, const Vec2&) = default;
};

/// Split direction of a guillotine cut. Horizontal lines cut along x and stack children top to
/// bottom (the line is a row, y = const); vertical lines stack children left to right (x = const).
enum class SplitDirection { Horizontal, Vertical };

inline const char* toString(SplitDirection d) { return d == SplitDirection::Horizontal ? "h" : "v"; }

struct Rect {
    double x = 0.0;
    double y = 0.0;
    double w = 0.0;
    double h = 0.0;

    double right() const { return x + w; }
    double bottom() const { return y + h; }
    bool empty() const { return !(w > 0.0) || !(h > 0.0); }
    bool contains(Vec2 p) const { return p.x >= x && p.x < x + w && p.y >= y && p.y < y + h; }
    /// Start coordinate and extent along the axis a split in direction `d` cuts.
    double start(SplitDirection d) const { return d == SplitDirection::Horizontal ? y : x; }
    double extent(SplitDirection d) const { return d == SplitDirection::Horizontal ? h : w; }
    bool intersects(const Rect& o) const {
        return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
    }
    friend bool operator==(const Rect&, const Rect&) = default;
};

/// Integer pixel rectangle, used where algorithms address image pixels.
struct PixelRect {
    int x = 0;
    int y = 0;
    int w = 0;
    int h = 0;
    friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

struct Color {
    float r = 1.0f;
    float g = 1.0f;
    float b = 1.0f;
    float a = 1.0f;
    friend bool operator==(const Color&, const Color&) = default;
};

}  // namespace fenestra
