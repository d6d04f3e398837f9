#include "cli/option_checks.h"

#include <algorithm>
#include <charconv>
#include <string_view>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "scene/key_suggestion.h"

namespace senca {

namespace {

// "-1", "-0.5", "-1e3": a value, not an option.
bool is_number(const std::string& word) {
    double v;
    const char* end = word.data() + word.size();
    const auto [ptr, ec] = std::from_chars(word.data(), end, v);
    return ec == std::errc() && ptr == end;
}

}  // namespace

std::optional<std::string> unknown_option_message(const CLI::App& command, const std::vector<std::string>& args) {
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& word = args[i];
        if (word == "--") break;  // the rest are positional
        if (word.size() < 2 || word[0] != '-' || is_number(word)) continue;
        // "--name=value", "-oOUT": the option's name alone.
        const std::string name = word[1] == '-' ? word.substr(0, word.find('=')) : word.substr(0, 2);
        if (const CLI::Option* known = command.get_option_no_throw(name)) {
            if (name.size() == word.size() && known->get_type_size_min() > 0) ++i;  // its value follows
            continue;
        }
        std::vector<std::string> names;  // the long options without their dashes
        for (const CLI::Option* option : command.get_options())
            for (const std::string& long_name : option->get_lnames()) names.push_back(long_name);
        const std::vector<std::string_view> candidates(names.begin(), names.end());
        const std::string bare = name.substr(name.find_first_not_of('-'));
        std::string message = "unknown option " + name;
        if (const std::optional<std::string> nearest = nearest_key(bare, candidates))
            return message + "; did you mean --" + *nearest + "?";
        const std::string help = command.get_parent() ? "senca " + command.get_name() + " --help" : "senca --help";
        return message + " (see " + help + ")";
    }
    return std::nullopt;
}

void refuse_ignored_options(const CLI::App& command, const std::vector<std::string>& backends, const std::string& what) {
    const auto uses = [&](std::string_view backend) {
        return std::find(backends.begin(), backends.end(), backend) != backends.end();
    };
    const bool trace = uses("trace"), gl = uses("gl"), rasterizer = uses("raster") || gl;
    struct Rule {
        const char* option;
        bool used;
        const char* text;
    };
    const Rule rules[] = {
        {"--spp", trace, "sets the samples per pixel of --backend trace only"},
        {"--max-depth", trace, "sets the most bounces of --backend trace only"},
        {"--seed", trace, "seeds the random numbers of --backend trace only"},
        {"--filter", trace, "picks the pixel filter of --backend trace only"},
        {"--gpu", gl, "chooses the device of --backend gl only"},
        {"--shading", rasterizer, "picks the surface method of --backend raster and gl only"},
        {"--samples", rasterizer, "sets the supersamples of --backend raster and gl only; --backend trace takes --spp"},
        {"--specular", rasterizer, "picks the specular term of --backend raster and gl only"},
    };
    for (const Rule& rule : rules) {
        const CLI::Option* option = command.get_option_no_throw(rule.option);
        if (option && option->count() > 0 && !rule.used)
            throw InputError(std::string(rule.option) + ": " + rule.text + " (" + what + ")");
    }
}

}  // namespace senca
