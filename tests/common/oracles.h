#pragma once
// Independent oracles (tests/oracles/README.md): validators and decoders from the npm registry,
// installed by scripts/install-oracles.sh into tests/oracles/node_modules.
//
// FENESTRA_ORACLE_OR_SKIP(var, "package") sets `var` to the package's folder, or skips the test
// when it is not installed — unless FENESTRA_REQUIRE_ORACLES=1 (scripts/test.sh, so CI), where a
// missing oracle fails the test: CI can never pass by skipping a check.

#include "common/run_command.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace fenestra::test {

inline std::filesystem::path oracleModules() {
    return std::filesystem::path(FENESTRA_SOURCE_DIR) / "tests" / "oracles" / "node_modules";
}

inline bool oraclesRequired() {
    const char* v = std::getenv("FENESTRA_REQUIRE_ORACLES");
    return v && std::string(v) == "1";
}

using OracleResult = CommandResult;

/// Runs a shell command (an oracle's CLI) and captures its exit code and output.
inline OracleResult runOracle(const std::string& command) { return runCommand(command); }

}  // namespace fenestra::test

#define FENESTRA_ORACLE_OR_SKIP(var, package)                                                        \
    const std::filesystem::path var = ::fenestra::test::oracleModules() / (package);                 \
    if (!std::filesystem::exists(var)) {                                                             \
        if (::fenestra::test::oraclesRequired()) FAIL() << "oracle " << (package) << " not installed " \
                                                        "(scripts/install-oracles.sh)";              \
        GTEST_SKIP() << "oracle " << (package) << " not installed (scripts/install-oracles.sh)";     \
    }
