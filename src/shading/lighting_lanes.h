// The lighting model on SIMD lanes: LightingModel::evaluate at kLanes points at once (one
// material), for the rasterizer's Gouraud vertices and Phong samples. Internal to the library:
// FloatLanes' width follows the build's target (shading/lanes.h), so nothing outside it should
// link against these signatures; shading/lighting.h is the public surface.
#pragma once

#include "shading/lanes.h"
#include "shading/lighting.h"

namespace senca {

// The five terms of LightingTerms for F = float or for kLanes points at once (F = FloatLanes).
template <class F>
struct LightingTermsOf {
    Vec3Of<F> emission, ambient, diffuse, specular, reflection;
};

// Lane i of a batch, as the scalar terms.
inline LightingTerms lane(const LightingTermsOf<FloatLanes>& t, int i) {
    auto at = [i](const Vec3Of<FloatLanes>& v) { return Vec3{v.x[i], v.y[i], v.z[i]}; };
    return {at(t.emission), at(t.ambient), at(t.diffuse), at(t.specular), at(t.reflection)};
}

struct LightingLanes {
    // LightingModel::evaluate at kLanes points with one material (unit normals, or zero): the
    // same formula, bit for bit on every lane.
    static LightingTermsOf<FloatLanes> evaluate(const LightingModel& model, const Vec3Of<FloatLanes>& p,
                                                const Vec3Of<FloatLanes>& n, const Material& material);
    // LightingModel::finish on every lane: the sum, clamped in the classic mode.
    static Vec3Of<FloatLanes> finish(const LightingModel& model, const LightingTermsOf<FloatLanes>& t) {
        Vec3Of<FloatLanes> c = t.emission + t.ambient + t.diffuse + t.specular + t.reflection;
        if (model.clamps()) {
            auto clamp = [](FloatLanes v) { return v < 0.0f ? FloatLanes{} : (1.0f < v ? FloatLanes{} + 1.0f : v); };
            c = {clamp(c.x), clamp(c.y), clamp(c.z)};
        }
        return c;
    }
};

}  // namespace senca
