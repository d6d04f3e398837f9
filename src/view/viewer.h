// `senca view SCENE`: a window (GLFW, OpenGL 4.5 core) that draws the scene with the GL backend
// and Dear ImGui panels that edit it live: lights, materials, shading, fog, environment, output,
// the passes; one picture, flat | Gouraud | Phong side by side, or GPU | CPU raster | path trace
// side by side (the trace converging in the background). Reloads when the scene's files change,
// saves the edited scene as TOML, writes screenshots. A script (`--script FILE`, one command per
// line, view/view_script.h) drives the same window for tests and demonstrations.
#pragma once

#include <optional>
#include <string>

namespace senca::view {

struct ViewerOptions {
    std::string input;                // any input `senca render` takes
    std::string script;               // commands to run, then stay open (or `quit`)
    std::optional<int> width, height; // the picture's size (default: the scene's [output])
    int trace_samples = 1024;         // the converging trace stops at this many samples per pixel (0: never)
    std::optional<int> window_width, window_height;  // the window (default: the picture and the panels)
    int threads = 0;                  // the CPU backends' threads (0: one per core)
};

// Runs the window until it is closed or the script quits. Returns the exit status: 0, 1 when
// there is no display or no OpenGL 4.5 context (one line on stderr), 2 for a bad scene or script.
int run_viewer(const ViewerOptions& options);

}  // namespace senca::view
