// Texture coordinates for meshes that have none: planar, spherical and cylindrical projections.
#pragma once

#include "scene/mesh.h"

namespace senca {

enum class TexcoordProjection { Planar, Spherical, Cylindrical };

// The frame of a projection along coordinate axis `axis` (0 = x, 1 = y, 2 = z). Seen from the
// +axis side, u runs along `right` and v along `up`; right x up = +axis, so a projected image
// reads the right way round (not mirrored) on a surface facing +axis. Around the axis the
// longitude starts at `zero` and grows by a right-handed turn about the axis, toward
// cross(axis, zero).
//   axis x: right -z, up +y, zero +y      axis y: right +x, up -z, zero +x
//   axis z: right +x, up +y, zero +x
struct ProjectionFrame {
    Vec3 axis, right, up, zero;
};
ProjectionFrame projection_frame(int axis);

// Longitude and latitude of a direction d (not zero) about the axis, as texture coordinates:
//   u = atan2(d . cross(axis, zero), d . zero) / (2 pi), wrapped into [0, 1),
//   v = 1 - acos(d . axis / |d|) / pi   (1 at the +axis pole, 0.5 on the equator, 0 at the -axis pole).
// On a sphere this is the equirectangular layout; u grows to the right seen from outside.
Vec2 spherical_texcoord(const Vec3& d, int axis);

// Gives the mesh texture coordinates by projection about the bounds (normally the mesh's own, in
// object space), replacing any it had; every triangle is then textured.
//  - planar: u = 0.5 + (p - c) . right / L, v = 0.5 + (p - c) . up / L, c the bounds centre and L
//    the larger of the bounds' two extents across the axis, so the bounds' longer side spans
//    [0, 1] and texels stay square.
//  - spherical: spherical_texcoord(p - c).
//  - cylindrical: u as spherical; v = (p - lo) . axis / extent along the axis, 0 at the bottom
//    of the bounds and 1 at the top.
// Spherical and cylindrical projections wrap in u. A triangle that would span the seam (u
// values more than 0.5 apart) gets copies of its vertices on the small side with u + 1, so it
// interpolates across u = 1 rather than back over the whole image; a vertex on the axis (a pole,
// where longitude is undefined) gets a copy per distinct u, the mean u of the triangle's other
// corners. So no triangle's u range exceeds 0.5 and texcoords lie in [0, 1.5].
void project_texcoords(Mesh& mesh, TexcoordProjection projection, int axis, const Bounds& bounds);
inline void project_texcoords(Mesh& mesh, TexcoordProjection projection, int axis) {
    project_texcoords(mesh, projection, axis, mesh_bounds(mesh));
}

// Texcoords times scale, per component: a scale of 4 repeats a wrapping texture four times.
void scale_texcoords(Mesh& mesh, float scale_u, float scale_v);

// The seam and pole repair of project_texcoords, for a mesh whose texcoords wrap in u with
// period 1 (u in [0, 1)): is_pole[v] marks vertices whose u is undefined.
void fix_texcoord_seam(Mesh& mesh, const std::vector<bool>& is_pole);

}  // namespace senca
