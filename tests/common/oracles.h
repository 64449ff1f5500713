#pragma once
// Independent oracles (tests/oracles/README.md): validators and decoders from the npm registry,
// installed by scripts/install-oracles.sh into tests/oracles/node_modules.
//
// FENESTRA_ORACLE_OR_SKIP(var, "package") sets `var` to the package's folder, or skips the test
// when it is not installed — unless FENESTRA_REQUIRE_ORACLES=1 (scripts/test.sh, so CI), where a
// missing oracle fails the test: CI can never pass by skipping a check.

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>

#include <gtest/gtest.h>

namespace fenestra::test {

inline std::filesystem::path oracleModules() {
    return std::filesystem::path(FENESTRA_SOURCE_DIR) / "tests" / "oracles" / "node_modules";
}

inline bool oraclesRequired() {
    const char* v = std::getenv("FENESTRA_REQUIRE_ORACLES");
    return v && std::string(v) == "1";
}

struct OracleResult {
    int exitCode = -1;
    std::string output;  // stdout and stderr together
};

/// Runs a shell command (an oracle's CLI) and captures its exit code and output.
inline OracleResult runOracle(const std::string& command) {
    OracleResult r;
    FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
    const int status = ::pclose(p);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace fenestra::test

#define FENESTRA_ORACLE_OR_SKIP(var, package)                                                        \
    const std::filesystem::path var = ::fenestra::test::oracleModules() / (package);                 \
    if (!std::filesystem::exists(var)) {                                                             \
        if (::fenestra::test::oraclesRequired()) FAIL() << "oracle " << (package) << " not installed " \
                                                        "(scripts/install-oracles.sh)";              \
        GTEST_SKIP() << "oracle " << (package) << " not installed (scripts/install-oracles.sh)";     \
    }
