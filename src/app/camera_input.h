#pragma once
// The 3-D views' shared mouse navigation of a render::ScanCamera (scan view, City view): right or
// middle drag pans, the wheel zooms while the cursor is over the view. Left-button handling (orbit,
// pick, select) stays with each view.

#include "app/view.h"
#include "render/scan_camera.h"

#include <cmath>

namespace fenestra {

/// Applies this frame's pan and zoom to `camera`; `viewHeight` in pixels. Returns whether it moved.
inline bool panAndZoom(render::ScanCamera& camera, const ViewInput& in, int viewHeight) {
    bool moved = false;
    if ((in.down[1] || in.down[2]) && (in.dx != 0 || in.dy != 0)) {
        camera.pan(in.dx, in.dy, viewHeight);
        moved = true;
    }
    if (in.wheel != 0 && in.hovered) {
        camera.zoom(std::pow(0.85, in.wheel));
        moved = true;
    }
    return moved;
}

}  // namespace fenestra
