// The Scene: everything a renderer needs, loaded and validated; renderers never parse.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/tone_map.h"
#include "scene/camera.h"
#include "scene/environment.h"
#include "scene/light.h"
#include "scene/material.h"
#include "scene/mesh.h"

namespace senca {

// The surface rendering method: where the lighting model is evaluated.
enum class ShadingMethod { Flat, Gouraud, Phong };
// The specular term: Phong's max(0, r.v)^f or Blinn's max(0, n.h)^f.
enum class SpecularModel { Phong, Blinn };
// Which point and normal a flat-shaded triangle is lit with.
enum class FlatSource { Centroid, ProvokingVertex };
// How vertex attributes are interpolated across a triangle.
enum class Interpolation { Perspective, Screen };
enum class FogMode { None, Linear, Exp, Exp2, Height };
enum class FogDistance { Planar, Radial };
using Encoding = OutputEncoding;  // how linear values become 8-bit code values
enum class Culling { None, Back, Front };

struct OutputSettings {
    int width = 640;
    int height = 480;
    Color background{0, 0, 0};
    Encoding encoding = Encoding::Srgb;
    int samples = 1;  // supersamples per pixel: 1, 4 or 16
    ToneMapping tone_mapping;  // exposure and tone map of 8-bit outputs (EXR stays linear)
};

struct ShadingSettings {
    ShadingMethod method = ShadingMethod::Phong;
    SpecularModel specular = SpecularModel::Phong;
    bool local_viewer = true;
    Color global_ambient{0.2f, 0.2f, 0.2f};  // G_a, OpenGL's GL_LIGHT_MODEL_AMBIENT default
    bool two_sided = false;
    Interpolation interpolation = Interpolation::Perspective;
    FlatSource flat = FlatSource::Centroid;
    Culling cull = Culling::None;
    bool clamp = true;  // classic mode: clamp the lit colour to [0, 1] as OpenGL does
};

struct Fog {
    FogMode mode = FogMode::None;
    float start = 0.0f;
    float end = 1.0f;
    float density = 1.0f;
    Color color{0, 0, 0};
    FogDistance distance = FogDistance::Planar;
    // Height fog: density * e^(-falloff (y - height)) per unit length, integrated along the ray.
    float height = 0.0f;
    float falloff = 1.0f;
};

// [shadows]: the rasterizer's shadow maps (raster/shadow_maps.h says how they are looked up).
// The path tracer needs none of it: its shadow rays see the geometry itself.
struct ShadowSettings {
    bool enabled = true;
    int resolution = 2048;      // texels per side of a directional or spot map; a cube face has half
    int filter = 3;             // percentage-closer filter: a filter x filter grid of bilinear taps; 0 hard
    float bias = 1.0f;          // depth bias, in texels of the map at the point
    float normal_offset = 2.5f; // lookup moved along the normal by this many texels (keep it above
                                // (filter + 1) / 2 + 0.5, or surfaces lit at grazing angles shadow themselves)
};

// The depth maps a light's shadows take (raster/shadow_maps.h draws them; the loader checks
// their memory): one map of resolution^2 texels for a directional light or a spot whose cone is
// at most 75 degrees (one perspective map of a wider cone would spend most texels near its rim),
// else a cube of six faces of half the resolution.
struct ShadowMapLayout {
    int maps;  // 1, or 6 for a cube
    int size;  // texels per side of each
    int64_t texels() const { return int64_t(maps) * size * size; }
};
inline ShadowMapLayout shadow_map_layout(const Light& light, const ShadowSettings& settings) {
    const bool one_map = light.type == LightType::Directional ||
                         (light.type == LightType::Spot && light.cutoff_degrees <= 75.0f);
    return one_map ? ShadowMapLayout{1, settings.resolution} : ShadowMapLayout{6, std::max(16, settings.resolution / 2)};
}

struct Scene {
    std::string source;  // the file it was loaded from
    OutputSettings output;
    Camera camera;
    ShadingSettings shading;
    Fog fog;
    ShadowSettings shadows;
    // [environment]: the path tracer's sky; without it, escaped rays see [output] background.
    std::optional<Environment> environment;
    std::vector<Light> lights;
    std::vector<Material> materials;  // never empty once loaded
    Mesh mesh;                        // every object, in world space
    bool camera_framed = false;       // the camera was placed by frame_camera (the file gave none)
    // What frame_camera frames when not empty (else the mesh): the bounds' corners of every pose
    // of a bare animated model, so that its frames share one camera.
    std::vector<Vec3> framing_points;
    std::vector<std::string> warnings;  // things the loaders let pass, e.g. a missing MTL file
};

}  // namespace senca
