// Homogeneous clipping: what survives, and that the source barycentrics stay exact.
#include <gtest/gtest.h>

#include "raster/clip.h"

using namespace senca;

namespace {
const ClipPlane kNear{0, 0, 1, 1};  // z >= -w
const ClipPlane kFar{0, 0, -1, 1};  // z <= w
}  // namespace

TEST(Clip, InsideTriangleIsUnchanged) {
    ClipVertex out[kMaxClipVertices];
    ClipPlane planes[2] = {kNear, kFar};
    int n = clip_triangle({0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, planes, 2, out);
    ASSERT_EQ(n, 3);
    EXPECT_EQ(out[1].position.x, 1.0f);
    EXPECT_EQ(out[1].source_bary.y, 1.0f);
}

TEST(Clip, OneVertexBehindTheNearPlaneGivesAQuad) {
    // Vertex a has z = -3, w = 1: outside z >= -w. The two crossing points are at z = -w.
    Vec4 a{0, 0, -3, 1}, b{1, 0, 0, 1}, c{0, 1, 0, 1};
    ClipVertex out[kMaxClipVertices];
    int n = clip_triangle(a, b, c, &kNear, 1, out);
    ASSERT_EQ(n, 4);
    for (int i = 0; i < n; ++i) {
        const ClipVertex& v = out[i];
        EXPECT_GE(v.position.z + v.position.w, -1e-6f);
        // The barycentrics sum to one and reproduce the clipped position from the original.
        EXPECT_NEAR(v.source_bary.x + v.source_bary.y + v.source_bary.z, 1.0f, 1e-6f);
        Vec4 p = a * v.source_bary.x + b * v.source_bary.y + c * v.source_bary.z;
        EXPECT_NEAR(p.x, v.position.x, 1e-6f);
        EXPECT_NEAR(p.z, v.position.z, 1e-6f);
    }
    // The edge a-b crosses z = -1 at t = 2/3 from a: x = 2/3.
    bool found = false;
    for (int i = 0; i < n; ++i)
        if (std::fabs(out[i].position.x - 2.0f / 3.0f) < 1e-6f && std::fabs(out[i].position.y) < 1e-6f) found = true;
    EXPECT_TRUE(found);
}

TEST(Clip, TriangleBeyondFarPlaneVanishes) {
    ClipVertex out[kMaxClipVertices];
    int n = clip_triangle({0, 0, 2, 1}, {1, 0, 3, 1}, {0, 1, 5, 1}, &kFar, 1, out);
    EXPECT_EQ(n, 0);
}

TEST(Clip, SharedEdgeClipsToTheSamePoint) {
    // Two triangles sharing edge (p, q), listed in opposite directions, get the same crossing.
    Vec4 p{0.3f, 0.1f, -5, 1}, q{0.7f, 0.9f, 0.5f, 1};
    ClipVertex one[kMaxClipVertices], two[kMaxClipVertices];
    int n1 = clip_triangle(p, q, {1, 0, 0, 1}, &kNear, 1, one);
    int n2 = clip_triangle(q, p, {-1, 0, 0, 1}, &kNear, 1, two);
    ASSERT_GE(n1, 3);
    ASSERT_GE(n2, 3);
    // The crossing on edge (p, q) is the on-plane vertex with no weight on the third vertex.
    auto crossing = [](const ClipVertex* v, int n, Vec4& found) {
        for (int i = 0; i < n; ++i)
            if (v[i].source_bary.z == 0.0f && v[i].source_bary.x > 0 && v[i].source_bary.y > 0) {
                found = v[i].position;
                return true;
            }
        return false;
    };
    Vec4 a, b;
    ASSERT_TRUE(crossing(one, n1, a));
    ASSERT_TRUE(crossing(two, n2, b));
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.w, b.w);
}
