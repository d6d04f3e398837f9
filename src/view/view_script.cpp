#include "view/view_script.h"

#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"
#include "scene/key_suggestion.h"

namespace senca::view {

namespace {

// Each command and its number of words (-1: any, for set).
const std::map<std::string, int, std::less<>>& commands() {
    static const std::map<std::string, int, std::less<>> table = {
        {"set", -1},          {"orbit", 2},        {"pan", 2},         {"dolly", 1},          {"fly", 3},
        {"frame", 0},         {"home", 0},         {"view", 1},        {"backend", 1},        {"pass", 1},
        {"trace-samples", 1}, {"wait-samples", 1}, {"wait-reload", 0}, {"reload", 0},         {"save", 1},
        {"screenshot", 1},    {"screenshot-window", 1}, {"print-status", 0}, {"open", -1}, {"frames", 1}, {"sleep", 1},
        {"quit", 0}};
    return table;
}

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::vector<ScriptCommand> read_script(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "cannot open the script");
    std::vector<ScriptCommand> script;
    std::string text;
    int number = 0;
    while (std::getline(in, text)) {
        ++number;
        // A comment runs from '#' to the end of the line, outside a quoted string.
        bool in_string = false;
        for (size_t i = 0; i < text.size(); ++i) {
            if (text[i] == '"') in_string = !in_string;
            if (text[i] == '#' && !in_string) {
                text.resize(i);
                break;
            }
        }
        text = trim(text);
        if (text.empty()) continue;
        ScriptCommand c;
        c.line = number;
        std::istringstream words(text);
        words >> c.name;
        c.rest = trim(text.substr(c.name.size()));
        for (std::string w; words >> w;) c.words.push_back(w);
        auto it = commands().find(c.name);
        if (it == commands().end()) {
            std::vector<std::string_view> names;
            for (const auto& [name, count] : commands()) names.push_back(name);
            std::string message = "unknown command '" + c.name + "'";
            if (auto near = nearest_key(c.name, names)) message += "; did you mean '" + *near + "'?";
            throw InputError(path, number, message);
        }
        if (it->second >= 0 && int(c.words.size()) != it->second)
            throw InputError(path, number, "'" + c.name + "' takes " + std::to_string(it->second) + " value" +
                                               (it->second == 1 ? "" : "s") + " (got " + std::to_string(c.words.size()) + ")");
        if (c.name == "set" && c.rest.find('=') == std::string::npos)
            throw InputError(path, number, "'set' takes PATH = VALUE, e.g. set light[0].cutoff = 20");
        script.push_back(std::move(c));
    }
    return script;
}

}  // namespace senca::view
