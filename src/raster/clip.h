// Clipping a triangle against planes in homogeneous clip space (Sutherland-Hodgman).
#pragma once

#include "core/math.h"

namespace senca {

// A vertex of a clipped polygon: its clip-space position and its barycentric coordinates
// with respect to the original triangle, so attributes are interpolated from the original.
struct ClipVertex {
    Vec4 position;
    Vec3 source_bary;
};

// A clip plane: a point p is kept where dot(plane, p) >= 0.
using ClipPlane = Vec4;

constexpr int kMaxClipPlanes = 6;
constexpr int kMaxClipVertices = 3 + kMaxClipPlanes;

// Clips the convex polygon in[0..count) against one plane into out; returns out's size.
// New vertices lie on the plane, interpolated linearly in clip space (where the attributes
// of the original triangle are linear too, so source_bary stays exact).
int clip_polygon(const ClipVertex* in, int count, const ClipPlane& plane, ClipVertex* out);

// Clips triangle (a, b, c) against planes[0..plane_count); the result, a convex polygon of
// up to kMaxClipVertices vertices, goes to out. Returns its vertex count (0 when nothing is left).
int clip_triangle(const Vec4& a, const Vec4& b, const Vec4& c, const ClipPlane* planes, int plane_count,
                  ClipVertex* out);

}  // namespace senca
