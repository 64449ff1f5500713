#pragma once
// What every fuzz_<format> target shares (docs/reliability.md). The readers take paths, so each
// input is written to one file per process (in /dev/shm when it exists, else $TMPDIR) with the
// extension that selects the reader. A Fenestra error (model/error.h) is the expected answer to bad
// input; anything else escaping a reader — another exception, a crash, a sanitizer report, a leak,
// an allocation beyond libFuzzer's -malloc_limit_mb — is a finding.

#include "model/error.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fenestra::fuzz {

/// A file named fuzz_<pid><suffix> holding `data` (rewritten on every call). A target that reads
/// two kinds of file uses one Slot per kind (each keeps the suffix of its first call).
template <int Slot = 0>
inline const std::string& writeInput(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
    static const std::string path = [&] {
        std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
        return (dir / ("fenestra_fuzz_" + std::to_string(::getpid()) + "_" + std::to_string(Slot) + suffix)).string();
    }();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

/// Runs `f`, swallowing only fenestra::Error: the contract of every reader on bad input.
template <class F>
void expectOnlyFenestraErrors(F&& f) {
    try {
        f();
    } catch (const fenestra::Error&) {
    }
}

}  // namespace fenestra::fuzz
