#pragma once
// The running median LASzip predicts X/Y differences with (compressors 2 and 3): five values kept
// sorted, and each insertion drops alternately the largest or the smallest. Not a true sliding
// median of the last five: LASzip's insertion rule is part of the bit stream, so it is kept exactly.

#include <cstdint>

namespace fenestra::laz {

/// Running median of the last five values (x/y differences per return context).
struct Median5 {
    int32_t v[5] = {0, 0, 0, 0, 0};
    bool high = true;
    void reset() {
        v[0] = v[1] = v[2] = v[3] = v[4] = 0;
        high = true;
    }
    int32_t get() const { return v[2]; }
    // Insert keeping the array sorted, dropping alternately the largest and the smallest value.
    void add(int32_t x) {
        if (high) {
            if (x < v[2]) {
                v[4] = v[3];
                v[3] = v[2];
                if (x < v[0]) {
                    v[2] = v[1];
                    v[1] = v[0];
                    v[0] = x;
                } else if (x < v[1]) {
                    v[2] = v[1];
                    v[1] = x;
                } else {
                    v[2] = x;
                }
            } else {
                if (x < v[3]) {
                    v[4] = v[3];
                    v[3] = x;
                } else {
                    v[4] = x;
                }
                high = false;
            }
        } else {
            if (v[2] < x) {
                v[0] = v[1];
                v[1] = v[2];
                if (v[4] < x) {
                    v[2] = v[3];
                    v[3] = v[4];
                    v[4] = x;
                } else if (v[3] < x) {
                    v[2] = v[3];
                    v[3] = x;
                } else {
                    v[2] = x;
                }
            } else {
                if (v[1] < x) {
                    v[0] = v[1];
                    v[1] = x;
                } else {
                    v[0] = x;
                }
                high = true;
            }
        }
    }
};

}  // namespace fenestra::laz
