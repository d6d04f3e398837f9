// The Utah teapot: Newell's (1975) 32 bicubic Bezier patches, tessellated into triangles.
//
// The control points and patches are the public-domain data set as it circulates in graphics
// codebases (306 points, 1-based patch indices; checked against two independent copies). It is
// z-up; make_teapot turns it to y-up by (x, y, z) -> (x, z, -y), a proper rotation, so the spout
// points along +x, the handle along -x, the bottom sits on y = 0 and the knob tops out at y = 3.15.
// The data is used unscaled: the body is 4.0 across (radius 2.0 at heights 0.9 to 1.35), the rim
// 3.0, and x runs from -3.0 (handle) to 3.434 (spout tip).
//
// Layout of the result, which the tests rely on: the patches in table order, each as a
// tessellation x tessellation grid of quads cut into two triangles, except that the quads on the
// collapsed pole row of the 8 pole patches (lid knob and bottom) keep only their non-degenerate
// triangle, so there are 32 * 2 n^2 - 8 n triangles. Each patch has its own grid of (n + 1)^2
// vertices, since its texcoords are its own parameters, in row-major order (i along u, j along v)
// after the previous patch's, except the pole vertices that no kept triangle uses. Shared patch
// edges still evaluate to bit-identical positions (see mix), so the surface is watertight.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/primitives.h"

namespace senca {

namespace {

// Control points, z up.
constexpr float kPoints[306][3] = {
    {1.4, 0, 2.4}, {1.4, -0.784, 2.4}, {0.784, -1.4, 2.4}, {0, -1.4, 2.4},
    {1.3375, 0, 2.53125}, {1.3375, -0.749, 2.53125}, {0.749, -1.3375, 2.53125}, {0, -1.3375, 2.53125},
    {1.4375, 0, 2.53125}, {1.4375, -0.805, 2.53125}, {0.805, -1.4375, 2.53125}, {0, -1.4375, 2.53125},
    {1.5, 0, 2.4}, {1.5, -0.84, 2.4}, {0.84, -1.5, 2.4}, {0, -1.5, 2.4},
    {-0.784, -1.4, 2.4}, {-1.4, -0.784, 2.4}, {-1.4, 0, 2.4}, {-0.749, -1.3375, 2.53125},
    {-1.3375, -0.749, 2.53125}, {-1.3375, 0, 2.53125}, {-0.805, -1.4375, 2.53125}, {-1.4375, -0.805, 2.53125},
    {-1.4375, 0, 2.53125}, {-0.84, -1.5, 2.4}, {-1.5, -0.84, 2.4}, {-1.5, 0, 2.4},
    {-1.4, 0.784, 2.4}, {-0.784, 1.4, 2.4}, {0, 1.4, 2.4}, {-1.3375, 0.749, 2.53125},
    {-0.749, 1.3375, 2.53125}, {0, 1.3375, 2.53125}, {-1.4375, 0.805, 2.53125}, {-0.805, 1.4375, 2.53125},
    {0, 1.4375, 2.53125}, {-1.5, 0.84, 2.4}, {-0.84, 1.5, 2.4}, {0, 1.5, 2.4},
    {0.784, 1.4, 2.4}, {1.4, 0.784, 2.4}, {0.749, 1.3375, 2.53125}, {1.3375, 0.749, 2.53125},
    {0.805, 1.4375, 2.53125}, {1.4375, 0.805, 2.53125}, {0.84, 1.5, 2.4}, {1.5, 0.84, 2.4},
    {1.75, 0, 1.875}, {1.75, -0.98, 1.875}, {0.98, -1.75, 1.875}, {0, -1.75, 1.875},
    {2, 0, 1.35}, {2, -1.12, 1.35}, {1.12, -2, 1.35}, {0, -2, 1.35},
    {2, 0, 0.9}, {2, -1.12, 0.9}, {1.12, -2, 0.9}, {0, -2, 0.9},
    {-0.98, -1.75, 1.875}, {-1.75, -0.98, 1.875}, {-1.75, 0, 1.875}, {-1.12, -2, 1.35},
    {-2, -1.12, 1.35}, {-2, 0, 1.35}, {-1.12, -2, 0.9}, {-2, -1.12, 0.9},
    {-2, 0, 0.9}, {-1.75, 0.98, 1.875}, {-0.98, 1.75, 1.875}, {0, 1.75, 1.875},
    {-2, 1.12, 1.35}, {-1.12, 2, 1.35}, {0, 2, 1.35}, {-2, 1.12, 0.9},
    {-1.12, 2, 0.9}, {0, 2, 0.9}, {0.98, 1.75, 1.875}, {1.75, 0.98, 1.875},
    {1.12, 2, 1.35}, {2, 1.12, 1.35}, {1.12, 2, 0.9}, {2, 1.12, 0.9},
    {2, 0, 0.45}, {2, -1.12, 0.45}, {1.12, -2, 0.45}, {0, -2, 0.45},
    {1.5, 0, 0.225}, {1.5, -0.84, 0.225}, {0.84, -1.5, 0.225}, {0, -1.5, 0.225},
    {1.5, 0, 0.15}, {1.5, -0.84, 0.15}, {0.84, -1.5, 0.15}, {0, -1.5, 0.15},
    {-1.12, -2, 0.45}, {-2, -1.12, 0.45}, {-2, 0, 0.45}, {-0.84, -1.5, 0.225},
    {-1.5, -0.84, 0.225}, {-1.5, 0, 0.225}, {-0.84, -1.5, 0.15}, {-1.5, -0.84, 0.15},
    {-1.5, 0, 0.15}, {-2, 1.12, 0.45}, {-1.12, 2, 0.45}, {0, 2, 0.45},
    {-1.5, 0.84, 0.225}, {-0.84, 1.5, 0.225}, {0, 1.5, 0.225}, {-1.5, 0.84, 0.15},
    {-0.84, 1.5, 0.15}, {0, 1.5, 0.15}, {1.12, 2, 0.45}, {2, 1.12, 0.45},
    {0.84, 1.5, 0.225}, {1.5, 0.84, 0.225}, {0.84, 1.5, 0.15}, {1.5, 0.84, 0.15},
    {-1.6, 0, 2.025}, {-1.6, -0.3, 2.025}, {-1.5, -0.3, 2.25}, {-1.5, 0, 2.25},
    {-2.3, 0, 2.025}, {-2.3, -0.3, 2.025}, {-2.5, -0.3, 2.25}, {-2.5, 0, 2.25},
    {-2.7, 0, 2.025}, {-2.7, -0.3, 2.025}, {-3, -0.3, 2.25}, {-3, 0, 2.25},
    {-2.7, 0, 1.8}, {-2.7, -0.3, 1.8}, {-3, -0.3, 1.8}, {-3, 0, 1.8},
    {-1.5, 0.3, 2.25}, {-1.6, 0.3, 2.025}, {-2.5, 0.3, 2.25}, {-2.3, 0.3, 2.025},
    {-3, 0.3, 2.25}, {-2.7, 0.3, 2.025}, {-3, 0.3, 1.8}, {-2.7, 0.3, 1.8},
    {-2.7, 0, 1.575}, {-2.7, -0.3, 1.575}, {-3, -0.3, 1.35}, {-3, 0, 1.35},
    {-2.5, 0, 1.125}, {-2.5, -0.3, 1.125}, {-2.65, -0.3, 0.9375}, {-2.65, 0, 0.9375},
    {-2, -0.3, 0.9}, {-1.9, -0.3, 0.6}, {-1.9, 0, 0.6}, {-3, 0.3, 1.35},
    {-2.7, 0.3, 1.575}, {-2.65, 0.3, 0.9375}, {-2.5, 0.3, 1.125}, {-1.9, 0.3, 0.6},
    {-2, 0.3, 0.9}, {1.7, 0, 1.425}, {1.7, -0.66, 1.425}, {1.7, -0.66, 0.6},
    {1.7, 0, 0.6}, {2.6, 0, 1.425}, {2.6, -0.66, 1.425}, {3.1, -0.66, 0.825},
    {3.1, 0, 0.825}, {2.3, 0, 2.1}, {2.3, -0.25, 2.1}, {2.4, -0.25, 2.025},
    {2.4, 0, 2.025}, {2.7, 0, 2.4}, {2.7, -0.25, 2.4}, {3.3, -0.25, 2.4},
    {3.3, 0, 2.4}, {1.7, 0.66, 0.6}, {1.7, 0.66, 1.425}, {3.1, 0.66, 0.825},
    {2.6, 0.66, 1.425}, {2.4, 0.25, 2.025}, {2.3, 0.25, 2.1}, {3.3, 0.25, 2.4},
    {2.7, 0.25, 2.4}, {2.8, 0, 2.475}, {2.8, -0.25, 2.475}, {3.525, -0.25, 2.49375},
    {3.525, 0, 2.49375}, {2.9, 0, 2.475}, {2.9, -0.15, 2.475}, {3.45, -0.15, 2.5125},
    {3.45, 0, 2.5125}, {2.8, 0, 2.4}, {2.8, -0.15, 2.4}, {3.2, -0.15, 2.4},
    {3.2, 0, 2.4}, {3.525, 0.25, 2.49375}, {2.8, 0.25, 2.475}, {3.45, 0.15, 2.5125},
    {2.9, 0.15, 2.475}, {3.2, 0.15, 2.4}, {2.8, 0.15, 2.4}, {0, 0, 3.15},
    {0, -0.002, 3.15}, {0.002, 0, 3.15}, {0.8, 0, 3.15}, {0.8, -0.45, 3.15},
    {0.45, -0.8, 3.15}, {0, -0.8, 3.15}, {0, 0, 2.85}, {0.2, 0, 2.7},
    {0.2, -0.112, 2.7}, {0.112, -0.2, 2.7}, {0, -0.2, 2.7}, {-0.002, 0, 3.15},
    {-0.45, -0.8, 3.15}, {-0.8, -0.45, 3.15}, {-0.8, 0, 3.15}, {-0.112, -0.2, 2.7},
    {-0.2, -0.112, 2.7}, {-0.2, 0, 2.7}, {0, 0.002, 3.15}, {-0.8, 0.45, 3.15},
    {-0.45, 0.8, 3.15}, {0, 0.8, 3.15}, {-0.2, 0.112, 2.7}, {-0.112, 0.2, 2.7},
    {0, 0.2, 2.7}, {0.45, 0.8, 3.15}, {0.8, 0.45, 3.15}, {0.112, 0.2, 2.7},
    {0.2, 0.112, 2.7}, {0.4, 0, 2.55}, {0.4, -0.224, 2.55}, {0.224, -0.4, 2.55},
    {0, -0.4, 2.55}, {1.3, 0, 2.55}, {1.3, -0.728, 2.55}, {0.728, -1.3, 2.55},
    {0, -1.3, 2.55}, {1.3, 0, 2.4}, {1.3, -0.728, 2.4}, {0.728, -1.3, 2.4},
    {0, -1.3, 2.4}, {-0.224, -0.4, 2.55}, {-0.4, -0.224, 2.55}, {-0.4, 0, 2.55},
    {-0.728, -1.3, 2.55}, {-1.3, -0.728, 2.55}, {-1.3, 0, 2.55}, {-0.728, -1.3, 2.4},
    {-1.3, -0.728, 2.4}, {-1.3, 0, 2.4}, {-0.4, 0.224, 2.55}, {-0.224, 0.4, 2.55},
    {0, 0.4, 2.55}, {-1.3, 0.728, 2.55}, {-0.728, 1.3, 2.55}, {0, 1.3, 2.55},
    {-1.3, 0.728, 2.4}, {-0.728, 1.3, 2.4}, {0, 1.3, 2.4}, {0.224, 0.4, 2.55},
    {0.4, 0.224, 2.55}, {0.728, 1.3, 2.55}, {1.3, 0.728, 2.55}, {0.728, 1.3, 2.4},
    {1.3, 0.728, 2.4}, {0, 0, 0}, {1.5, 0, 0.15}, {1.5, 0.84, 0.15},
    {0.84, 1.5, 0.15}, {0, 1.5, 0.15}, {1.5, 0, 0.075}, {1.5, 0.84, 0.075},
    {0.84, 1.5, 0.075}, {0, 1.5, 0.075}, {1.425, 0, 0}, {1.425, 0.798, 0},
    {0.798, 1.425, 0}, {0, 1.425, 0}, {-0.84, 1.5, 0.15}, {-1.5, 0.84, 0.15},
    {-1.5, 0, 0.15}, {-0.84, 1.5, 0.075}, {-1.5, 0.84, 0.075}, {-1.5, 0, 0.075},
    {-0.798, 1.425, 0}, {-1.425, 0.798, 0}, {-1.425, 0, 0}, {-1.5, -0.84, 0.15},
    {-0.84, -1.5, 0.15}, {0, -1.5, 0.15}, {-1.5, -0.84, 0.075}, {-0.84, -1.5, 0.075},
    {0, -1.5, 0.075}, {-1.425, -0.798, 0}, {-0.798, -1.425, 0}, {0, -1.425, 0},
    {0.84, -1.5, 0.15}, {1.5, -0.84, 0.15}, {0.84, -1.5, 0.075}, {1.5, -0.84, 0.075},
    {0.798, -1.425, 0}, {1.425, -0.798, 0},
};

// Each patch is a 4 x 4 grid of 1-based indices into kPoints, row by row: entry 4 i + j is control
// point (i, j), with i along the patch parameter u and j along v.
constexpr uint16_t kPatches[32][16] = {
    // Rim
    {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16},
    {4, 17, 18, 19, 8, 20, 21, 22, 12, 23, 24, 25, 16, 26, 27, 28},
    {19, 29, 30, 31, 22, 32, 33, 34, 25, 35, 36, 37, 28, 38, 39, 40},
    {31, 41, 42, 1, 34, 43, 44, 5, 37, 45, 46, 9, 40, 47, 48, 13},
    // Body
    {13, 14, 15, 16, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60},
    {16, 26, 27, 28, 52, 61, 62, 63, 56, 64, 65, 66, 60, 67, 68, 69},
    {28, 38, 39, 40, 63, 70, 71, 72, 66, 73, 74, 75, 69, 76, 77, 78},
    {40, 47, 48, 13, 72, 79, 80, 49, 75, 81, 82, 53, 78, 83, 84, 57},
    {57, 58, 59, 60, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96},
    {60, 67, 68, 69, 88, 97, 98, 99, 92, 100, 101, 102, 96, 103, 104, 105},
    {69, 76, 77, 78, 99, 106, 107, 108, 102, 109, 110, 111, 105, 112, 113, 114},
    {78, 83, 84, 57, 108, 115, 116, 85, 111, 117, 118, 89, 114, 119, 120, 93},
    // Handle
    {121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135, 136},
    {124, 137, 138, 121, 128, 139, 140, 125, 132, 141, 142, 129, 136, 143, 144, 133},
    {133, 134, 135, 136, 145, 146, 147, 148, 149, 150, 151, 152, 69, 153, 154, 155},
    {136, 143, 144, 133, 148, 156, 157, 145, 152, 158, 159, 149, 155, 160, 161, 69},
    // Spout
    {162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176, 177},
    {165, 178, 179, 162, 169, 180, 181, 166, 173, 182, 183, 170, 177, 184, 185, 174},
    {174, 175, 176, 177, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197},
    {177, 184, 185, 174, 189, 198, 199, 186, 193, 200, 201, 190, 197, 202, 203, 194},
    // Lid (knob, then the lid proper)
    {204, 204, 204, 204, 207, 208, 209, 210, 211, 211, 211, 211, 212, 213, 214, 215},
    {204, 204, 204, 204, 210, 217, 218, 219, 211, 211, 211, 211, 215, 220, 221, 222},
    {204, 204, 204, 204, 219, 224, 225, 226, 211, 211, 211, 211, 222, 227, 228, 229},
    {204, 204, 204, 204, 226, 230, 231, 207, 211, 211, 211, 211, 229, 232, 233, 212},
    {212, 213, 214, 215, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244, 245},
    {215, 220, 221, 222, 237, 246, 247, 248, 241, 249, 250, 251, 245, 252, 253, 254},
    {222, 227, 228, 229, 248, 255, 256, 257, 251, 258, 259, 260, 254, 261, 262, 263},
    {229, 232, 233, 212, 257, 264, 265, 234, 260, 266, 267, 238, 263, 268, 269, 242},
    // Bottom (a later addition, not in Newell's original)
    {270, 270, 270, 270, 279, 280, 281, 282, 275, 276, 277, 278, 271, 272, 273, 274},
    {270, 270, 270, 270, 282, 289, 290, 291, 278, 286, 287, 288, 274, 283, 284, 285},
    {270, 270, 270, 270, 291, 298, 299, 300, 288, 295, 296, 297, 285, 292, 293, 294},
    {270, 270, 270, 270, 300, 305, 306, 279, 297, 303, 304, 275, 294, 301, 302, 271},
};

// a + t (b - a), evaluated from the nearer end (s = 1 - t, passed in exactly): t = 0 and t = 1 give
// the end points exactly, equal end points give that point exactly, and swapping (a, t) with (b, s)
// gives the same bits. So a patch edge shared by two patches evaluates identically on both, and a
// collapsed row of control points (the lid and bottom poles) evaluates to exactly one point.
Vec3 mix(const Vec3& a, const Vec3& b, float t, float s) {
    if (t < s) return a + (b - a) * t;
    if (s < t) return b + (a - b) * s;
    return (a + b) * 0.5f;
}

struct CurvePoint {
    Vec3 p, d;  // the point and its derivative
};

// Cubic Bezier curve by de Casteljau's algorithm; the derivative is 3 (d1 - d0), the difference of
// the two points of the second-to-last level (e.g. Farin, Curves and Surfaces for CAGD).
CurvePoint bezier(const Vec3 b[4], float t, float s) {
    Vec3 c0 = mix(b[0], b[1], t, s), c1 = mix(b[1], b[2], t, s), c2 = mix(b[2], b[3], t, s);
    Vec3 d0 = mix(c0, c1, t, s), d1 = mix(c1, c2, t, s);
    return {mix(d0, d1, t, s), (d1 - d0) * 3.0f};
}

struct PatchPoint {
    Vec3 p, du, dv;
};

struct Patch {
    Vec3 cp[4][4];  // y-up control points, cp[i][j] as in kPatches

    PatchPoint eval(float u, float su, float v, float sv) const {
        Vec3 rows[4], row_dv[4];
        for (int i = 0; i < 4; ++i) {
            CurvePoint c = bezier(cp[i], v, sv);
            rows[i] = c.p;
            row_dv[i] = c.d;
        }
        CurvePoint along_u = bezier(rows, u, su);
        return {along_u.p, along_u.d, bezier(row_dv, u, su).p};
    }

    // The outward unit normal. In this data set dP/du x dP/dv points into the teapot on every one of
    // the 32 patches (the bottom and rim included; primitives_test checks the winding numbers), so
    // the outward normal is dP/dv x dP/du. Where that vanishes (the collapsed pole rows of the knob
    // and the bottom, where dP/dv = 0) the normal is taken a little way into the patch; at a pole on
    // the axis of revolution it is exactly +-y by symmetry.
    Vec3 normal(float u, float su, float v, float sv) const {
        PatchPoint at = eval(u, su, v, sv);
        Vec3 n = cross(at.dv, at.du);
        if (!degenerate(n, at)) return normalize(n);
        for (float step : {1e-3f, 1e-2f, 1e-1f}) {
            // Move off the edge whose derivative vanished: u when dP/dv is zero (a collapsed row), v when dP/du is.
            float u2 = u, v2 = v;
            if (length(at.dv) <= length(at.du)) u2 = u < 0.5f ? u + step : u - step;
            if (length(at.du) <= length(at.dv)) v2 = v < 0.5f ? v + step : v - step;
            PatchPoint near = eval(u2, 1.0f - u2, v2, 1.0f - v2);
            Vec3 m = cross(near.dv, near.du);
            if (degenerate(m, near)) continue;
            m = normalize(m);
            if (at.p.x == 0.0f && at.p.z == 0.0f) return {0.0f, m.y < 0.0f ? -1.0f : 1.0f, 0.0f};
            return m;
        }
        return {0.0f, 1.0f, 0.0f};  // never reached on this data; keeps the contract of a unit normal
    }

    static bool degenerate(const Vec3& n, const PatchPoint& at) {
        return !(length(n) > 1e-6f * length(at.du) * length(at.dv)) || length(n) < 1e-12f;
    }
};

Patch load_patch(int index) {
    Patch p;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const float* c = kPoints[kPatches[index][4 * i + j] - 1];
            p.cp[i][j] = Vec3(c[0], c[2], 0.0f - c[1]);  // z-up to y-up (0 - y keeps +0 as +0)
        }
    return p;
}

// A patch point's texcoord: its parameters (s, t) = (1 - v, 1 - u), [0, 1]^2 per patch. In this data
// v runs around the teapot and u down its profile, and dP/dv x dP/du is outward, so (1 - v, 1 - u)
// keeps the texture unmirrored and on the rim, body and lid puts s to the right and t up, seen
// from outside (primitives_test checks the tangent frames). The complements are exact (computed
// from the integers), so t = 1 - u is as exact as u.
// su = 1 - u and sv = 1 - v as make_teapot computes them.
Vec2 patch_texcoord(float su, float sv) { return {sv, su}; }

// The smallest agreement between a triangle's geometric normal and its three vertex normals;
// -2 for a triangle with two vertices at one position (it is dropped).
float agreement(const Mesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
    const Vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
    if (pa == pb || pb == pc || pa == pc) return -2.0f;
    Vec3 g = normalize(cross(pb - pa, pc - pa));
    return std::min({dot(g, mesh.normals[a]), dot(g, mesh.normals[b]), dot(g, mesh.normals[c])});
}

// Removes the vertices no triangle uses, keeping the others in order: on a pole row only one
// triangle per quad is kept, and it uses one of the quad's two pole vertices, so some pole
// vertices are left over (a renderer lights every vertex with its triangle's material).
void drop_unused_vertices(Mesh& mesh) {
    std::vector<uint32_t> new_index(mesh.vertex_count(), 0);
    for (uint32_t i : mesh.indices) new_index[i] = 1;
    uint32_t kept = 0;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (!new_index[v]) continue;
        new_index[v] = kept;
        mesh.positions[kept] = mesh.positions[v];
        mesh.normals[kept] = mesh.normals[v];
        mesh.texcoords[kept] = mesh.texcoords[v];
        ++kept;
    }
    for (uint32_t& i : mesh.indices) i = new_index[i];
    mesh.positions.resize(kept);
    mesh.normals.resize(kept);
    mesh.texcoords.resize(kept);
}

void add_triangle(Mesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
    const Vec3 &pa = mesh.positions[a], &pb = mesh.positions[b], &pc = mesh.positions[c];
    if (pa == pb || pb == pc || pa == pc) return;  // the pole row's zero-area half of a quad
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
    mesh.material_ids.push_back(0);
}

}  // namespace

Mesh make_teapot(int tessellation) {
    if (tessellation < 1 || tessellation > 64)
        throw std::invalid_argument("teapot: tessellation must be in [1, 64], got " + std::to_string(tessellation));
    const int n = tessellation;

    Mesh mesh;
    std::vector<uint32_t> grid(static_cast<size_t>(n + 1) * (n + 1));
    for (int index = 0; index < 32; ++index) {
        const Patch patch = load_patch(index);
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                // Parameters from the integers, with 1 - t computed exactly, so neighbours agree bit for bit.
                float u = static_cast<float>(i) / n, su = static_cast<float>(n - i) / n;
                float v = static_cast<float>(j) / n, sv = static_cast<float>(n - j) / n;
                grid[i * (n + 1) + j] = static_cast<uint32_t>(mesh.positions.size());
                mesh.positions.push_back(patch.eval(u, su, v, sv).p);
                mesh.normals.push_back(patch.normal(u, su, v, sv));
                mesh.texcoords.push_back(patch_texcoord(su, sv));
            }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                uint32_t a = grid[i * (n + 1) + j], b = grid[(i + 1) * (n + 1) + j];
                uint32_t c = grid[(i + 1) * (n + 1) + j + 1], d = grid[i * (n + 1) + j + 1];
                // Outward is dP/dv x dP/du, so a -> d (+v) before a -> b (+u). Of the two diagonals take
                // the one whose triangles agree better with the vertex normals: on coarse grids a
                // strongly curved quad (the rim's and the spout's rolled lips) can otherwise produce a
                // triangle facing against its own normals.
                float first = std::min(agreement(mesh, a, c, b), agreement(mesh, a, d, c));
                float second = std::min(agreement(mesh, a, d, b), agreement(mesh, b, d, c));
                // On a pole row one triangle of either pair is dropped; the one left is what counts.
                if (first == -2.0f) first = std::max(agreement(mesh, a, c, b), agreement(mesh, a, d, c));
                if (second == -2.0f) second = std::max(agreement(mesh, a, d, b), agreement(mesh, b, d, c));
                if (second > first + 1e-6f) {
                    add_triangle(mesh, a, d, b);
                    add_triangle(mesh, b, d, c);
                } else {
                    add_triangle(mesh, a, c, b);
                    add_triangle(mesh, a, d, c);
                }
            }
    }
    drop_unused_vertices(mesh);
    return mesh;
}

}  // namespace senca
