// The frames of an animation on the command line: `--frames A:B` and output names with a printf
// pattern for the frame number (`-o out-%04d.png`), as ffmpeg and Blender name image sequences.
#pragma once

#include <string>

namespace senca {

struct FrameRange {
    int first = 0, last = 0;  // both included
    int count() const { return last - first + 1; }
};

// "A:B" (A <= B, both included; negative frames allowed), else InputError naming the flag.
FrameRange parse_frame_range(const std::string& text, const std::string& flag = "--frames");

// Whether the path has one frame-number pattern: %d or %0Nd (N 1..9); more than one, or another
// '%' conversion, is an InputError naming the path.
bool has_frame_pattern(const std::string& path);

// InputError unless every frame of the range is one of the scene file's animation.
void check_frames_in_animation(const std::string& scene_path, FrameRange range);

// The path with its pattern replaced by the frame's number; unchanged without a pattern.
std::string frame_path(const std::string& path, int frame);

}  // namespace senca
