// glTF 2.0 node animations (glTF 2.0 sections 3.11 "Animations" and Appendix C "Interpolation"):
// keyframed translation, rotation and scale of nodes, sampled at a time in seconds. The glTF
// loader (scene/gltf_loader.h) reads a file's animations into these and poses its nodes with them.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace senca {

enum class GltfChannelPath { Translation, Rotation, Scale };
enum class GltfInterpolation { Step, Linear, CubicSpline };

// One animated property of one node: key times (seconds, strictly increasing) and values, each
// `width()` numbers (3 for translation and scale, 4 for a rotation quaternion x, y, z, w). A
// cubic spline keeps three values per key, in the file's order: in-tangent, value, out-tangent.
struct GltfChannel {
    int node = -1;
    GltfChannelPath path = GltfChannelPath::Translation;
    GltfInterpolation interpolation = GltfInterpolation::Linear;
    std::vector<float> times;
    std::vector<float> values;
    int width() const { return path == GltfChannelPath::Rotation ? 4 : 3; }
};

// One of the file's animations ("clips"): channels that play together.
struct GltfAnimation {
    std::string name;  // the file's name for it, or "animation N" where it has none
    std::vector<GltfChannel> channels;
    double duration() const;  // the last key time of any channel (0 without keys)
};

// The channel's value at time t (seconds): held at the first key's value before it and the last
// key's after it; between keys by the channel's interpolation: STEP the earlier key; LINEAR
// linear for vectors and spherical linear (slerp, the shorter arc) for rotations; CUBICSPLINE
// the cubic Hermite spline with the keys' tangents scaled by the interval (Appendix C). Rotations
// come back normalised.
std::array<double, 4> sample_channel(const GltfChannel& channel, double t);

// "step", "linear", "cubic-spline".
const char* interpolation_name(GltfInterpolation interpolation);

}  // namespace senca
