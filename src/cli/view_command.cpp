#include "cli/view_command.h"

#include "render/scene_overrides.h"

namespace senca {

CLI::App* add_view_command(CLI::App& app, ViewCommandFlags& flags) {
    CLI::App* command = app.add_subcommand("view", "an interactive window: move around, edit lights and materials live");
    command->add_option("input", flags.options.input, "scene file (.toml), mesh (.obj) or glTF model (.gltf, .glb)")
        ->required();
    command->add_option("--script", flags.options.script, "commands to run in the window, one per line (README: senca view)");
    command->add_option("--size", flags.size, "picture size WxH (default: the scene's [output])");
    command->add_option("--window", flags.window, "window size WxH (default: the picture and the panels)");
    command->add_option("--trace-spp", flags.options.trace_samples,
                        "the converging path trace stops at this many samples per pixel (0: never)")
        ->check(CLI::Range(0, 1 << 20));
    command->add_option("--threads", flags.options.threads, "the CPU backends' threads (0: one per core)")
        ->check(CLI::Range(0, 1024));
    return command;
}

int run_view_command(ViewCommandFlags& flags) {
    if (!flags.size.empty()) {
        SceneOverrides overrides;
        parse_size(flags.size, overrides);
        flags.options.width = overrides.width;
        flags.options.height = overrides.height;
    }
    if (!flags.window.empty()) {
        SceneOverrides window;
        parse_size(flags.window, window);
        flags.options.window_width = window.width;
        flags.options.window_height = window.height;
    }
    return view::run_viewer(flags.options);
}

}  // namespace senca
