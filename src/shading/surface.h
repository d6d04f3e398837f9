// The material at one point of a surface: where the lighting model (raster) and the BSDFs
// (trace) get their parameters, so that textures mean the same in both backends.
#pragma once

#include "scene/material.h"
#include "texture/lookup.h"

namespace senca {

// The material's constants with every textured parameter (Material::textures) replaced by its
// node's value at the point: colours as evaluated (reflectivity clamped to [0, 1], a share),
// shininess, roughness and metallic as the mean of the node's channels, clamped to their ranges
// (roughness and metallic [0, 1], shininess >= 0).
Material material_at(const Material& material, const ShadingPoint& point);
// The same into `parameters`, a copy of `material` made once: only its textured parameters are
// written, so a run of samples of one material copies it once rather than per sample.
void material_at(const Material& material, const ShadingPoint& point, Material& parameters);

// Cut-out transparency (glTF 2.0 section 3.9.4, alphaMode MASK): a material with a cutoff has a
// mask, and its alpha at a point is its opacity node's scalar there (else the constant opacity).
inline bool alpha_masked(const Material& material) { return material.alpha_cutoff >= 0.0f; }
float alpha_at(const Material& material, const ShadingPoint& point);
// Whether the surface of `material` exists at the point: always without a mask, else where
// alpha >= alpha_cutoff. Every backend asks this (the rasterizer's samples, its shadow maps, the
// path tracer's rays), so a cut-out is the same hole everywhere.
bool surface_present(const Material& material, const ShadingPoint& point);

// The surface around a shading point, in world space: the unit shading normal, the unit tangent
// (along increasing u, orthogonal to the normal) with its handedness w (bitangent
// w cross(n, t), MikkTSpace's convention), and the partial derivatives of the position by the
// texture coordinates (dP/du, dP/dv), from the triangle's positions and texture coordinates.
struct SurfaceFrame {
    Vec3 normal;
    Vec3 tangent;
    float handedness = 1.0f;
    Vec3 dp_du, dp_dv;
};

// dP/du and dP/dv of a triangle from its corners' positions and texture coordinates (zero
// vectors when the texture coordinates are degenerate).
void position_derivatives(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec2 uv0, Vec2 uv1, Vec2 uv2, Vec3& dp_du,
                          Vec3& dp_dv);

// The shading normal with the material's normal map and bump map applied (the frame's normal
// when it has neither):
// - normal map: t = 2c - 1 (x, y times normal_scale), n' = normalize(t.x T + t.y B + t.z n),
//   B = w cross(n, T); a map of (0.5, 0.5, 1) leaves n as it is.
// - bump map (Blinn 1978, "Simulation of Wrinkled Surfaces"): the height h = bump_scale x node,
//   its derivatives h_u, h_v by central differences in (u, v) (a step of the lookup's footprint,
//   at least 1e-4; the point's position moves along dP/du, dP/dv with it, so solid textures
//   bump too), and n' = normalize(n + s (h_u (n x dP/dv) + h_v (dP/du x n)) / |dP/du x dP/dv|),
//   s = sign((dP/du x dP/dv) . n) for mirrored texture coordinates. A constant height leaves n.
// The normal map applies first, the bump on top of it.
Vec3 perturbed_normal(const Material& material, const ShadingPoint& point, const SurfaceFrame& frame);

}  // namespace senca
