#pragma once
// The façade-grid split (the auto-split's default mode, docs/autosplit.md): finds window rows and
// window columns of a rectified façade photo from 1-D edge profiles instead of clustering raw
// colour rows.
//
// For horizontal lines (dir h) every pixel row u of a region gets a "band" value: the mean
// absolute grey gradient ALONG the row of the image blurred ACROSS the rows (high where the row
// crosses window sides and mullions, low in the wall bands between window rows), plus a weighted
// darkness term (windows are mostly darker than walls), minus a slow trend. A Potts dynamic
// programme fits a piecewise-constant profile with k levels (k chosen by a BIC-like penalty unless
// forced); the level changes are the split lines. Each line is snapped to the strongest edge ACROSS
// the rows (of the image blurred along them) within a few pixels. A periodicity prior (the
// profile's autocorrelation gives the pitch of floors / window columns) adds lattice lines where an
// edge supports them; a mirror-symmetry prior (dir v) adds the mirror images of lines that have
// edge support. Vertical lines are the same with rows and columns exchanged.
//
// 2-D consistency (rows): the row profiles are read inside the window columns (a two-level fit of
// the column profile, each band widened a little) and get a term for how much the window columns
// differ in grey from the piers beside them, which is high in window rows and low in wall, shop
// and sky bands. The row profile is clipped at a few robust SDs so a shop band or a cornice does
// not take a level of its own. Columns: a candidate also takes the edge-supported lines of the
// next finer level fit (window columns of two kinds). Rows: the first line must open a window band
// and the last close one, and between two lines of the same kind the missing one of the other kind
// is added where an edge supports it. Columns, optional (off by default): the window rows are split
// again (a meta-image of the floors, without the priors) and each column line moves to the median
// of the floors' lines near it.
//
// Several regions form one meta-image: the levels are fitted on the rows of all regions together
// (same kind of row = same label everywhere), each region is its own Potts chain, and the pitch is
// estimated from all regions' profiles together.
//
// The result is a ranked list of candidate splits (each k tried, with and without the lattice
// prior), best first, each with a score (lower = better) and a short description.
//
// Every default below was chosen on CMP photos 1-60 only (bench/bench_autosplit_cmp --tune).

#include "model/image.h"
#include "model/geometry.h"

#include <span>
#include <string>
#include <vector>

namespace fenestra {

struct GridSplitParams {
    int k = 0;                   ///< number of profile levels; 0 = chosen by the BIC-like penalty
    int maxK = 3;                ///< largest k tried when choosing
    double lambda = 1.0;         ///< Potts weight per label change, in profile variances × (chain length / 100)
    double kPenalty = 30.0;      ///< BIC-like weight per extra level (× log n; the profile is smooth, so far above 1)
    double smoothFraction = 0.004;  ///< box radius of the band profile, fraction of the chain length
    double bandBlur = 0.01;         ///< blur across the units before the band gradient, fraction of the chain length
    double edgeBlur = 0.01;         ///< blur along the units before the edge profile, fraction of the unit length
    double snapFraction = 0.012;    ///< search radius when snapping a line to the strongest edge
    double outerFraction = 0.0;     ///< snap to the outermost edge reaching this fraction of the strongest (0 = strongest)
    double minSegment = 0.02;       ///< segments shorter than this fraction of the chain merge into a neighbour
    double minEdge = 0.35;          ///< drop lines whose edge is below this × the median edge of the lines (0 = keep all)
    double nearFraction = 0.0;      ///< snap to the nearest edge peak reaching this fraction of the strongest (0 = strongest)
    double borderFraction = 0.02;   ///< lines closer than this to a region end are dropped
    bool lattice = true;            ///< periodicity prior
    double minPeriodicity = 0.2;    ///< autocorrelation of the band profile at the pitch needed to use the lattice
    double latticeTolerance = 0.08; ///< a line is on the lattice within this fraction of the pitch
    bool latticeDrop = false;       ///< drop lines off the lattice
    bool latticeAdd = true;         ///< add lattice lines with edge support
    double addThreshold = 1.0;      ///< edge support needed to add a line, × median edge at the kept lines
    double detrend = 0.2;           ///< subtract a box trend of this radius (fraction of the chain) from the profiles; 0 = off
    double darkWeight = 0.2;        ///< weight of the darkness profile (minus mean grey) added to the band profile
    bool crossMask = true;          ///< read the profiles only inside the window bands of the other direction
    double minMask = 0.2;           ///< ... when those bands cover between this and 1 - this of the region
    double maskDilation = 0.01;     ///< ... each band widened by this fraction of the other extent on both sides
    double clip = 1.25;             ///< profile clipped at ± this many robust SDs (median, MAD) before the level fit; 0 = off
    double contrastWeight = 0.4;    ///< rows only: weight of |grey in the window columns − grey of the piers| (needs crossMask)
    double finerLines = 0.0;        ///< take the next finer fit's lines with an edge of this × the median line edge (0 = off; auto k only)
    bool endKinds = true;           ///< drop a first line that closes a band and a last line that opens one (at least 3 lines)
    double pairFill = 0.5;          ///< between two lines of the same kind add the strongest edge ≥ this × the median line edge (0 = off)
    double minSymmetry = 0.5;       ///< mirror prior: correlation of the reflected profile needed
    double mirrorThreshold = 1.0;   ///< mirror prior: edge support to add a mirrored line, × median edge at the lines
    // Vertical lines (window columns) use their own weights: the columns' darkness is a much
    // stronger cue than the rows' (tuned on CMP 1-60, docs/autosplit.md).
    double darkWeightV = 1.5;
    double detrendV = 0.1;
    int maxKV = 4;
    bool latticeV = true;
    bool crossMaskV = false;
    double clipV = 0.0;
    double finerLinesV = 0.7;
    bool endKindsV = false;
    double pairFillV = 0.0;
    /// Columns: move each line to the median of the floors' own lines within this fraction of the
    /// width (0 = off). Research: 0.02 gains on CMP 1-60 and not on 61-120, at +2 ms (docs/autosplit.md).
    double floorRefineV = 0.0;
    bool mirror = true;             ///< mirror-symmetry prior (vertical lines only)
    int alternatives = 4;        ///< how many candidates to return at most (>= 1)
    int experiment = 0;          ///< research switch for the CMP evaluation (0 = the shipped method)
};

struct GridCandidate {
    std::vector<std::vector<int>> splits;         ///< per region: image coordinates, increasing
    std::vector<std::vector<int>> segmentLabels;  ///< per region: splits.size()+1 labels
    int k = 0;
    double score = 0.0;   ///< lower is better (penalised Potts energy, in profile variances)
    std::string description;
};

/// Ranked candidates, best first (at least one). Regions must be validated by the caller
/// (non-empty, inside the image, at least 3 rows/columns each).
std::vector<GridCandidate> gridSplit(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                                     const GridSplitParams& params);

}  // namespace fenestra
