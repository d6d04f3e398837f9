// The environment as the rasterizer sees it: the background where nothing is drawn, and the
// radiance a surface mirrors, sharp or blurred by a rough surface (prefiltered).
//
// Directions follow scene/environment.h (the map's own frame, turned by rotation_degrees about
// +y: a world direction d is looked up at R_y(-r) d). Lookups are bilinear between texel
// centres, wrapping in u and clamped in v, exactly as the path tracer's environment light
// (trace/environment_light.h) does, and scaled by the environment's intensity.
//
// Prefiltering (Miller and Hoffman 1984, "Illumination and Reflection Maps: Simulated Objects
// in Simulated and Real Environments", SIGGRAPH course notes: a reflection map convolved with
// the specular lobe once, then looked up in the mirror direction): level k of kLevels holds
// the map convolved with the Phong cosine-power lobe about the lookup direction r,
//
//     L_k(r) = integral L(s) max(0, r.s)^n_k ds / integral max(0, r.s)^n_k ds,
//
// at roughness k / (kLevels - 1), with n from roughness by
//
//     alpha = roughness^2 (glTF's perceptual roughness, as Material::roughness),
//     n = 2 / alpha^2 - 2   (Walter, Marschner, Li, Torrance 2007, "Microfacet Models for
//                            Refraction through Rough Surfaces", section 5.2: the Phong exponent
//                            whose lobe matches Beckmann's of width alpha),
//
// so roughness 1 is n = 0, the mean over the hemisphere about r. Why this lobe: it depends on
// the angle to r alone, so a filtered map indexed by r holds it exactly (a lobe about the
// half vector, GGX's, depends on n and v as well and needs an approximation such as
// Karis 2013's n = v = r to fit a 2-D map), and it is the lobe reflectance.h's energy-conserving
// Phong already uses. Dividing by the lobe's own discrete integral keeps a constant map
// constant at every roughness; the lobe is symmetric, so the total solid-angle-weighted energy
// is kept too (to the discretisation). Level 0 is the map itself; a lookup between levels
// interpolates linearly in roughness.
//
// Each level is computed at the coarsest resolution of a 2x2 (solid-angle weighted) reduction
// chain of the map whose texels are at most the lobe's angular width 1 / sqrt(n) (at least
// 64 x 32 texels, at most the map's), over the lobe's support down to 1e-3 of its peak. The
// lobe's weights depend only on the two rows and the column offset, so each row is one set of
// weights slid along the row.
#pragma once

#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/math.h"
#include "scene/camera.h"
#include "scene/environment.h"

namespace senca {

class EnvironmentMap {
public:
    static constexpr int kLevels = 7;  // roughness 0, 1/6, ..., 1

    // An environment's map or constant colour. The environment (its image) must outlive the map.
    explicit EnvironmentMap(const Environment& environment);
    explicit EnvironmentMap(Environment&&) = delete;  // a temporary would not outlive the map
    // A constant sky of this radiance (the [output] background of a scene without [environment]).
    explicit EnvironmentMap(const Color& constant);

    bool is_constant() const { return source_ == nullptr; }

    // The radiance arriving from unit world direction d (level 0, bilinear, times intensity).
    Color radiance(const Vec3& direction) const;
    // The radiance prefiltered for a roughness in [0, 1] (clamped): 0 is radiance(direction).
    Color prefiltered(const Vec3& direction, float roughness) const;

    // The roughness level k stands for, and the Phong exponent of a roughness.
    static float level_roughness(int level) { return float(level) / float(kLevels - 1); }
    static float lobe_exponent(float roughness);
    // Level k's image before the intensity (k = 0: the map itself). Not for a constant map.
    const Image& level(int k) const { return k == 0 ? *source_ : levels_[size_t(k - 1)]; }

private:
    Color lookup(const Image& image, const Vec3& direction) const;

    Color constant_{0, 0, 0};       // colour x intensity, when there is no image
    const Image* source_ = nullptr;  // the map, or null for a constant sky
    std::vector<Image> levels_;     // levels 1 .. kLevels - 1
    float scale_ = 1.0f;            // the intensity
    float rotation_ = 0.0f;         // radians about +y
};

}  // namespace senca
