// Scenes that change over time: the [animation] table of a scene file (docs/scene-format.md;
// scene/animation_reader.h reads it and makes a frame of the file).
//
// An animation is a range of frames and tracks of keyframes, each track animating one key of the
// file: the camera's position, look_at, up, fov_y; a light's position, direction, colours,
// attenuation and cone; an object's translate, rotate and scale; a material's parameters. A frame
// of the scene is the file with every animated key replaced by its track's value at that frame,
// read by the one scene reader, so an animated value is checked exactly as a written one is and
// an error names the track's line. `[animation.orbit]` is a turntable: the camera's position
// turned about an axis through a centre it looks at.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/math.h"

namespace senca {

enum class KeyInterpolation { Step, Linear, CatmullRom };

// One animated key: its values (each `width` numbers) at increasing frames.
struct AnimationTrack {
    std::string target;  // as written: "camera.position", "light[0].diffuse", "material[red].shininess"
    std::string table;   // "camera", "light", "object", "material"
    int index = -1;      // which [[light]], [[object]] or [[material]]
    std::string key;     // the key of that table
    std::vector<double> at;                   // frames (fractions allowed), strictly increasing
    std::vector<std::vector<double>> values;  // one per frame of `at`
    bool scalar = false;                      // values are numbers, not arrays
    KeyInterpolation interpolation = KeyInterpolation::Linear;
    int line = 0;  // the track's 'values' line, where an animated value's errors point
};

// A turntable camera: the camera's position turned `turns` times about `axis` through `center`
// over the animation's frames, looking at `center`.
struct Orbit {
    Vec3 center{0, 0, 0}, axis{0, 1, 0};
    double turns = 1;
    Vec3 position{0, 0, 5};  // the camera's position in the file, at the first frame
    int line = 0;
};

// A model's own node animation that plays in the frames (glTF; scene/gltf_animation.h), at
// frame / fps seconds: what `senca info` lists of it.
struct ModelAnimation {
    std::string model;  // the file, as the scene names it
    std::string name;   // the animation's name in that file
    double duration = 0;  // seconds
    size_t channels = 0;
};

struct Animation {
    int start = 0, end = 0;  // the frames, both included
    double fps = 24;
    std::vector<AnimationTrack> tracks;
    std::optional<Orbit> orbit;
    std::vector<ModelAnimation> models;
    int frame_count() const { return end - start + 1; }
};

// A track's value at a frame: held before its first key and after its last; between keys by
// its interpolation.
std::vector<double> evaluate_track(const AnimationTrack& track, double frame);

// The lines `senca info` prints: the frames, the rate and each track.
std::string describe_animation(const Animation& animation);

// "linear", "catmull-rom", "step".
const char* interpolation_name(KeyInterpolation interpolation);

}  // namespace senca
