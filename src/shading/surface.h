// The material at one point of a surface: where the lighting model (raster) and the BSDFs
// (trace) get their parameters, so that textures mean the same in both backends.
#pragma once

#include "scene/material.h"
#include "scene/mesh.h"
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

// ---- The shading point of a triangle, for both backends ----
// (pbrt-v4's Triangle::InteractionFromIntersection: what a triangle is at barycentric weights.)
// Inline, so that each backend's build flags (the rasterizer's stages are built without fused
// multiply-adds) decide its arithmetic as they did for the copies these replace.

// A vertex attribute at weights w of the triangle's vertices: a0 w.x + a1 w.y + a2 w.z.
template <class T>
inline T barycentric(const T& a0, const T& a1, const T& a2, const Vec3& w) {
    return a0 * w.x + a1 * w.y + a2 * w.z;
}

// The vertex arrays of a triangle mesh: a Mesh's, or a backend's copy of them. normals,
// texcoords and tangents may be null (the mesh has none).
struct TriangleMeshView {
    const Vec3* positions;
    const Vec3* normals;
    const Vec2* texcoords;
    const Vec4* tangents;
};

inline TriangleMeshView view_of(const Mesh& mesh) {
    return {mesh.positions.data(), mesh.has_normals() ? mesh.normals.data() : nullptr,
            mesh.has_texcoords() ? mesh.texcoords.data() : nullptr, mesh.has_tangents() ? mesh.tangents.data() : nullptr};
}

// The vertex colour (scene/mesh.h colors) at weights w of the triangle with vertices tri: the
// ShadingPoint's vertex_color in every backend; white where there are none (colors null).
inline Color vertex_color_at(const Color* colors, const uint32_t tri[3], const Vec3& w) {
    return colors ? barycentric(colors[tri[0]], colors[tri[1]], colors[tri[2]], w) : Color(1.0f);
}

// What the triangle with vertices tri is at weights w: the position, the interpolated vertex
// normal made unit (the zero vector without normals, and where they cancel), and the texture
// coordinate ((0, 0) without texcoords).
struct TrianglePoint {
    Vec3 position;
    Vec3 normal;
    Vec2 uv;
};
inline TrianglePoint triangle_point(const TriangleMeshView& mesh, const uint32_t tri[3], const Vec3& w) {
    TrianglePoint point;
    point.position = barycentric(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]], w);
    point.normal = mesh.normals ? normalize(barycentric(mesh.normals[tri[0]], mesh.normals[tri[1]], mesh.normals[tri[2]], w))
                                : Vec3{};
    point.uv = mesh.texcoords ? barycentric(mesh.texcoords[tri[0]], mesh.texcoords[tri[1]], mesh.texcoords[tri[2]], w)
                              : Vec2{0, 0};
    return point;
}

// The frame normal and bump maps tilt shading normal n in at weights w of triangle tri (which
// has texture coordinates): dP/du, dP/dv of the triangle, the handedness of vertex 0's tangent,
// and in `tangent` the tangent still to be made orthogonal to n: the interpolated mesh tangent,
// or dP/du without tangents.
inline SurfaceFrame triangle_frame(const TriangleMeshView& mesh, const uint32_t tri[3], const Vec3& w, const Vec3& n,
                                   Vec3& tangent) {
    const Vec3* p = mesh.positions;
    const Vec2* tc = mesh.texcoords;
    SurfaceFrame frame;
    frame.normal = n;
    position_derivatives(p[tri[0]], p[tri[1]], p[tri[2]], tc[tri[0]], tc[tri[1]], tc[tri[2]], frame.dp_du, frame.dp_dv);
    tangent = frame.dp_du;
    if (mesh.tangents) {
        const Vec4 &t0 = mesh.tangents[tri[0]], &t1 = mesh.tangents[tri[1]], &t2 = mesh.tangents[tri[2]];
        tangent = barycentric(Vec3{t0.x, t0.y, t0.z}, Vec3{t1.x, t1.y, t1.z}, Vec3{t2.x, t2.y, t2.z}, w);
        frame.handedness = t0.w < 0 ? -1.0f : 1.0f;
    }
    return frame;
}

// The shading normal frame.normal tilted by the material's normal and bump maps, with the
// tangent made orthogonal to it first (Gram-Schmidt); frame.normal where no tangent is left.
inline Vec3 tilted_normal(const Material& material, const ShadingPoint& point, SurfaceFrame frame, const Vec3& tangent) {
    const Vec3 t = tangent - frame.normal * dot(tangent, frame.normal);
    if (!(length(t) > 0)) return frame.normal;
    frame.tangent = normalize(t);
    return perturbed_normal(material, point, frame);
}

}  // namespace senca
