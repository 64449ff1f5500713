#pragma once
// Runs fenestra-cli (the binary under test) and captures its exit code and output.

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace fenestra::test {

struct CliResult {
    int exitCode = -1;
    std::string output;  // stdout and stderr together
    std::string lastLine() const {
        std::string s = output;
        while (!s.empty() && s.back() == '\n') s.pop_back();
        const auto nl = s.rfind('\n');
        return nl == std::string::npos ? s : s.substr(nl + 1);
    }
};

/// `env`: assignments put before the command ("LD_DEBUG=files"), for the shell.
inline CliResult runCli(const std::string& args, const std::string& env = "") {
    CliResult r;
    const std::string cmd = (env.empty() ? "" : env + " ") + std::string(FENESTRA_CLI) + " " + args + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
    const int status = ::pclose(p);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace fenestra::test
