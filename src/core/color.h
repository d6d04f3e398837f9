// Linear RGB colour: the unit of light and reflectance throughout senca.
#pragma once

#include "core/math.h"

namespace senca {

// Each channel is a linear intensity (a light) or a reflected proportion (a material),
// the notes' "RGB vrednosti za luči in snov".
using Color = Vec3;

inline Color clamp01(const Color& c) { return {clamp01(c.x), clamp01(c.y), clamp01(c.z)}; }

// The sRGB transfer function (IEC 61966-2-1), linear [0,1] to encoded [0,1].
float linear_to_srgb(float linear);
float srgb_to_linear(float encoded);

}  // namespace senca
