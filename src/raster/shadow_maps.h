// Shadow maps: the rasterizer's answer to "how much of light i reaches this point"
// (shading/lighting.h, LightVisibility), after Williams 1978, "Casting curved shadows on curved
// surfaces", with Reeves, Salesin and Cook's percentage-closer filtering (SIGGRAPH 1987).
//
// Per shadow-casting light, the scene's triangles are drawn depth-only from the light:
//   directional  one orthographic map over the scene's bounding box, seen along the light
//   spot         one perspective map over the cone (outer cutoff up to 75 degrees), else a cube
//   point        a cube map: six 90-degree perspective maps, one per axis direction, each a few
//                texels wider than 90 degrees so that a filter near a face's border stays on the face
// A map texel keeps the nearest depth along the light's axis as a key that is linear on the map:
// the orthographic distance d itself, or for a perspective map -1/d (1/d of the view depth d is
// linear on the map; negated so that smaller is nearer in both). No division per texel.
//
// A lookup at point p with normal n (ShadowSettings in scene/scene.h):
//   t  = the world size of one map texel at p (constant for a directional light, 2 e d / size
//        for a perspective map of half-extent e = tan(half angle) at depth d)
//   p' = p + normal_offset t n                 (normal offset: slopes facing away from the
//                                               light's axis stop shadowing themselves)
//   lit where depth(p') - bias t <= the map's depth (a constant depth bias, in texels of depth)
//   percentage-closer filtering with a filter x filter grid of bilinear compares, taps one texel
//   apart: the share of lit texels under a tent kernel of filter + 1 texels; filter 0 is one
//   nearest-texel compare (hard edges).
// Points outside a map are lit: a directional map covers every triangle, and a spot map its cone.
// A coarsely tessellated curved surface may still darken a thin band at its terminator, by a code
// value or two: there its facets really do face away from the light while the interpolated normal
// still sees it (the "shadow terminator" problem; Hanika 2021, "Hacking the Shadow Terminator"),
// which the path tracer's shadow rays share. Finer tessellation narrows the band.
#pragma once

#include <span>
#include <vector>

#include "scene/scene.h"
#include "shading/lighting.h"

namespace senca {

class ShadowMaps final : public LightVisibility {
public:
    // Draws the maps of every shadow-casting light (scene.shadows, Light::casts_shadows) from
    // the world-space triangles. Runs on TBB (inside the caller's task arena); the maps do not
    // depend on the thread count. Keeps its buffers for the next build.
    // Cut-outs: triangle t of material scene.materials[material_ids[t]] with an alpha mask casts a
    // shadow only where its surface exists (shading/surface.h, surface_present at each texel
    // centre's texture coordinate, point-sampled; texcoords per vertex, empty for uv (0, 0)).
    // Without material_ids, or for unmasked materials, every triangle is solid.
    void build(const Scene& scene, std::span<const Vec3> positions, std::span<const uint32_t> indices,
               std::span<const Vec2> texcoords = {}, std::span<const uint32_t> material_ids = {});

    // Lays out the views of every shadow-casting light (frames, extents, sizes) without drawing
    // them: their depth stays empty. The GL backend draws the same views on the GPU.
    void plan(const Scene& scene, std::span<const Vec3> positions, bool any_triangles);

    bool casts_shadows(size_t light) const override { return light < lights_.size() && !lights_[light].views.empty(); }
    float visibility(size_t light, const Vec3& p, const Vec3& n) const override;

    // One depth map, as seen from its light.
    struct View {
        Vec3 origin, right, up, forward;  // the light's frame (forward: the map's depth axis)
        bool perspective = false;
        float half_extent = 1;  // perspective: tan of the half field of view; orthographic: half the side
        float near = 0;         // perspective: depths below this are clipped away
        int size = 0;           // texels per side
        std::vector<float> depth;  // row-major depth keys (d, or -1/d), +infinity where no triangle covers the texel
    };
    // The views of light i (empty: it casts no shadows); a cube map's six are +x, -x, +y, -y, +z, -z.
    const std::vector<View>& views(size_t light) const { return lights_[light].views; }

private:
    struct LightMaps {
        std::vector<View> views;
        bool cube = false;
        Vec3 position;
    };
    const View& view_for(const LightMaps& maps, const Vec3& p) const;
    float filtered_compare(const View& view, float s, float t, float key) const;

    std::vector<LightMaps> lights_;
    ShadowSettings settings_;
};

}  // namespace senca
