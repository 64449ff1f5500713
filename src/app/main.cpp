// fenestra: the desktop studio.
//   fenestra [FILE…]                           open images / projects / (views' files) and model
//   fenestra --script S.txt --screenshot OUT.png [--size WxH] [FILE…]
//                                              replay actions offscreen, write the window image
// Exit codes: 0 ok, 1 a file or script failed (message on stderr), 2 bad command line,
// 3 no display / no OpenGL 3.3.
#include "app/studio.h"

#include "algo/photo/facade_generator.h"
#include "model/error.h"

#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    CLI::App cli{"Fenestra studio: interactive coherence-based façade modeling"};
    std::vector<std::string> files;
    std::string script, screenshot, size = "1400x900", savePath, stateDir;
    bool noRecovery = false, verbose = false, listActions = false;
    double autosaveSeconds = 60.0;
    cli.add_option("files", files, "Images (new façades), a project (.fenestra) or files a view accepts");
    cli.add_option("--script", script, "Action script to replay after opening the files (docs/scripting.md)");
    cli.add_option("--screenshot", screenshot, "Render offscreen after the script, write this PNG and exit");
    cli.add_option("--size", size, "Window size WxH (default 1400x900)");
    cli.add_option("--save-path", savePath, "Where Ctrl+S saves while the project has no file yet");
    cli.add_option("--state-dir", stateDir, "Folder for autosave/recovery and recent files (default $XDG_STATE_HOME/fenestra)");
    cli.add_flag("--list-actions", listActions, "Print every action (id, shortcut, syntax, help) as a Markdown table and exit");
    cli.add_flag("--verbose", verbose, "Print every action run and every message on stderr");
    cli.add_flag("--no-recovery", noRecovery, "Do not offer to recover the last session");
    cli.add_option("--autosave-seconds", autosaveSeconds, "Seconds between autosaves of a modified document (default 60)")
        ->check(CLI::Range(0.01, 86400.0));
    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return cli.exit(e);
    }
    int width = 0, height = 0;
    if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < 320 || height < 240 || width > 8192 || height > 8192) {
        std::fprintf(stderr, "fenestra: --size %s: expected WxH between 320x240 and 8192x8192\n", size.c_str());
        return 2;
    }
    if (listActions) {
        fenestra::StudioOptions o;
        o.enableAutosave = o.offerRecovery = false;
        fenestra::Studio studio(o);
        // A '|' inside a cell (syntax alternatives like dir=h|v) would end the cell in Markdown.
        auto cell = [](const std::string& text) {
            std::string out;
            for (char c : text) {
                if (c == '|') out += '\\';
                out += c;
            }
            return out;
        };
        std::printf("| Action | Shortcut | Syntax | What it does |\n|---|---|---|---|\n");
        for (const fenestra::Action& a : studio.actions().all())
            std::printf("| %s | %s | `%s` | %s |\n", cell(a.label).c_str(), cell(a.shortcut).c_str(), cell(a.syntax).c_str(), cell(a.help).c_str());
        return 0;
    }
    const bool batch = !screenshot.empty();
    fenestra::StudioOptions options;
    options.enableAutosave = !batch;
    options.offerRecovery = !batch && !noRecovery;
    options.stateDir = stateDir;
    options.autosaveSeconds = autosaveSeconds;
    options.verbose = verbose;
    try {
        fenestra::Studio studio(options);
        try {
            studio.initGraphics(width, height, !batch);
        } catch (const fenestra::Error& e) {
            std::fprintf(stderr, "fenestra: %s\n", e.what());
            return 3;
        }
        studio.setDefaultSavePath(savePath);
        bool ok = true;
        for (const std::string& f : files) ok = studio.openFile(f) && ok;
        if (batch && !ok) return 1;
        if (!script.empty()) {
            try {
                studio.runScriptFile(script);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "fenestra: %s\n", e.what());
                if (batch) return 1;
                studio.log(fenestra::LogEntry::Error, e.what());
            }
        }
        if (batch) {
            // Maximum PNG compression: screenshots end up in documentation and test artefacts.
            fenestra::saveFacadePng(screenshot, studio.renderOffscreen(4));
            std::printf("wrote %s (%dx%d)\n", screenshot.c_str(), width, height);
            return 0;
        }
        studio.runWindow();
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fenestra: %s\n", e.what());
        return 1;
    }
}
