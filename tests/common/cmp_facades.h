#pragma once
// The CMP façade photos (../shared/data/cmp) as an auto-split benchmark, with the matching of
// ../shared/tools/score_splits_cmp.py: the window boxes (label 3) of each image's XML (<x> holds
// the ROW extent, <y> the COLUMN extent: swapped), their edges merged when closer than tol·extent
// and kept strictly inside 1-99 % of the extent; a predicted line matches one unused truth line
// within tol·extent, predictions visited in increasing order; F1 pooled over a set of images.
// Used by bench/bench_autosplit_cmp and tests/algo/test_auto_split_cmp.cpp (one copy of the rules).

#include "io/image_io.h"
#include "model/image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fenestra::cmp {

struct Box {
    double c0, c1, r0, r1;  // normalised columns, rows
};

inline std::vector<double> tagValues(const std::string& obj, const std::string& tag) {
    std::vector<double> v;
    const std::string open = "<" + tag + ">", close = "</" + tag + ">";
    for (std::size_t p = obj.find(open); p != std::string::npos; p = obj.find(open, p + 1)) {
        const std::size_t q = obj.find(close, p);
        if (q == std::string::npos) break;
        v.push_back(std::atof(obj.substr(p + open.size(), q - p - open.size()).c_str()));
    }
    return v;
}

inline std::vector<Box> windowBoxes(const std::string& xmlPath) {
    std::ifstream in(xmlPath, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::vector<Box> out;
    for (std::size_t p = text.find("<object>"); p != std::string::npos; p = text.find("<object>", p + 1)) {
        const std::size_t q = text.find("</object>", p);
        if (q == std::string::npos) break;
        const std::string obj = text.substr(p, q - p);
        const std::size_t l = obj.find("<label>");
        if (l == std::string::npos || std::atoi(obj.c_str() + l + 7) != 3) continue;
        const auto xs = tagValues(obj, "x"), ys = tagValues(obj, "y");
        if (xs.size() != 2 || ys.size() != 2) continue;
        out.push_back({std::min(ys[0], ys[1]), std::max(ys[0], ys[1]), std::min(xs[0], xs[1]), std::max(xs[0], xs[1])});
    }
    return out;
}

inline std::vector<double> mergeLines(std::vector<double> v, double tol) {
    std::sort(v.begin(), v.end());
    std::vector<std::vector<double>> groups;
    for (double x : v) {
        if (!groups.empty() && x - groups.back().back() <= tol) groups.back().push_back(x);
        else groups.push_back({x});
    }
    std::vector<double> out;
    for (const auto& g : groups) {
        double s = 0;
        for (double x : g) s += x;
        out.push_back(s / static_cast<double>(g.size()));
    }
    return out;
}

inline int matchCount(std::vector<int> pred, const std::vector<double>& truth, double tol) {
    std::sort(pred.begin(), pred.end());
    std::vector<char> used(truth.size(), 0);
    int tp = 0;
    for (int p : pred) {
        int best = -1;
        double bestD = 1e300;
        for (std::size_t i = 0; i < truth.size(); ++i) {
            const double d = std::abs(p - truth[i]);
            if (!used[i] && d <= tol && d < bestD) {
                bestD = d;
                best = static_cast<int>(i);
            }
        }
        if (best >= 0) {
            used[static_cast<std::size_t>(best)] = 1;
            ++tp;
        }
    }
    return tp;
}

inline constexpr double kTolerance = 0.015;  // the shared scorer's default

struct Sample {
    int id = 0;
    ImageRgb8 image;
    std::vector<double> truthH, truthV;  // pixels
};

struct Counts {
    long tp = 0, pred = 0, truth = 0;
    double f1() const {
        const double p = pred ? static_cast<double>(tp) / pred : 0.0, r = truth ? static_cast<double>(tp) / truth : 0.0;
        return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
    }
};

/// CMP images first..last that have windows, with their truth lines in pixels (rows for h,
/// columns for v). Empty when `dir` has no cmp_b0001.xml. Throws what loadImage throws.
inline std::vector<Sample> loadSamples(const std::string& dir, int first, int last) {
    std::vector<Sample> samples;
    std::ifstream probe(dir + "/cmp_b0001.xml");
    if (!probe) return samples;
    for (int id = first; id <= last; ++id) {
        char base[32];
        std::snprintf(base, sizeof base, "/cmp_b%04d", id);
        const std::string stem = dir + base;
        const auto boxes = windowBoxes(stem + ".xml");
        if (boxes.empty()) continue;
        Sample s;
        s.id = id;
        s.image = loadImage(stem + ".jpg");
        std::vector<double> hs, vs;
        for (const Box& b : boxes) {
            hs.push_back(b.r0);
            hs.push_back(b.r1);
            vs.push_back(b.c0);
            vs.push_back(b.c1);
        }
        for (double v : mergeLines(hs, kTolerance))
            if (v > 0.01 && v < 0.99) s.truthH.push_back(v * s.image.height);
        for (double v : mergeLines(vs, kTolerance))
            if (v > 0.01 && v < 0.99) s.truthV.push_back(v * s.image.width);
        samples.push_back(std::move(s));
    }
    return samples;
}

/// Adds one image's prediction (image coordinates) to `c`.
inline void score(Counts& c, const std::vector<int>& pred, const std::vector<double>& truth, double extent) {
    c.tp += matchCount(pred, truth, kTolerance * extent);
    c.pred += static_cast<long>(pred.size());
    c.truth += static_cast<long>(truth.size());
}

}  // namespace fenestra::cmp
