// `senca view SCENE [--script FILE] [--size WxH] [--trace-spp N] [--threads N]`: the interactive
// window of view/viewer.h.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "view/viewer.h"

namespace senca {

struct ViewCommandFlags {
    view::ViewerOptions options;
    std::string size, window;
};

// Adds the `view` subcommand to the app, filling flags when it is parsed.
CLI::App* add_view_command(CLI::App& app, ViewCommandFlags& flags);

// Opens the window; the exit status of view::run_viewer (a bad --size: InputError).
int run_view_command(ViewCommandFlags& flags);

}  // namespace senca
