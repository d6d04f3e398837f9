// Checks of a parsed command line that the commands share: an unknown option with the nearest
// known one suggested, and the options the chosen backends would ignore refused.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace senca {

// The first option of `args` (the words after the command's name) that `command` does not
// know, as the one-line message "unknown option --sampels; did you mean --samples?" (the
// suggestion by scene/key_suggestion.h's nearest_key over the command's long options), or
// "unknown option --bogus (see senca COMMAND --help)"; nullopt when every option is known.
// Values of known options (`--exposure -1`) and negative numbers are not options.
std::optional<std::string> unknown_option_message(const CLI::App& command, const std::vector<std::string>& args);

// Throws InputError (exit status 2) for the first option given on the command line of
// `command` that none of `backends` ("raster", "gl", "trace") uses: the path tracer's --spp,
// --max-depth, --seed and --filter without trace, --gpu without gl, the rasterizers' --shading,
// --samples and --specular with trace alone. `what` names the render in the message, e.g.
// "this render is --backend raster":
//   "--spp: sets the samples per pixel of --backend trace only (this render is --backend raster)".
void refuse_ignored_options(const CLI::App& command, const std::vector<std::string>& backends, const std::string& what);

}  // namespace senca
