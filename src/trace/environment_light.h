// The environment as a light of the path tracer: an infinitely distant sphere of radiance
// around the scene, seen by rays that escape, and sampled for next-event estimation.
//
// - A constant sky (an [environment] color, or the [output] background without one) of radiance
//   L is sampled by the cosine about the shading normal, pdf = max(0, cos)/pi, the density that
//   makes a Lambert surface's estimate exact where the sky is unoccluded.
// - An equirectangular map (src/scene/environment.h has the direction convention) is looked up
//   with bilinear filtering (wrapping in u, clamped in v) and sampled in proportion to
//   luminance x sin(theta) by a 2-D piecewise-constant distribution over its texels (PBRT 3rd
//   ed., sections 12.6 and 14.2.4): a point (u, v) of density p(u, v) on the unit square maps to the
//   direction (phi, theta) = (2 pi u', pi v), whose solid-angle density is
//       pdf(w) = p(u, v) / (2 pi^2 sin theta)      (d omega = sin theta d theta d phi = 2 pi^2 sin theta du dv).
//   Each texel's weight is the mean of the bilinear radiance over it, (1/8, 3/4, 1/8) of the
//   texel and its neighbours in each axis, so wherever the filtered radiance is non-zero so is
//   the density: a small sun is found by light samples in full, never only by BSDF sampling.
#pragma once

#include <optional>

#include "core/color.h"
#include "core/math.h"
#include "scene/environment.h"
#include "scene/scene.h"
#include "trace/distribution.h"

namespace senca::trace {

struct EnvironmentSample {
    Vec3 wi;         // unit world direction toward the sky
    Color radiance;  // the radiance arriving from wi
    float pdf = 0;   // solid-angle density of wi
};

class EnvironmentLight {
public:
    // The scene's sky: its [environment], else the constant [output] background. The scene
    // (with its environment image) must outlive the light.
    explicit EnvironmentLight(const Scene& scene);
    // An environment on its own (it must outlive the light).
    explicit EnvironmentLight(const Environment& environment);

    // Nothing to see or sample: a black sky (escaped rays end there).
    bool is_black() const { return black_; }
    bool has_image() const { return image_ != nullptr; }

    // The radiance arriving from unit world direction `direction`.
    Color radiance(const Vec3& direction) const;
    // A light sample for a surface with unit shading normal n (used by the constant sky only);
    // nullopt where the density would be 0 (a black sky, a direction at a pole).
    std::optional<EnvironmentSample> sample(Vec2 u, const Vec3& n) const;
    // The solid-angle density sample() has for direction wi at shading normal n.
    float pdf(const Vec3& wi, const Vec3& n) const;

    // The map's coordinates of a world direction and back (with the rotation).
    Vec2 uv_of(const Vec3& direction) const;
    Vec3 direction_of(Vec2 uv) const;
    // The bilinear, intensity-scaled radiance of the map at (u, v).
    Color lookup(Vec2 uv) const;
    const Distribution2D& distribution() const { return distribution_; }

private:
    void build(const Environment& environment);

    Color constant_{0, 0, 0};        // colour x intensity (no image)
    const Image* image_ = nullptr;   // the map, or null
    float scale_ = 1.0f;             // intensity of the map
    float rotation_ = 0.0f;          // radians about +y
    bool black_ = true;
    Distribution2D distribution_;    // over the map's texels, luminance x sin theta
};

}  // namespace senca::trace
