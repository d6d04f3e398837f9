// MTL texture maps bound to texture nodes: what turns an OBJ material's map_Kd (and the rest)
// into textures both backends draw.
#pragma once

#include <string>
#include <vector>

#include "scene/material.h"

namespace senca {

// Sets material.textures from material.maps, each map an image node (its -s scale, -o offset and
// -clamp as the sampler's transform and wrap, trilinear filtering) that multiplies its constant as
// the MTL format says (Wavefront, "MTL material format"): map_Ka x Ka, map_Kd x Kd, map_Ks x Ks,
// map_Ke x Ke (sRGB colour images), map_Ns x Ns (the -imfchan channel, linear). bump / map_bump
// becomes the bump map (its channel, linear; bump_scale = -bm), norm the normal map (linear),
// disp the displacement (its channel, linear; displacement_scale = -bm, subdivided to
// kMtlDisplacementEdgePixels on screen: scene/displacement.h).
// map_d becomes the opacity (its channel, linear, times d) of a cut-out mask at alpha 0.5
// (Material::alpha_cutoff; a constant d below 1 without a map stays opaque).
// refl (-type sphere: scene/sphere_map.h; six -type cube_right|left|top|bottom|front|back
// statements: scene/cube_map.h, OpenGL's px nx py ny pz nz) becomes the environment the material
// mirrors (Material::reflection_environment), with reflectivity Ks and reflection_mode Add where
// no illum 3 set one (the MTL spec's Ks times the reflection); an unreadable or incomplete map is
// a warning at its MTL line and the material is drawn without it. Images are read once per
// path and colour space; one that cannot be decoded is left out with a warning at its MTL line,
// as a missing one is.
void bind_mtl_maps(Material& material, std::vector<std::string>& warnings);

}  // namespace senca
