// The GLSL 4.50 side of senca's shading: the lighting model (shading/lighting.h), the reflectance
// formulas (shading/reflectance.h) and fog (shading/fog.h) written a second time, for the GPU.
// They are tested against the C++ functions (tests/gl_backend_test.cpp); a change to a formula
// there is a change here. What can be computed once per material or light on the CPU (the
// microfacet parameters, Oren-Nayar's coefficients, the spot's cosine and penumbra ramp) is,
// by the C++ functions, and uploaded: only the per-point arithmetic has two copies.
//
// The programs of the GL backend (gl/gl_renderer.h) are assembled from these chunks and a
// variant's #defines (gl/gl_programs.h).
#pragma once

#include <string_view>

namespace senca::gl {

// The buffers and uniforms every program declares: the lights and materials as storage buffers
// (any number of lights, not OpenGL's 8) and the lighting model's settings.
extern const std::string_view kGlslDeclarations;
// senca_power, the reflectance functions, senca_evaluate (the lighting terms at a point) and
// senca_finish (their sum, clamped in the classic mode).
extern const std::string_view kGlslLighting;
// senca_fog_factor and senca_apply_fog.
extern const std::string_view kGlslFog;
// senca_visibility: the shadow maps' answer (raster/shadow_maps.h ShadowMaps::visibility), from
// the maps the GL backend draws of the same views (gl/gl_shadows.h).
extern const std::string_view kGlslShadows;
// The depth pass of one shadow map view: the map's depth key (d, or -1/d) per texel.
extern const std::string_view kGlslShadowDepthVertex;
extern const std::string_view kGlslShadowDepthFragment;

// Binding points of the storage buffers.
inline constexpr int kLightBufferBinding = 0;
inline constexpr int kMaterialBufferBinding = 1;
inline constexpr int kShadowViewBufferBinding = 7;
// The texture unit of the shadow maps (a 2-D array, one layer per view).
inline constexpr int kShadowMapUnit = 8;

// The bsdf codes of SencaMaterial (GpuMaterial::diffuse.w), one per family of formulas.
enum class GlslBsdf : int { Classic = 0, Lambert = 1, OrenNayar = 2, Phong = 3, Microfacet = 4 };

}  // namespace senca::gl
