#pragma once
// Runs fenestra-cli (the binary under test) and captures its exit code and output.

#include "common/run_command.h"

#include <string>

namespace fenestra::test {

using CliResult = CommandResult;

/// `env`: assignments put before the command ("LD_DEBUG=files"), for the shell.
inline CliResult runCli(const std::string& args, const std::string& env = "") {
    return runCommand((env.empty() ? "" : env + " ") + std::string(FENESTRA_CLI) + " " + args);
}

}  // namespace fenestra::test
