// Exposure and tone mapping: linear radiance to displayable [0, 1] values for 8-bit images.
//
// A pixel is first scaled by its exposure, c * 2^EV (EV in photographic stops), then mapped by
// one of these operators, then encoded (sRGB or linear) by the image writer. EXR files keep
// the linear radiance and are never tone mapped.
//
//   clamp           min(max(c, 0), 1) per channel: senca's behaviour without a tone map.
//   reinhard        Reinhard, Stark, Shirley, Ferwerda, "Photographic Tone Reproduction for
//                   Digital Images", SIGGRAPH 2002, eq. 3: L_d = L / (1 + L), applied to the
//                   luminance L = 0.2126 R + 0.7152 G + 0.0722 B (Rec. 709 primaries), the
//                   colour scaled by L_d / L so its channel ratios (its hue and saturation) are
//                   kept; a saturated colour may then exceed 1 in a channel and is clipped.
//   reinhard-white  the same paper's eq. 4, L_d = L (1 + L / L_white^2) / (1 + L): luminance
//                   L_white and above maps to 1. L_white is the image's largest luminance
//                   after exposure, the paper's default ("set to the maximum luminance").
//   aces            Narkowicz, "ACES Filmic Tone Mapping Curve" (2015), a rational fit of the
//                   ACES reference rendering and output transforms, per channel:
//                   f(x) = x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), clipped to [0, 1].
//                   (Narkowicz scales the input by 0.6 first to match the ACES exposure;
//                   senca leaves that to --exposure: -0.737 EV is x 0.6.)
//   filmic          Hable, "Uncharted 2: HDR Lighting", GDC 2010 (and his blog "Filmic
//                   Tonemapping Operators", 2010), per channel:
//                   f(x) = (x (A x + C B) + D E) / (x (A x + B) + D F) - E / F,
//                   A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30,
//                   out = f(2 x) / f(W) with his exposure bias 2 and linear white W = 11.2.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/color.h"
#include "core/image.h"

namespace senca {

enum class ToneMapOperator { Clamp, Reinhard, ReinhardWhite, Aces, Filmic };

// The operators' names as the command line and scene files spell them, in enum order.
std::span<const std::string_view> tone_map_names();
std::string_view tone_map_name(ToneMapOperator op);
// The operator of a name (exact, lower case); nullopt if none.
std::optional<ToneMapOperator> tone_map_from_name(std::string_view name);

struct ToneMapping {
    float exposure = 0.0f;  // stops: the image is scaled by 2^exposure first
    ToneMapOperator op = ToneMapOperator::Clamp;
    // Whether the mapping leaves an 8-bit encoding exactly as it is without one.
    bool is_identity() const { return exposure == 0.0f && op == ToneMapOperator::Clamp; }
};

// Rec. 709 relative luminance of a linear colour.
inline float luminance(const Color& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// One colour through an operator, exposure already applied. white_luminance is L_white of
// reinhard-white (unused by the others). Negative channels count as 0; the result is in [0, 1].
Color tone_map(const Color& c, ToneMapOperator op, float white_luminance = 1.0f);

// The whole image: exposure, then the operator (reinhard-white takes L_white from the exposed
// image). The identity mapping returns the image unchanged, bit for bit.
Image apply_tone_mapping(const Image& image, const ToneMapping& mapping);

}  // namespace senca
