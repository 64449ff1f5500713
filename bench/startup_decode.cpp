// bench_startup's second baseline: a process that only decodes IMAGE with io/image_io.h (the
// libraries fenestra_io links, nothing of algo) — what autosplit costs before its own work.
#include "io/image_io.h"
#include "model/error.h"

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    try {
        const fenestra::ImageRgb8 image = fenestra::loadImage(argv[1]);
        return image.empty() ? 1 : 0;
    } catch (const fenestra::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return e.exitCode();
    }
}
