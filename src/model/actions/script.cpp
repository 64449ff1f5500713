#include "model/actions/script.h"

#include "model/error.h"

namespace fenestra {

std::vector<ScriptLine> parseScript(const std::string& text, const std::string& path, const std::string& baseDir) {
    std::vector<ScriptLine> lines;
    std::size_t pos = 0;
    int number = 0;
    while (pos < text.size()) {
        const std::size_t eol = std::min(text.find('\n', pos), text.size());
        std::string line = text.substr(pos, eol - pos);
        pos = eol + 1;
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::vector<std::string> words;
        std::size_t i = 0;
        while (i < line.size()) {
            if (line[i] == ' ' || line[i] == '\t') {
                ++i;
                continue;
            }
            if (line[i] == '#') break;
            std::string word;
            while (i < line.size() && line[i] != ' ' && line[i] != '\t') {
                if (line[i] == '"') {
                    const std::size_t close = line.find('"', i + 1);
                    if (close == std::string::npos)
                        throw ParseError(path, "line " + std::to_string(number) + ", column " + std::to_string(i + 1), "unterminated quote");
                    word += line.substr(i + 1, close - i - 1);
                    i = close + 1;
                } else {
                    word += line[i++];
                }
            }
            words.push_back(std::move(word));
        }
        if (words.empty()) continue;
        ScriptLine sl;
        sl.number = number;
        sl.action = words[0];
        sl.args.baseDir = baseDir;
        for (std::size_t w = 1; w < words.size(); ++w) {
            const std::size_t eq = words[w].find('=');
            if (eq != std::string::npos && eq > 0)
                sl.args.named[words[w].substr(0, eq)] = words[w].substr(eq + 1);
            else
                sl.args.positional.push_back(words[w]);
        }
        lines.push_back(std::move(sl));
    }
    return lines;
}

void runScript(const ActionRegistry& registry, Session& session, const std::vector<ScriptLine>& lines, const std::string& path,
               const std::function<void(const ScriptLine&)>& onLine) {
    for (const ScriptLine& l : lines) {
        try {
            registry.run(session, l.action, l.args);
        } catch (const Error& e) {
            throw Error(e.kind(), path + ": line " + std::to_string(l.number) + " (" + l.action + "): " + e.what());
        }
        if (onLine) onLine(l);
    }
}

}  // namespace fenestra
