// fenestra-cli run PROJECT SCRIPT: applies an action script (docs/scripting.md) to a project through
// the same action registry the studio uses, then saves the project (atomically).

#include "algo/algo_actions.h"
#include "cli/cli_command.h"
#include "model/actions/script.h"
#include "model/atomic_file.h"
#include "model/project_file.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

namespace fenestra::cli {
namespace {

struct RunOptions {
    std::string project;
    std::string script;
    bool dryRun = false;
    bool json = false;
    bool verbose = false;
};

int run(const RunOptions& o) {
    namespace fs = std::filesystem;
    Session session;
    if (fs::exists(o.project)) session.replaceDocument(loadProject(o.project), o.project);
    session.setProjectPath(o.project);
    const ActionRegistry registry = makeStandardActions();
    const std::string scriptDir = fs::absolute(o.script).parent_path().string();
    const auto lines = parseScript(readFile(o.script), o.script, scriptDir);
    runScript(registry, session, lines, o.script, [&](const ScriptLine& l) {
        if (o.verbose) std::cerr << o.script << ":" << l.number << ": " << l.action << " ok\n";
    });
    const Document& doc = session.document();
    const bool save = !o.dryRun && session.modified();
    if (save) {
        saveProject(doc, o.project);
        session.undoStack().markClean();
    }
    const OperationLog& log = doc.log();
    std::cout << "ran " << lines.size() << " actions from " << o.script << ": " << doc.tree().size() << " shapes, "
              << doc.groups().size() << " groups; split-ops " << log.splitOps << ", selection-ops " << log.selectionOps
              << ", attribute-ops " << log.attributeOps << "\n";
    if (save)
        std::cout << "saved " << o.project << "\n";
    else if (o.dryRun)
        std::cout << "not saved (--dry-run)\n";
    else
        std::cout << "nothing left unsaved" << (session.projectPath().empty() ? "" : " (" + session.projectPath() + ")") << "\n";
    if (o.json) {
        nlohmann::json j{{"actions", lines.size()},
                         {"shapes", doc.tree().size()},
                         {"groups", doc.groups().size()},
                         {"saved", save},
                         {"project", o.project},
                         {"split_ops", log.splitOps},
                         {"selection_ops", log.selectionOps},
                         {"attribute_ops", log.attributeOps}};
        std::cout << j.dump() << "\n";
    }
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<RunOptions>();
    sub.add_option("project", o->project, "Project file (.fenestra); created if it does not exist")->required();
    sub.add_option("script", o->script, "Action script (see docs/scripting.md)")->required()->check(CLI::ExistingFile);
    sub.add_flag("--dry-run", o->dryRun, "Run the script but do not save the project");
    sub.add_flag("--json", o->json, "Print a JSON summary as the last line");
    sub.add_flag("-v,--verbose", o->verbose, "Report every action");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"run", "Apply an action script to a project and save it", &setup};

}  // namespace
}  // namespace fenestra::cli
