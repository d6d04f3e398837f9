// Where a texture is looked up: the coordinates of a shading point and the footprint of its pixel.
#pragma once

#include "core/math.h"

namespace senca {

// A 2-D lookup: texture coordinates and their screen-space derivatives (per pixel step in x
// and in y), from which the footprint, and so the filter width or the mip level, follows.
// Zero derivatives mean a point sample (no filtering beyond the magnification filter).
struct TextureLookup {
    Vec2 uv;
    Vec2 duv_dx, duv_dy;
};

// Everything a texture node may depend on: the 2-D lookup for image and procedural 2-D
// textures, and for solid textures the object-space position with the width of the pixel's
// footprint there (object_footprint, in object-space units; 0 is a point sample), and the
// mesh's vertex colour there (scene/mesh.h colors), interpolated as the texture coordinate is:
// white where the mesh has none.
struct ShadingPoint {
    TextureLookup lookup;
    Vec3 object_position;
    float object_footprint = 0.0f;
    Vec3 vertex_color{1.0f, 1.0f, 1.0f};
};

}  // namespace senca
