// `senca texture NODE.toml -o OUT.png [--size N] [--preview square|sphere] [--unfiltered]`: a picture of one
// texture node, so each node kind can be seen on its own.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace senca {

struct TextureCommandFlags {
    std::string input;
    std::string output;
    int size = 256;
    std::string preview = "square";
    bool unfiltered = false;  // point samples (zero footprint): shows the aliasing filtering removes
};

// Adds the `texture` subcommand to the app, filling flags when it is parsed.
CLI::App* add_texture_command(CLI::App& app, TextureCommandFlags& flags);

// Renders the node file; InputError on bad input, nothing written then.
int run_texture_command(const TextureCommandFlags& flags);

}  // namespace senca
