#include "raster/vertex_stage.h"

#include <tbb/blocked_range.h>

#include "core/parallel.h"
#include "raster/shade.h"

namespace senca::raster {

namespace {

// A block of kLanes vertices on SIMD lanes (a short last block repeats its last vertex on
// the spare lanes and keeps only its own): clip position, outcode, screen position.
void process_vertex_block(const Frame& frame, size_t block, VertexBuffers& out, LitColors& lit) {
    const std::span<const Vec3> positions = frame.mesh.positions;
    const size_t v_begin = block * kLanes, v_end = std::min(frame.vertex_count, v_begin + kLanes);
    const int count = int(v_end - v_begin);
    static_assert(sizeof(Vec3) == 3 * sizeof(float) && sizeof(Vec4) == 4 * sizeof(float));
    static_assert(sizeof(ScreenVertex) == 4 * sizeof(float));
    const bool whole = count == kLanes;
    Vec3Of<FloatLanes> p;
    if (whole) {
        p = load_interleaved3(&positions[v_begin].x);
    } else {
        for (int i = 0; i < kLanes; ++i) {
            const Vec3& pi = positions[v_begin + size_t(std::min(i, count - 1))];
            p.x[i] = pi.x, p.y[i] = pi.y, p.z[i] = pi.z;
        }
    }
    // view_projection * (p, 1), the terms in Mat4 * Vec4's order.
    const Mat4& m = frame.view_projection;
    FloatLanes c[4];
    for (int row = 0; row < 4; ++row) c[row] = m.m[row][0] * p.x + m.m[row][1] * p.y + m.m[row][2] * p.z + m.m[row][3];
    const FloatLanes &x = c[0], &y = c[1], &z = c[2], &w = c[3];
    auto bit = [](MaskLanes outside, uint8_t plane) { return outside & int32_t(plane); };
    const MaskLanes code = bit(x < -w, kLeft) | bit(x > w, kRight) | bit(y < -w, kBottom) | bit(y > w, kTop) |
                           bit(z < -w, kNear) | bit(z > w, kFar);
    auto abs = [](FloatLanes a) { return a < 0.0f ? -a : a; };
    const MaskLanes outside_band = (abs(x) > frame.guard_x * w) | (abs(y) > frame.guard_y * w);
    const MaskLanes needs_clip = ((code & int32_t(kNear | kFar)) != 0) | outside_band | ~(w > 0.0f);
    MaskLanes screen_x, screen_y;
    FloatLanes depth, inv_w;
    project_of(frame, x, y, z, w, screen_x, screen_y, depth, inv_w);
    const MaskLanes outcode = code | (needs_clip & kNeedsClip);
    bool any_needs_clip = false;
    if (whole) {
        // The lanes' low bytes, stored at once (the compiler's narrowing packs).
        typedef uint8_t ByteLanes __attribute__((vector_size(kLanes)));
        const ByteLanes bytes = __builtin_convertvector(outcode, ByteLanes);
        __builtin_memcpy(&out.outcode[v_begin], &bytes, sizeof bytes);
        any_needs_clip = !all_lanes(needs_clip == 0);
    } else {
        for (int i = 0; i < count; ++i) {
            any_needs_clip = any_needs_clip || needs_clip[i];
            out.outcode[v_begin + size_t(i)] = uint8_t(outcode[i]);
        }
    }
    // The screen position is meaningless where the vertex needs clipping: its triangles
    // never read it.
    if (whole) {
        store_interleaved4(x, y, z, w, &out.clip[v_begin]);
        store_interleaved4(FloatLanes(screen_x), FloatLanes(screen_y), depth, inv_w, &out.screen[v_begin]);
    } else {
        for (int i = 0; i < count; ++i) {
            out.clip[v_begin + size_t(i)] = Vec4{x[i], y[i], z[i], w[i]};
            out.screen[v_begin + size_t(i)] = ScreenVertex{screen_x[i], screen_y[i], depth[i], inv_w[i]};
        }
    }
    if (any_needs_clip) out.any_needs_clip.store(true, std::memory_order_relaxed);
    if (frame.method == ShadingMethod::Gouraud) light_vertices(frame, v_begin, v_end, p, lit);
}

}  // namespace

void run_vertex_stage(const Frame& frame, VertexBuffers& vertices, LitColors& lit) {
    vertices.clip.resize(frame.vertex_count);
    vertices.screen.resize(frame.vertex_count);
    vertices.outcode.resize(frame.vertex_count + 3);  // gather_bytes reads up to 3 bytes past a vertex's
    vertices.any_needs_clip.store(false, std::memory_order_relaxed);
    if (frame.method == ShadingMethod::Gouraud)
        for (int side = 0; side < frame.sides; ++side) {
            lit.vertex_color[side].resize(frame.vertex_count);
            if (frame.passes) lit.vertex_terms[side].resize(frame.vertex_count);
        }
    // Vertices go in blocks of kLanes at fixed offsets, so whether a vertex is lit in a
    // block or alone does not depend on how the work was split (the results are equal anyway).
    const size_t vertex_blocks = (frame.vertex_count + kLanes - 1) / kLanes;
    parallel::parallel_for(tbb::blocked_range<size_t>(0, vertex_blocks, 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t block = r.begin(); block != r.end(); ++block) process_vertex_block(frame, block, vertices, lit);
    });
}

}  // namespace senca::raster
