#pragma once
// Automatic façade split. Default: the façade-grid mode (AutoSplitMode::Grid, window_grid.h) that
// finds window rows / columns from edge profiles. The paper's modes (Musialski et al. 2012,
// "Interactive Coherence-Based Façade Modeling", Sec. 4.1): pixel rows (or columns) of a region are clustered into k kinds with WPGMA on the
// distance 1 - |NCC|, and a 1-D Potts dynamic programme regularises the labels so that split
// lines fall only where the kind of row changes.
//
// Conventions: image pixels, origin top-left, y down; regions are half-open PixelRects.
// SplitDirection::Horizontal = horizontal split lines = clustering of pixel ROWS; the split
// coordinates are image rows. Vertical = columns (the same pipeline on the transposed region);
// coordinates are image columns.
//
// Several regions form one MetaImage (a coherence group): the rows of all regions are clustered
// together, so the same kind of row gets the same label everywhere, while each region is its own
// chain in the dynamic programme (no smoothness term across regions, and no split at a region
// boundary). Regions of different widths are brought to a common feature length by resampling each
// region's rows (area averaging when shrinking, linear interpolation when growing) to
// min(featureSamples, widest region) samples per channel.
//
// See docs/autosplit.md for the algorithm, the choices and measured speed/accuracy.

#include "model/image.h"
#include "algo/photo/window_grid.h"
#include "model/geometry.h"

#include <span>
#include <string>
#include <vector>

namespace fenestra {

enum class AutoSplitMode {
    /// The paper's pipeline: low-pass subtraction, rows as RGB vectors, 1 - |NCC|, exact WPGMA,
    /// cut at k, medoid representatives, Potts DP with weight lambda.
    Paper,
    /// The paper's pipeline plus the changes measured to help on the CMP photos (docs/autosplit.md):
    /// see AutoSplitParams for what it changes. (The default before the façade-grid mode.)
    Improved,
    /// The default: window rows / window columns from edge profiles, k chosen automatically, a
    /// periodicity and mirror prior, lines snapped to edges (algo/photo/window_grid.h).
    Grid,
};

struct AutoSplitParams {
    /// number of row kinds (clusters), >= 1; Grid mode: 0 = chosen automatically (its default)
    int k = 2;
    double lambda = 4.0;    ///< Potts weight, in units of the data term (1 - |NCC| per row); >= 0
    AutoSplitMode mode = AutoSplitMode::Paper;
    /// Samples per channel and row fed to the NCC (rows are area-averaged to this length; 0 = the
    /// full pixel resolution, the paper verbatim). Trades exactness of the features for speed: the
    /// NCC matrix is a Gram product whose cost grows linearly with this length.
    int featureSamples = 256;
    /// Paper low-pass computed exactly (full-resolution truncated Gaussian, slow for big regions)
    /// instead of on a decimated grid (default; max. deviation measured in the tests).
    bool exactLowpass = false;

    // ---- Options of the Improved mode (ignored in Paper mode; see docs/autosplit.md).
    /// Improved: lambda is given per 1000 rows of the region, so the same value works at every
    /// resolution (the data term grows with the number of rows, one split costs lambda).
    bool lambdaPerKilorow = true;
    /// Improved: a segment at a region end shorter than this fraction of the region extent is
    /// merged into its neighbour (borders of photos are often cut-off storeys, sky, pavement).
    double borderFraction = 0.03;
    /// Improved: the k clusters are the first k clusters of at least this fraction of the rows met
    /// when cutting the dendrogram from the top (WPGMA's last merges are often single outlier
    /// rows, so the plain cut at k = 2 tends to separate one odd row from all the rest).
    double minClusterFraction = 0.2;

    /// Options of the Grid mode (its k and lambda are `k` and `grid.lambda`; `lambda` above is unused).
    GridSplitParams grid;
};

/// The split of one region of the meta-image.
struct RegionSplit {
    /// Image coordinates (rows for Horizontal, columns for Vertical) where a new segment starts,
    /// strictly inside the region, increasing.
    std::vector<int> splits;
    /// Cluster label of each of the splits.size()+1 segments. Labels are 0..k-1, numbered by first
    /// appearance over the whole meta-image (regions in the given order, rows top to bottom).
    std::vector<int> segmentLabels;
};

/// One ranked candidate split of the whole meta-image (Grid mode: several; other modes: the result).
struct SplitAlternative {
    std::vector<RegionSplit> regions;  ///< one per input region
    int k = 0;
    double score = 0.0;                ///< lower is better; comparable only within one result
    std::string description;           ///< e.g. "k=2, lattice"
};

/// Wall-clock milliseconds per phase.
struct SplitTimings {
    double lowpassMs = 0.0;     ///< region extraction, low-pass subtraction, feature resampling
    double distancesMs = 0.0;   ///< NCC Gram matrix and distances 1 - |NCC|
    double clusteringMs = 0.0;  ///< WPGMA linkage, cut, medoids
    double dpMs = 0.0;          ///< Potts dynamic programme and split extraction
    double totalMs = 0.0;
};

struct SplitResult {
    std::vector<RegionSplit> regions;  ///< one per input region, same order
    /// Label of every row of the meta-image (regions concatenated in order), same numbering as
    /// segmentLabels.
    /// (Grid mode: the label of the segment each row lies in.)
    std::vector<int> rowLabels;
    /// Ranked candidates, best first; alternatives[0] equals `regions`. At least one.
    std::vector<SplitAlternative> alternatives;
    SplitTimings ms;
};

/// The parameters each mode ships with (k = 2, the tuned lambda, ...). autoSplit itself uses exactly
/// the parameters it is given; this is where the defaults per mode are documented in code.
AutoSplitParams defaultAutoSplitParams(AutoSplitMode mode);

/// The paper's low-frequency image G of a whole image (Gaussian, kernel w/2 × h/2 made odd,
/// sigma = max(w,h)/10, reflected borders), per channel, as w*h*3 floats in the image's layout.
/// exact = false evaluates it on a decimated grid as autoSplit does by default. Exposed for the
/// tests and the benchmark. Throws InvalidArgumentError for an empty image.
std::vector<float> lowFrequencyImage(const ImageRgb8& image, bool exact);

/// Largest number of rows (all regions together) accepted: the distance and working matrices are rows² floats each.
inline constexpr int kAutoSplitMaxRows = 8192;

/// Throws InvalidArgumentError for an empty region list, a region that is empty or not inside the
/// image, an empty image, k < 1 (k < 0 in Grid mode), k larger than the number of rows (columns) of the meta-image, more
/// than kAutoSplitMaxRows rows, a lambda that is negative or not finite, or featureSamples < 0.
SplitResult autoSplit(const ImageRgb8& image, std::span<const PixelRect> regions, SplitDirection dir,
                      const AutoSplitParams& params);

}  // namespace fenestra
