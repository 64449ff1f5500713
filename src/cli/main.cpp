// fenestra-cli: runs Fenestra's algorithms in batch. Exit codes: 0 success, 1 usage error,
// otherwise fenestra::ErrorKind (2 invalid argument, 3 I/O, 4 parse, 5 unsupported, 6 invalid state),
// 70 for an unexpected internal error. Errors print one line "fenestra-cli: <file>: <problem>".

#include "cli/cli_command.h"
#include "model/error.h"

#include <algorithm>
#include <iostream>
#include <map>

namespace fenestra::cli {
std::vector<CliCommand>& cliCommands() {
    static std::vector<CliCommand> commands;
    return commands;
}
}  // namespace fenestra::cli

int main(int argc, char** argv) {
    using namespace fenestra;
    CLI::App app{"fenestra-cli: façade modeling from photos and laser scans, in batch"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "fenestra-cli 0.1.0");

    auto& commands = cli::cliCommands();
    std::sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    std::map<CLI::App*, cli::RunFunction> runs;
    for (const auto& c : commands) {
        CLI::App* sub = app.add_subcommand(c.name, c.description);
        runs[sub] = c.setup(*sub);
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }

    try {
        for (auto& [sub, run] : runs)
            if (sub->parsed()) return run();
        return 1;
    } catch (const fenestra::Error& e) {
        std::cerr << "fenestra-cli: " << e.what() << "\n";
        return e.exitCode();
    } catch (const std::exception& e) {
        std::cerr << "fenestra-cli: internal error: " << e.what() << "\n";
        return 70;
    }
}
