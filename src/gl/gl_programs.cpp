#include "gl/gl_programs.h"

#include <epoxy/gl.h>

#include "core/error.h"
#include "gl/glsl_library.h"
#include "gl/gpu_scene.h"

namespace senca::gl {

namespace {

// The mesh as storage buffers (gl_renderer.cpp binds them): what screen-linear weights and the
// texture footprint read of a fragment's triangle, found by gl_PrimitiveID.
constexpr const char* kMeshBuffers = R"glsl(
layout(std430, binding = 4) readonly buffer SencaIndices { uint senca_indices[]; };
layout(std430, binding = 5) readonly buffer SencaPositions { float senca_positions[]; };
layout(std430, binding = 6) readonly buffer SencaNormals { float senca_normals[]; };
layout(std430, binding = 11) readonly buffer SencaTexcoords { float senca_texcoords[]; };
layout(std430, binding = 12) readonly buffer SencaTriangleTexcoords { uint senca_triangle_textured[]; };
layout(std430, binding = 14) readonly buffer SencaColors { float senca_colors[]; };
uniform int u_first_triangle;  // this draw's first triangle in the index buffer

uint senca_vertex_index(int triangle, int i) { return senca_indices[3 * triangle + i]; }
vec3 senca_position_of(uint v) { return vec3(senca_positions[3 * v], senca_positions[3 * v + 1], senca_positions[3 * v + 2]); }
vec3 senca_normal_of(uint v) { return vec3(senca_normals[3 * v], senca_normals[3 * v + 1], senca_normals[3 * v + 2]); }
vec2 senca_texcoord_of(uint v) { return vec2(senca_texcoords[2 * v], senca_texcoords[2 * v + 1]); }
vec3 senca_color_of(uint v) { return vec3(senca_colors[3 * v], senca_colors[3 * v + 1], senca_colors[3 * v + 2]); }
)glsl";

// Shading points of textured materials (texture/lookup.h ShadingPoint), as the rasterizer makes
// them: at a vertex (Gouraud) or one point of a triangle (flat), a point sample with no footprint;
// at a fragment (Phong), the uv and its derivatives per pixel from the triangle's own screen
// positions and 1/w (raster/rasterizer.cpp textured_point), the object footprint the longer of the
// position's two derivatives. The vertex colour is the vertex's, the flat point's (the centroid's
// mean or the provoking vertex's) or the fragment's interpolated one (white: the mesh has none).
constexpr const char* kShadingPoints = R"glsl(
SencaShadingPoint senca_point_sample(vec2 uv, vec3 position) {
    SencaShadingPoint p;
    p.uv = uv;
    p.duv_dx = vec2(0.0);
    p.duv_dy = vec2(0.0);
    p.object_position = position;
    p.object_footprint = 0.0;
    p.vertex_color = vec3(1.0);
    return p;
}
SencaShadingPoint senca_colored(SencaShadingPoint p, vec3 vertex_color) {
    p.vertex_color = vertex_color;
    return p;
}
)glsl";

// The frame a normal or bump map tilts the normal in (raster/rasterizer.cpp mapped_normal, the
// path tracer's too): dP/du and dP/dv of the mesh triangle (shading/surface.h
// position_derivatives), the tangent the mesh's interpolated one (or dP/du) made orthogonal to n;
// the normal unchanged where that leaves no tangent. lambda: the weights of the triangle's vertices.
constexpr const char* kMappedNormal = R"glsl(
layout(std430, binding = 13) readonly buffer SencaTangents { vec4 senca_tangents[]; };
uniform bool u_has_tangents;
uniform bool u_has_vertex_frames;  // Gouraud: the vertices' mean dP/du, dP/dv are there

vec3 senca_mapped_normal(SencaShadingPoint p, vec3 n, vec3 lambda, int triangle) {
    uint v0 = senca_vertex_index(triangle, 0), v1 = senca_vertex_index(triangle, 1), v2 = senca_vertex_index(triangle, 2);
    vec3 p0 = senca_position_of(v0), e1 = senca_position_of(v1) - p0, e2 = senca_position_of(v2) - p0;
    vec2 t0 = senca_texcoord_of(v0), t1 = senca_texcoord_of(v1), t2 = senca_texcoord_of(v2);
    float du1 = t1.x - t0.x, dv1 = t1.y - t0.y, du2 = t2.x - t0.x, dv2 = t2.y - t0.y;
    float det = du1 * dv2 - du2 * dv1;
    vec3 dp_du = vec3(0.0), dp_dv = vec3(0.0);
    if (abs(det) > 1e-20 && !isinf(det)) {
        float inv = 1.0 / det;
        dp_du = (e1 * dv2 - e2 * dv1) * inv;
        dp_dv = (e2 * du1 - e1 * du2) * inv;
    }
    vec3 tangent = dp_du;
    float handedness = 1.0;
    if (u_has_tangents) {
        vec4 a = senca_tangents[v0], b = senca_tangents[v1], c = senca_tangents[v2];
        tangent = a.xyz * lambda.x + b.xyz * lambda.y + c.xyz * lambda.z;
        handedness = a.w < 0.0 ? -1.0 : 1.0;
    }
    tangent = tangent - n * dot(tangent, n);
    if (!(length(tangent) > 0.0)) return n;
    return senca_perturbed_normal(p, n, normalize(tangent), handedness, dp_du, dp_dv);
}

// Gouraud's maps at a vertex, in the vertex's own frame (raster: vertex_mapped_normal): the mean
// dP/du, dP/dv of its triangles and its tangent (or dP/du) made orthogonal to n; the normal
// unchanged where that frame is degenerate. Read from the vertex attributes in the vertex shader
// and from these buffers where a fragment evaluates its triangle's vertices again.
layout(std430, binding = 15) readonly buffer SencaDpDu { float senca_dp_du[]; };
layout(std430, binding = 16) readonly buffer SencaDpDv { float senca_dp_dv[]; };
vec3 senca_dp_du_of(uint v) { return vec3(senca_dp_du[3 * v], senca_dp_du[3 * v + 1], senca_dp_du[3 * v + 2]); }
vec3 senca_dp_dv_of(uint v) { return vec3(senca_dp_dv[3 * v], senca_dp_dv[3 * v + 1], senca_dp_dv[3 * v + 2]); }

vec3 senca_vertex_mapped_normal(SencaShadingPoint p, vec3 n, vec3 dp_du, vec3 dp_dv, vec4 vertex_tangent) {
    if (!(u_has_vertex_frames && length(cross(dp_du, dp_dv)) > 0.0)) return n;
    vec3 tangent = u_has_tangents ? vertex_tangent.xyz : dp_du;
    float handedness = u_has_tangents && vertex_tangent.w < 0.0 ? -1.0 : 1.0;
    tangent = tangent - n * dot(tangent, n);
    if (!(length(tangent) > 0.0)) return n;
    return senca_perturbed_normal(p, n, normalize(tangent), handedness, dp_du, dp_dv);
}
)glsl";

}  // namespace

std::string program_header(const ProgramVariant& v) {
    std::string s = "#version 450 core\n";
    s += v.method == ShadingMethod::Flat      ? "#define SENCA_FLAT 1\n"
         : v.method == ShadingMethod::Gouraud ? "#define SENCA_GOURAUD 1\n"
                                              : "#define SENCA_PHONG 1\n";
    s += std::string("#define SENCA_INTERP ") + (v.screen_interpolation ? "noperspective" : "smooth") + "\n";
    if (v.provoking_vertex) s += "#define SENCA_PROVOKING_VERTEX 1\n";
    if (v.screen_interpolation) s += "#define SENCA_SCREEN 1\n";
    if (v.passes) s += "#define SENCA_PASSES 1\n";
    s += "#define SENCA_BSDF " + std::to_string(v.bsdf) + "\n";
    s += "#define SENCA_REFLECTION " + std::to_string(v.reflection) + "\n";
    s += std::string("#define SENCA_FRESNEL ") + (v.fresnel ? "1" : "0") + "\n";
    s += std::string("#define SENCA_ENVIRONMENT_MAP ") + (v.environment_map ? "1" : "0") + "\n";
    s += std::string("#define SENCA_SHADOWS ") + (v.shadows ? "1" : "0") + "\n";
    s += kGlslDeclarations;
    s += kGlslLighting;
    s += kGlslShadows;
    if (v.screen_interpolation || v.textures_source) s += kMeshBuffers;
    if (v.textures_source) s += "#define SENCA_TEXTURED 1\n" + *v.textures_source + kShadingPoints;
    if (v.textures_source && v.perturbs_normal) s += std::string("#define SENCA_PERTURBS_NORMAL 1\n") + kMappedNormal;
    if (v.textures_source && v.masked) s += "#define SENCA_MASKED 1\n";
    return s;
}

namespace {

// The varyings of a lit colour and, with passes, its four terms, for one side (0 front, 1 back).
constexpr const char* kLitBlock = R"glsl(
    vec3 color;
#ifdef SENCA_PASSES
    vec3 ambient, diffuse, specular, emission;
#endif
)glsl";

constexpr const char* kVertex = R"glsl(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_texcoord;
layout(location = 3) in vec3 a_dp_du;    // the mean dP/du, dP/dv of the vertex's triangles
layout(location = 4) in vec3 a_dp_dv;
layout(location = 5) in vec4 a_tangent;  // the mesh's (u_has_tangents)
layout(location = 6) in vec3 a_color;    // the mesh's vertex colour (white: none)
uniform mat4 u_view_projection;

out SENCA_INTERP vec3 v_position;
out SENCA_INTERP vec3 v_normal;
out SENCA_INTERP vec2 v_texcoord;
out SENCA_INTERP vec3 v_vertex_color;
#ifdef SENCA_GOURAUD
out SENCA_INTERP vec3 v_color[2];
#ifdef SENCA_PASSES
out SENCA_INTERP vec3 v_terms[10];  // ambient, diffuse, specular, emission, reflection; front then back
#endif
#endif

void main() {
    gl_Position = u_view_projection * vec4(a_position, 1.0);
    v_position = a_position;
    v_normal = a_normal;
    v_texcoord = a_texcoord;
    v_vertex_color = a_color;
#ifdef SENCA_GOURAUD
    SencaMaterial m = senca_materials[u_material];
    vec3 n = a_normal;
#ifdef SENCA_TEXTURED
    SencaShadingPoint point = senca_colored(senca_point_sample(a_texcoord, a_position), a_color);
    senca_material_at(m, point);
#ifdef SENCA_PERTURBS_NORMAL
    n = senca_vertex_mapped_normal(point, n, a_dp_du, a_dp_dv, a_tangent);
#endif
#endif
    for (int side = 0; side < (u_two_sided ? 2 : 1); ++side) {
        SencaTerms t = senca_evaluate(a_position, side == 0 ? n : -n, m);
        v_color[side] = senca_finish(t);
#ifdef SENCA_PASSES
        v_terms[5 * side + 0] = t.ambient;
        v_terms[5 * side + 1] = t.diffuse;
        v_terms[5 * side + 2] = t.specular;
        v_terms[5 * side + 3] = t.emission;
        v_terms[5 * side + 4] = t.reflection;
#endif
    }
    if (!u_two_sided) {
        v_color[1] = v_color[0];
#ifdef SENCA_PASSES
        for (int i = 0; i < 5; ++i) v_terms[5 + i] = v_terms[i];
#endif
    }
#endif
}
)glsl";

constexpr const char* kGeometry = R"glsl(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 v_position[];
in vec3 v_normal[];
in vec2 v_texcoord[];
in vec3 v_vertex_color[];
out SENCA_INTERP vec3 f_position;
out SENCA_INTERP vec2 f_texcoord;
flat out vec3 f_color[2];
#ifdef SENCA_PASSES
flat out vec3 f_terms[10];
#endif

void main() {
    vec3 a = v_position[0], b = v_position[1], d = v_position[2];
#ifdef SENCA_PROVOKING_VERTEX
    vec3 p = d;
    vec3 n = v_normal[2];
#else
    vec3 p = (a + b + d) * (1.0 / 3.0);
    vec3 n = normalize(cross(b - a, d - a));
#endif
    SencaMaterial m = senca_materials[u_material];
#ifdef SENCA_TEXTURED
    // One colour per triangle: its textures point-sampled where it is lit (uv (0, 0) where the
    // triangle has no texture coordinates).
#ifdef SENCA_PROVOKING_VERTEX
    vec2 uv = v_texcoord[2];
    vec3 vertex_color = v_vertex_color[2];
#else
    vec2 uv = (v_texcoord[0] + v_texcoord[1] + v_texcoord[2]) * (1.0 / 3.0);
    vec3 vertex_color = (v_vertex_color[0] + v_vertex_color[1] + v_vertex_color[2]) * (1.0 / 3.0);
#endif
    bool has_texcoords = senca_triangle_textured[u_first_triangle + gl_PrimitiveIDIn] != 0u;
    if (!has_texcoords) uv = vec2(0.0);
    senca_material_at(m, senca_colored(senca_point_sample(uv, p), vertex_color));
#ifdef SENCA_PERTURBS_NORMAL
#ifdef SENCA_PROVOKING_VERTEX
    vec3 lambda = vec3(0.0, 0.0, 1.0);
#else
    vec3 lambda = vec3(1.0) * (1.0 / 3.0);
#endif
    if (has_texcoords) n = senca_mapped_normal(senca_point_sample(uv, p), n, lambda, u_first_triangle + gl_PrimitiveIDIn);
#endif
#endif
    vec3 color[2];
    vec3 terms[10];
    for (int side = 0; side < 2; ++side) {
        if (side == 1 && !u_two_sided) {
            color[1] = color[0];
            for (int i = 0; i < 5; ++i) terms[5 + i] = terms[i];
            break;
        }
        SencaTerms t = senca_evaluate(p, side == 0 ? n : -n, m);
        color[side] = senca_finish(t);
        terms[5 * side + 0] = t.ambient;
        terms[5 * side + 1] = t.diffuse;
        terms[5 * side + 2] = t.specular;
        terms[5 * side + 3] = t.emission;
        terms[5 * side + 4] = t.reflection;
    }
    for (int k = 0; k < 3; ++k) {
        gl_Position = gl_in[k].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        f_position = v_position[k];
        f_texcoord = v_texcoord[k];
        f_color[0] = color[0];
        f_color[1] = color[1];
#ifdef SENCA_PASSES
        for (int i = 0; i < 10; ++i) f_terms[i] = terms[i];
#endif
        EmitVertex();
    }
    EndPrimitive();
}
)glsl";

// The fragment outputs: the colour, and with passes the terms (gl_renderer.cpp reads them back
// in this order into RenderOutput).
constexpr const char* kOutputs = R"glsl(
layout(location = 0) out vec4 o_color;
#ifdef SENCA_PASSES
layout(location = 1) out vec4 o_ambient;
layout(location = 2) out vec4 o_diffuse;
layout(location = 3) out vec4 o_specular;
layout(location = 4) out vec4 o_emission;
layout(location = 5) out vec4 o_reflection;
layout(location = 6) out vec4 o_background;
#endif
)glsl";

constexpr const char* kFragment = R"glsl(

#ifdef SENCA_FLAT
in SENCA_INTERP vec3 f_position;
in SENCA_INTERP vec2 f_texcoord;
flat in vec3 f_color[2];
#ifdef SENCA_PASSES
flat in vec3 f_terms[10];
#endif
#else
in SENCA_INTERP vec3 v_position;
in SENCA_INTERP vec3 v_normal;
in SENCA_INTERP vec2 v_texcoord;
in SENCA_INTERP vec3 v_vertex_color;
#ifdef SENCA_GOURAUD
in SENCA_INTERP vec3 v_color[2];
#ifdef SENCA_PASSES
in SENCA_INTERP vec3 v_terms[10];
#endif
#endif
#endif


#if defined(SENCA_SCREEN) || defined(SENCA_TEXTURED)
uniform vec2 u_viewport;
uniform mat4 u_view_projection;

// Vertex i of this fragment's triangle, from the mesh's buffers by gl_PrimitiveID.
uint senca_vertex_of(int i) { return senca_vertex_index(u_first_triangle + gl_PrimitiveID, i); }
vec3 senca_vertex(int i, bool normal) {
    uint v = senca_vertex_of(i);
    return normal ? senca_normal_of(v) : senca_position_of(v);
}
#endif

#if defined(SENCA_TEXTURED) && defined(SENCA_PHONG)
// The fragment's shading point (raster/rasterizer.cpp textured_point): the screen-space
// barycentrics of the sample and their derivatives per pixel from the triangle's screen
// vertices, made perspective-correct by 1/w (unless interpolation = "screen"), then the uv, its
// derivatives and the position's. Where a vertex is behind the eye, the interpolated uv and its
// quad differences stand instead.
SencaShadingPoint senca_fragment_point(vec3 position, vec2 uv, vec2 duv_dx, vec2 duv_dy, float footprint,
                                       out vec3 lambda) {
    SencaShadingPoint p = senca_point_sample(vec2(0.0), position);
    lambda = vec3(1.0) * (1.0 / 3.0);
    if (senca_triangle_textured[u_first_triangle + gl_PrimitiveID] == 0u) return p;  // uv (0, 0) everywhere
    p.uv = uv;
    p.duv_dx = duv_dx;
    p.duv_dy = duv_dy;
    p.object_footprint = footprint;
    vec2 s[3];
    float inv_w[3];
    vec3 P[3];
    vec2 T[3];
    for (int i = 0; i < 3; ++i) {
        uint v = senca_vertex_of(i);
        P[i] = senca_position_of(v);
        T[i] = senca_texcoord_of(v);
        vec4 c = u_view_projection * vec4(P[i], 1.0);
        if (!(c.w > 0.0)) return p;
        s[i] = (c.xy / c.w * 0.5 + 0.5) * u_viewport;  // window = senca's screen (drawn upside down)
        inv_w[i] = 1.0 / c.w;
    }
    float ax = s[1].x - s[0].x, ay = s[1].y - s[0].y, bx = s[2].x - s[0].x, by = s[2].y - s[0].y;
    float area = ax * by - ay * bx;
    if (area == 0.0) return p;
    float per_pixel = 1.0 / area;
    vec2 f = gl_FragCoord.xy - s[0];
    vec3 b, dbx, dby;
    b.y = (f.x * by - f.y * bx) * per_pixel;
    b.z = (ax * f.y - ay * f.x) * per_pixel;
    b.x = 1.0 - b.y - b.z;
    dbx = vec3(0.0, by * per_pixel, -ay * per_pixel);
    dby = vec3(0.0, -bx * per_pixel, ax * per_pixel);
    dbx.x = -dbx.y - dbx.z;
    dby.x = -dby.y - dby.z;
#ifndef SENCA_SCREEN
    vec3 w = vec3(inv_w[0], inv_w[1], inv_w[2]);
    vec3 q = b * w, dqx = dbx * w, dqy = dby * w;
    float sum = q.x + q.y + q.z, dsx = dqx.x + dqx.y + dqx.z, dsy = dqy.x + dqy.y + dqy.z;
    b = q / sum;
    dbx = (dqx - b * dsx) / sum;
    dby = (dqy - b * dsy) / sum;
#endif
    lambda = b;
    p.uv = T[0] * b.x + T[1] * b.y + T[2] * b.z;
    p.duv_dx = T[0] * dbx.x + T[1] * dbx.y + T[2] * dbx.z;
    p.duv_dy = T[0] * dby.x + T[1] * dby.y + T[2] * dby.z;
    p.object_footprint = max(length(P[0] * dbx.x + P[1] * dbx.y + P[2] * dbx.z),
                             length(P[0] * dby.x + P[1] * dby.y + P[2] * dby.z));
    return p;
}
#endif

#ifdef SENCA_SCREEN
// Screen-linear interpolation as the rasterizer defines it (raster/rasterizer.cpp,
// screen_linear_weights): linear in the screen positions of the mesh triangle's own vertices, so
// that the pieces a clipper cuts a triangle into interpolate as the whole would (a GL clipper
// gives new vertices clip-space weights); defined where all three lie in front of the eye
// (w > 0), else the varyings' own noperspective interpolation stands.

// The weights of the three vertices at this fragment; false where a vertex is behind the eye.
bool senca_screen_weights(out vec3 b) {
    vec2 q[3];
    for (int i = 0; i < 3; ++i) {
        vec4 clip = u_view_projection * vec4(senca_vertex(i, false), 1.0);
        if (!(clip.w > 0.0)) return false;
        q[i] = clip.xy / clip.w;
    }
    vec2 f = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
    float area = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[1].y - q[0].y) * (q[2].x - q[0].x);
    if (area == 0.0) return false;
    float w1 = ((f.x - q[0].x) * (q[2].y - q[0].y) - (f.y - q[0].y) * (q[2].x - q[0].x)) / area;
    float w2 = ((q[1].x - q[0].x) * (f.y - q[0].y) - (q[1].y - q[0].y) * (f.x - q[0].x)) / area;
    b = vec3(1.0 - w1 - w2, w1, w2);
    return true;
}
#endif

void main() {
#ifdef SENCA_MASKED
    // A cut-out (raster/rasterizer.cpp sample_present): the sample exists where the opacity,
    // point-sampled at its interpolated texture coordinate and position, reaches the cutoff.
    {
#ifdef SENCA_FLAT
        vec2 uv = f_texcoord;
        vec3 at = f_position;
#else
        vec2 uv = v_texcoord;
        vec3 at = v_position;
#endif
        if (senca_triangle_textured[u_first_triangle + gl_PrimitiveID] == 0u) uv = vec2(0.0);
        if (!senca_present(senca_point_sample(uv, at))) discard;
    }
#endif
    // The side drawn: the back where two-sided lighting sees a back face (counter-clockwise
    // on screen is the front, as in the rasterizer).
    int side = (u_two_sided && !gl_FrontFacing) ? 1 : 0;
    vec3 color, position;
    vec3 ambient = vec3(0.0), diffuse = vec3(0.0), specular = vec3(0.0), emission = vec3(0.0), reflection = vec3(0.0);
#ifdef SENCA_SCREEN
    vec3 b;
    bool exact = senca_screen_weights(b);
#endif
#if defined(SENCA_FLAT)
    position = f_position;
#ifdef SENCA_SCREEN
    if (exact) position = senca_vertex(0, false) * b.x + senca_vertex(1, false) * b.y + senca_vertex(2, false) * b.z;
#endif
    color = f_color[side];
#ifdef SENCA_PASSES
    ambient = f_terms[5 * side]; diffuse = f_terms[5 * side + 1];
    specular = f_terms[5 * side + 2]; emission = f_terms[5 * side + 3]; reflection = f_terms[5 * side + 4];
#endif
#elif defined(SENCA_GOURAUD)
    position = v_position;
    color = v_color[side];
#ifdef SENCA_PASSES
    ambient = v_terms[5 * side]; diffuse = v_terms[5 * side + 1];
    specular = v_terms[5 * side + 2]; emission = v_terms[5 * side + 3]; reflection = v_terms[5 * side + 4];
#endif
#ifdef SENCA_SCREEN
    if (exact) {
        // The vertex colours again (the same function of the same vertex, so the same values as
        // the vertex shader's), weighted by the triangle's own screen weights.
        position = vec3(0.0);
        color = vec3(0.0);
        ambient = diffuse = specular = emission = reflection = vec3(0.0);
        for (int i = 0; i < 3; ++i) {
            vec3 p = senca_vertex(i, false), n = senca_vertex(i, true);
            SencaMaterial m = senca_materials[u_material];
#ifdef SENCA_TEXTURED
            uint v = senca_vertex_of(i);
            SencaShadingPoint point = senca_colored(senca_point_sample(senca_texcoord_of(v), p), senca_color_of(v));
            senca_material_at(m, point);
#ifdef SENCA_PERTURBS_NORMAL
            n = senca_vertex_mapped_normal(point, n, senca_dp_du_of(v), senca_dp_dv_of(v), senca_tangents[v]);
#endif
#endif
            SencaTerms t = senca_evaluate(p, side == 0 ? n : -n, m);
            position += p * b[i];
            color += senca_finish(t) * b[i];
            ambient += t.ambient * b[i];
            diffuse += t.diffuse * b[i];
            specular += t.specular * b[i];
            emission += t.emission * b[i];
            reflection += t.reflection * b[i];
        }
    }
#endif
#else
    position = v_position;
    vec3 normal = v_normal;
#ifdef SENCA_TEXTURED
    // Quad differences, taken here in uniform control flow, for where the triangle's own are not.
    vec2 duv_dx = dFdx(v_texcoord), duv_dy = dFdy(v_texcoord);
    float footprint = max(length(dFdx(v_position)), length(dFdy(v_position)));
#endif
#ifdef SENCA_SCREEN
    if (exact) {
        position = senca_vertex(0, false) * b.x + senca_vertex(1, false) * b.y + senca_vertex(2, false) * b.z;
        normal = senca_vertex(0, true) * b.x + senca_vertex(1, true) * b.y + senca_vertex(2, true) * b.z;
    }
#endif
    vec3 n = normalize(normal);
    SencaMaterial m = senca_materials[u_material];
#ifdef SENCA_TEXTURED
    vec3 lambda;
    SencaShadingPoint point = senca_fragment_point(position, v_texcoord, duv_dx, duv_dy, footprint, lambda);
    // The vertex colour interpolated as the rasterizer does (perspective-correct, or the
    // triangle's own screen weights).
    point.vertex_color = v_vertex_color;
#ifdef SENCA_SCREEN
    if (exact) point.vertex_color = senca_color_of(senca_vertex_of(0)) * b.x + senca_color_of(senca_vertex_of(1)) * b.y +
                                    senca_color_of(senca_vertex_of(2)) * b.z;
#endif
    senca_material_at(m, point);
#ifdef SENCA_PERTURBS_NORMAL
    if (senca_triangle_textured[u_first_triangle + gl_PrimitiveID] != 0u)
        n = senca_mapped_normal(point, n, lambda, u_first_triangle + gl_PrimitiveID);
#endif
#endif
    if (side == 1) n = -n;
    SencaTerms t = senca_evaluate(position, n, m);
    color = senca_finish(t);
    ambient = t.ambient; diffuse = t.diffuse; specular = t.specular; emission = t.emission; reflection = t.reflection;
#endif
    o_color = vec4(senca_apply_fog(color, position), 1.0);
#ifdef SENCA_PASSES
    o_ambient = vec4(ambient, 1.0);
    o_diffuse = vec4(diffuse, 1.0);
    o_specular = vec4(specular, 1.0);
    o_emission = vec4(emission, 1.0);
    o_reflection = vec4(reflection, 1.0);
    o_background = vec4(0.0);
#endif
}
)glsl";

// The driver's first message: the one line of a senca error.
std::string first_line(const char* log) {
    std::string first(log);
    if (size_t nl = first.find('\n'); nl != std::string::npos) first.resize(nl);
    return first;
}

// Links the program; on failure deletes it and throws a one-line RenderError naming `what`.
void link_or_throw(GLuint program, const std::string& what) {
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok) return;
    char log[1024] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw RenderError("--backend gl: the program of " + what + " does not link: " + first_line(log));
}

unsigned compile_stage(GLenum type, const std::string& source, const std::string& what, const char* stage) {
    GLuint shader = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = {};
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        glDeleteShader(shader);
        throw RenderError("--backend gl: the " + std::string(stage) + " shader of " + what + " does not compile: " +
                          first_line(log));
    }
    return shader;
}

}  // namespace

ProgramSources program_sources(const ProgramVariant& variant) {
    ProgramSources s;
    const std::string head = program_header(variant);
    s.vertex = head + kVertex;
    if (variant.method == ShadingMethod::Flat) s.geometry = head + kGeometry;
    s.fragment = head + std::string(kGlslFog) + kOutputs + kFragment;
    return s;
}

constexpr const char* kFullscreenVertex = R"glsl(#version 450 core
void main() {
    // One triangle over the whole viewport.
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
)glsl";

ProgramVariant material_variant(ProgramVariant base, const Material& material) {
    const GpuMaterial g = gpu_material(material);
    base.bsdf = int(g.diffuse.w);
    base.reflection = int(g.reflection.x);
    base.fresnel = g.reflection.y != 0.0f;
    return base;
}

ProgramSources background_sources(bool passes, bool environment_map) {
    ProgramVariant variant;
    variant.passes = passes;
    variant.environment_map = environment_map;
    ProgramSources s;
    s.vertex = kFullscreenVertex;
    s.fragment = program_header(variant) + R"glsl(
uniform vec3 u_ray_forward, u_ray_right, u_ray_up;  // CameraRays' frame (scene/camera.h), unit
uniform vec2 u_ray_half_extent;                     // of the image plane at distance 1
uniform bool u_ray_orthographic;
uniform vec2 u_sample_offset;  // the sample point in its pixel, from the pixel's top-left corner
uniform vec2 u_viewport;
)glsl" + std::string(kOutputs) + R"glsl(
void main() {
    // The image is drawn upside down (gl_renderer.cpp): window y is senca's screen y.
    vec2 at = floor(gl_FragCoord.xy) + u_sample_offset;
    float ndc_x = 2.0 * at.x / u_viewport.x - 1.0, ndc_y = 1.0 - 2.0 * at.y / u_viewport.y;
    vec3 d = u_ray_orthographic ? u_ray_forward
                                : normalize(u_ray_forward + u_ray_right * (ndc_x * u_ray_half_extent.x) +
                                            u_ray_up * (ndc_y * u_ray_half_extent.y));
    o_color = vec4(senca_environment_radiance(d), 1.0);
#ifdef SENCA_PASSES
    o_ambient = o_diffuse = o_specular = o_emission = o_reflection = vec4(0.0);
    o_background = o_color;
#endif
}
)glsl";
    return s;
}

ProgramSources shadow_depth_sources(const std::string* masked_textures_source) {
    ProgramSources s;
    s.vertex = std::string("#version 450 core\n") + std::string(kGlslShadowDepthVertex);
    s.fragment = "#version 450 core\n";
    if (masked_textures_source)
        s.fragment += std::string("#define SENCA_MASKED 1\n") + std::string(kGlslDeclarations) + kMeshBuffers +
                      *masked_textures_source + kShadingPoints;
    s.fragment += kGlslShadowDepthFragment;
    return s;
}

ProgramSources accumulate_sources(int images) {
    ProgramSources s;
    s.vertex = kFullscreenVertex;
    s.fragment = "#version 450 core\n#define SENCA_IMAGES " + std::to_string(images) + "\n" + R"glsl(
layout(binding = 0) uniform sampler2D u_images[SENCA_IMAGES];
layout(location = 0) out vec4 o_sum[SENCA_IMAGES];
void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    for (int i = 0; i < SENCA_IMAGES; ++i) o_sum[i] = texelFetch(u_images[i], at, 0);
}
)glsl";
    return s;
}

unsigned compile_program(const ProgramSources& sources, const std::string& what) {
    GLuint program = glCreateProgram();
    std::vector<GLuint> shaders;
    try {
        shaders.push_back(compile_stage(GL_VERTEX_SHADER, sources.vertex, what, "vertex"));
        if (!sources.geometry.empty())
            shaders.push_back(compile_stage(GL_GEOMETRY_SHADER, sources.geometry, what, "geometry"));
        shaders.push_back(compile_stage(GL_FRAGMENT_SHADER, sources.fragment, what, "fragment"));
    } catch (...) {
        for (GLuint s : shaders) glDeleteShader(s);
        glDeleteProgram(program);
        throw;
    }
    for (GLuint s : shaders) glAttachShader(program, s);
    for (GLuint s : shaders) glDeleteShader(s);  // flagged: freed with the program
    link_or_throw(program, what);
    return program;
}

unsigned compile_compute_program(const std::string& source, const std::string& what) {
    GLuint shader = compile_stage(GL_COMPUTE_SHADER, source, what, "compute");
    GLuint program = glCreateProgram();
    glAttachShader(program, shader);
    glDeleteShader(shader);
    link_or_throw(program, what);
    return program;
}

ProgramCache::~ProgramCache() {
    for (auto& [variant, program] : programs_) glDeleteProgram(program);
}

unsigned ProgramCache::get(const ProgramVariant& variant) {
    auto it = programs_.find(variant);
    if (it != programs_.end()) return it->second;
    const char* method = variant.method == ShadingMethod::Flat      ? "flat"
                         : variant.method == ShadingMethod::Gouraud ? "Gouraud"
                                                                    : "Phong";
    const unsigned program = compile_program(program_sources(variant), std::string(method) + " shading (bsdf " +
                                             std::to_string(variant.bsdf) + ", reflection " +
                                             std::to_string(variant.reflection) + ")" +
                                             (variant.textures_source ? " for material '" + variant.material_name + "'" : ""));
    programs_.emplace(variant, program);
    return program;
}

}  // namespace senca::gl
