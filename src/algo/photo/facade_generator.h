#pragma once
// Procedural façade photos with known ground truth, for tests, benchmarks and the bundled sample
// (assets/facade_sample.png). A wall with a regular grid of framed windows (floors × columns),
// plus optional sensor noise, a linear illumination gradient and a diagonal cast shadow.
//
// Deterministic: the same parameters (incl. seed) give the same image bit for bit on every
// platform — the generator uses integer arithmetic and its own PRNG (splitmix64), no
// std::*_distribution and no floating-point rounding.
//
// Coordinates are image pixels, origin top-left, y down, rectangles half-open.

#include "io/image_io.h"  // ImageRgb8, and saveImage for the callers that write a generated façade
#include "model/geometry.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fenestra {

struct Rgb8 {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

struct FacadeParams {
    int width = 1024;
    int height = 768;
    int floors = 4;    ///< rows of windows
    int columns = 6;   ///< windows per floor
    int marginTop = 60, marginBottom = 80, marginLeft = 50, marginRight = 50;  ///< around the window grid
    int windowWidth = 80;   ///< outer size of a window (frame included), centred in its bay
    int windowHeight = 100;
    int frameWidth = 6;     ///< 0 = no frame
    Rgb8 wall{196, 170, 140};
    Rgb8 frame{235, 235, 230};
    Rgb8 glass{60, 75, 95};       ///< at the top of the pane; the pane darkens by glassGradient downwards
    int glassGradient = 30;       ///< grey levels from top to bottom of a pane
    double noiseSigma = 6.0;      ///< per channel, grey levels (approximately Gaussian: sum of 4 uniforms)
    int noiseGrain = 1;           ///< noise is drawn per grain×grain pixel cell (2 keeps PNGs small)
    double illumination = 0.3;    ///< brightness varies linearly by this fraction, top-left dark -> bottom-right bright
    bool shadow = false;          ///< a diagonal cast shadow over the left part (darkens by 35 %)
    std::uint64_t seed = 1;
};

struct GeneratedFacade {
    ImageRgb8 image;
    std::vector<PixelRect> windows;   ///< outer window rectangles, row-major (floor by floor)
    std::vector<int> rowEdges;        ///< sorted: first row of each window floor and the first row below it
    std::vector<int> columnEdges;     ///< sorted: first column of each window column and the first column after it
};

/// Throws InvalidArgumentError if the size is not positive, floors/columns < 1, the windows do
/// not fit their bays (or do not fit inside the margins), sigma/illumination are negative or not
/// finite, or a frame is wider than half a window.
GeneratedFacade generateFacade(const FacadeParams& params);

/// Writes `image` as a PNG at maximum zlib compression (filtered strategy), atomically. The bundled
/// sample is written this way: saveImage's default level leaves it ~2× larger. Throws IoError.
void saveFacadePng(const std::string& path, const ImageRgb8& image);

/// JSON text {"params":{...},"windows":[[x,y,w,h],...],"rowEdges":[...],"columnEdges":[...]}.
std::string facadeTruthJson(const FacadeParams& params, const GeneratedFacade& facade);

/// Reads the "params" object of facadeTruthJson (missing keys keep their defaults).
/// Throws ParseError naming `sourceName` if the text is not such JSON.
FacadeParams facadeParamsFromJson(const std::string& text, const std::string& sourceName);

}  // namespace fenestra
