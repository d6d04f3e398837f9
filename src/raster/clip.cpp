#include "raster/clip.h"

namespace senca {

int clip_polygon(const ClipVertex* in, int count, const ClipPlane& plane, ClipVertex* out) {
    int n = 0;
    for (int i = 0; i < count; ++i) {
        const ClipVertex& cur = in[i];
        const ClipVertex& next = in[(i + 1) % count];
        float d_cur = dot(plane, cur.position);
        float d_next = dot(plane, next.position);
        if (d_cur >= 0) out[n++] = cur;
        if ((d_cur >= 0) != (d_next >= 0)) {
            // The edge crosses the plane: t where the signed distance is zero. Computing t
            // always from the inside vertex makes a shared edge clip to the same point
            // from both of its triangles (no cracks).
            bool cur_inside = d_cur >= 0;
            const ClipVertex& inside = cur_inside ? cur : next;
            const ClipVertex& outside = cur_inside ? next : cur;
            float d_in = cur_inside ? d_cur : d_next, d_out = cur_inside ? d_next : d_cur;
            float t = d_in / (d_in - d_out);
            out[n++] = {inside.position + (outside.position - inside.position) * t,
                        lerp(inside.source_bary, outside.source_bary, t)};
        }
    }
    return n;
}

int clip_triangle(const Vec4& a, const Vec4& b, const Vec4& c, const ClipPlane* planes, int plane_count,
                  ClipVertex* out) {
    ClipVertex buffer[2][kMaxClipVertices];
    buffer[0][0] = {a, {1, 0, 0}};
    buffer[0][1] = {b, {0, 1, 0}};
    buffer[0][2] = {c, {0, 0, 1}};
    int count = 3, current = 0;
    for (int p = 0; p < plane_count && count > 0; ++p) {
        count = clip_polygon(buffer[current], count, planes[p], buffer[1 - current]);
        current = 1 - current;
    }
    for (int i = 0; i < count; ++i) out[i] = buffer[current][i];
    return count;
}

}  // namespace senca
