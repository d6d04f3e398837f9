// glTF 2.0 (.gltf, .glb) through tinygltf: meshes under their node transforms, cameras,
// metallic-roughness materials and KHR_lights_punctual lights, turned into senca's scene parts.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/gltf_animation.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/mesh.h"

namespace senca {

struct GltfModel {
    Mesh mesh;                       // every primitive of the default scene, in world space
    std::vector<Material> materials; // mesh.material_ids index these (one extra default if needed)
    std::vector<Light> lights;       // KHR_lights_punctual, placed by their nodes
    std::optional<Camera> camera;    // the first camera met walking the default scene
    std::optional<float> aspect;     // that camera's aspect ratio, when the file gives it
    bool double_sided = false;       // some material asks for two-sided lighting
    std::vector<GltfAnimation> animations;  // the file's node animations (empty if it has none)
    std::vector<std::string> warnings;
};

// Which pose of the file's nodes to draw: the nodes as written (no time), or one of its
// animations at a time in seconds. The animation is chosen by name, else by index (the first by
// default); an InputError names the file's animations when the choice is not one of them.
struct GltfPose {
    std::optional<double> time;
    std::string animation_name;
    int animation_index = 0;
};

// Reads a .gltf (JSON, with external or data-URI buffers) or .glb (binary) file.
// Conventions (docs/scene-format.md, "glTF"): metres and +y up as glTF has them; every material
// becomes bsdf = "metallic-roughness" with glTF's base colour, metallic and roughness factors and
// emission = emissiveFactor x KHR_materials_emissive_strength; texture coordinates flipped to
// senca's (OBJ's) v-up convention; primitives without normals get flat normals (as glTF asks);
// light intensities (candela for point and spot, lux for directional) are taken as the light's
// diffuse and specular colour times intensity, with physical 1/d^2 attenuation.
// Animations: translation, rotation and scale channels (STEP, LINEAR, CUBICSPLINE) pose their
// nodes at pose.time; morph-target weights and skins are not drawn (a warning says so). An
// animation that breaks the specification is an error when it is played, a warning otherwise.
// Throws InputError naming the file on any malformed input.
GltfModel load_gltf(const std::string& path, const GltfPose& pose = {});

}  // namespace senca
