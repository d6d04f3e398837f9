// The viewer's scripts: one command per line, `#` starts a comment. The window runs one command
// per frame, so each sees the picture of everything before it drawn:
//
//   set PATH = VALUE        an edit, as scene/scene_fields.h names it: set light[0].cutoff = 20;
//                           or a texture node's parameter: set material["floor"].diffuse.scale = 4
//   orbit YAW PITCH         degrees about the point looked at (view/camera_control.h)
//   pan DX DY               in view heights
//   dolly FACTOR            distance times FACTOR
//   fly RIGHT UP FORWARD    world units along the camera's axes
//   frame | home            frame the scene (F) | the scene's own camera (Home)
//   view single|methods|backends    one picture | flat, Gouraud, Phong | GPU, CPU raster, path trace
//   backend gl|raster|trace the single view's backend
//   pass sum|ambient|diffuse|specular|emission
//   trace-samples N         the converging trace stops at N samples per pixel
//   wait-samples N          waits until the trace has N samples (at most 600 s)
//   wait-reload             waits until a scene file changes and the window reloads (at most 60 s)
//   reload                  reloads now
//   save FILE.toml          "Save as"
//   screenshot FILE.png     the pictures as the window shows them (read from the window)
//   screenshot-window FILE.png   the whole window, panels included
//   open PANEL              opens a panel: camera, output, fog, shadows, environment, materials,
//                           light N, material NAME (for screenshots of the panels)
//   print-status            prints the status line (the last message or error) to stdout
//   frames N | sleep MS     lets N frames or MS milliseconds pass
//   quit
#pragma once

#include <string>
#include <vector>

namespace senca::view {

struct ScriptCommand {
    int line = 0;
    std::string name;                // the first word
    std::vector<std::string> words;  // the words after it
    std::string rest;                // the text after the name, trimmed (set's PATH = VALUE)
};

// The commands of a script file: InputError("FILE:LINE: ...") for an unknown command or a
// wrong number of words, before the window opens.
std::vector<ScriptCommand> read_script(const std::string& path);

}  // namespace senca::view
