#pragma once
// The small procedural façade the render and studio tests draw: 480×360 pixels, 3 floors × 4
// windows of 60×70 at known rows. Each suite picks its own noise (the render baselines were made
// with the generator's default).

#include "algo/photo/facade_generator.h"

namespace fenestra::test {

inline FacadeParams smallFacadeParams() {
    FacadeParams p;
    p.width = 480;
    p.height = 360;
    p.floors = 3;
    p.columns = 4;
    p.marginTop = 30;
    p.marginBottom = 40;
    p.marginLeft = 30;
    p.marginRight = 30;
    p.windowWidth = 60;
    p.windowHeight = 70;
    return p;
}

}  // namespace fenestra::test
