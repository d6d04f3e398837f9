// Helpers shared by the tests: scratch folders, files, and running the senca command.
#pragma once

#include <string>
#include <vector>

#include "scene/camera.h"

namespace senca::test {

// An orthographic camera 5 units above the origin looking straight down (-y), the image's up
// along -z, showing `height` world units from top to bottom (near 0.1, far 100).
Camera looking_down(float height);

// A fresh empty folder for this test, removed at exit.
std::string scratch_dir();
// Writes text to dir/name and returns the full path.
std::string write_file(const std::string& dir, const std::string& name, const std::string& text);
bool file_exists(const std::string& path);

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};
// Runs a shell command line, capturing stdout and stderr together.
CommandResult run_command(const std::string& command);
// Runs the built `senca` with the given arguments (a shell-quoted string).
CommandResult run_senca(const std::string& args);
// `senca render INPUT` by both backends (raster, and trace at 2 samples per pixel), each of which
// must refuse it as bad input: exit status 2, the one line "senca: " + `line` (the file, the line
// number and the message), and no output file left.
std::string refusal_by_both_backends(const std::string& input, const std::string& line);

// The names of the files in a folder, sorted.
std::vector<std::string> files_in(const std::string& dir);
// A file's whole content.
std::string read_bytes(const std::string& path);

std::string source_dir();  // the repository root
std::string bunny_obj();   // the Stanford bunny OBJ converted at build time

}  // namespace senca::test
