#pragma once
// Sub-commands of fenestra-cli. Each cmd_*.cpp defines one and registers it with a static
// CliCommandRegistrar, so adding a command never touches main.cpp:
//
//   static const CliCommandRegistrar reg{"autosplit", "Automatic split of an image region", &setup};
//
// `setup` adds options to the CLI11 sub-app and returns the function to run once parsing succeeded.
// A run function returns the process exit code; it may throw fenestra::Error (mapped in main.cpp).

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace fenestra::cli {

using RunFunction = std::function<int()>;
using SetupFunction = RunFunction (*)(CLI::App& sub);

struct CliCommand {
    std::string name;
    std::string description;
    SetupFunction setup;
};

std::vector<CliCommand>& cliCommands();

struct CliCommandRegistrar {
    CliCommandRegistrar(std::string name, std::string description, SetupFunction setup) {
        cliCommands().push_back({std::move(name), std::move(description), setup});
    }
};

}  // namespace fenestra::cli
