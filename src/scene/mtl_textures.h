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
// map_d and refl are not drawn yet (a warning names the file). Images are read once per
// path and colour space; one that cannot be decoded is left out with a warning at its MTL line,
// as a missing one is.
void bind_mtl_maps(Material& material, std::vector<std::string>& warnings);

}  // namespace senca
