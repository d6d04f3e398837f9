// Conformance: senca against Mesa's OpenGL (senca_gl_reference, OSMesa/llvmpipe) on a matrix
// of small scenes, one feature each.
//
//   FixedFunction  `senca render` (method = "gouraud", or flat = "provoking-vertex")
//                  against the reference's fixed-function pipeline (per-vertex lighting);
//   PerPixelPhong  `senca render --shading phong` against `senca_gl_reference --glsl`
//                  (senca's equation per pixel in GLSL), for the cases where per-pixel
//                  lighting means something (not the flat one).
//
// Every scene: classic mode (clamp = true), specular = "blinn", encoding = "linear",
// samples = 1, 200x150, background pure green (0, 1, 0), which no surface here produces
// (every material has red in its ambient part and every scene global ambient light, or,
// the emission case, red emission; fog colours have red too: a covered pixel has red > 0).
// The scenes are TOML text built below, OBJ meshes are written next to them; both images
// are PNG, read back as 8-bit code values.
//
// The assertion, per case: at least 99.5 % of the pixels differ by at most 2/255 in every
// channel, and every pixel that differs by more is a silhouette pixel: within 1 pixel of
// a boundary of the coverage mask (pixel != background) of either image. Where Mesa
// approximates (and only there) a case carries a looser, stated bound; see `Bounds`. And
// both images cover more than 1 % of the image (two empty images would agree).
//
// Each case prints `conformance: CASE psnr=XX.X dB within2=99.98% max=3 ...` (PSNR over all
// channels, peak 255). SENCA_CONFORMANCE_KEEP=DIR keeps the scenes and images.
// Without OSMesa (no senca_gl_reference, no SENCA_GL_REFERENCE definition) the cases skip.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>
#include <vector>

#include "core/image.h"
#include "core/image_file.h"
#include "test_support.h"

using namespace senca;

namespace {

constexpr int kWidth = 200, kHeight = 150;

// ---- Running the two renderers ----

[[maybe_unused]] std::string quote(const std::string& s) { return "'" + s + "'"; }

#ifdef SENCA_GL_REFERENCE
// Runs the built senca_gl_reference with the given arguments (shell-quoted), as run_senca.
test::CommandResult run_reference(const std::string& args) {
    return test::run_command(std::string("'") + SENCA_GL_REFERENCE + "' " + args);
}
#endif

// ---- The scenes ----

// The common header: [output], [camera] (default: 5 units in front of the origin) and
// [shading] (method and any extra keys), then the case's own tables.
struct SceneText {
    std::string method = "gouraud";
    std::string camera = "position = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov_y = 45\nnear = 0.5\nfar = 50\n";
    std::string shading;  // extra [shading] keys
    std::string body;     // [fog], [[light]], [[material]], [[object]]

    std::string toml() const {
        std::ostringstream s;
        s << "[output]\nwidth = " << kWidth << "\nheight = " << kHeight
          << "\nbackground = [0, 1, 0]\nencoding = \"linear\"\nsamples = 1\n\n"
          << "[camera]\n"
          << camera << "\n[shading]\nmethod = \"" << method << "\"\nspecular = \"blinn\"\nclamp = true\n"
          << shading << "\n"
          // OpenGL draws no shadows: the reference refuses scenes that ask for them.
          << "[shadows]\nenabled = false\n\n"
          << body;
        return s.str();
    }
};

// Materials used by the cases; each has red in its ambient part (see the top).
const std::string kPlastic = R"(
[[material]]
name = "plastic"
ambient = [0.25, 0.15, 0.1]
diffuse = [0.7, 0.45, 0.3]
specular = [0.6, 0.6, 0.6]
shininess = 32
)";
const std::string kMatte = R"(
[[material]]
name = "matte"
ambient = [0.3, 0.3, 0.35]
diffuse = [0.6, 0.65, 0.7]
)";

std::string sphere(int subdivisions, const std::string& extra = "") {
    return "\n[[object]]\nmesh = \"sphere\"\nsubdivisions = " + std::to_string(subdivisions) + "\n" + extra;
}
// A square facing the camera (+z), [-s, s]^2 at z = 0, divisions^2 quads.
std::string wall(int divisions, double s = 2.0, const std::string& material = "matte") {
    return "\n[[object]]\nmesh = \"plane\"\ndivisions = " + std::to_string(divisions) + "\nmaterial = \"" + material +
           "\"\nrotate = [90, 0, 0]\nscale = " + std::to_string(s) + "\n";
}
std::string point_light(const std::string& position, const std::string& extra = "") {
    return "\n[[light]]\ntype = \"point\"\nposition = " + position + "\n" + extra;
}
std::string directional_light(const std::string& direction, const std::string& extra = "") {
    return "\n[[light]]\ntype = \"directional\"\ndirection = " + direction + "\n" + extra;
}
std::string spot_light(const std::string& position, const std::string& direction, double cutoff, double exponent,
                       const std::string& extra = "") {
    std::ostringstream s;
    s << "\n[[light]]\ntype = \"spot\"\nposition = " << position << "\ndirection = " << direction
      << "\ncutoff = " << cutoff << "\nexponent = " << exponent << "\n"
      << extra;
    return s.str();
}

// A height field z = a sin(2x) cos(2y) over [-1.5, 1.5]^2, facing +z, as an OBJ: with its
// exact normals (vn) or without them (senca computes angle-weighted vertex normals).
std::string height_field_obj(bool with_normals) {
    const int n = 24;
    const double a = 0.25, extent = 1.5;
    std::ostringstream s;
    s.precision(9);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            double x = -extent + 2 * extent * i / n, y = -extent + 2 * extent * j / n;
            s << "v " << x << " " << y << " " << a * std::sin(2 * x) * std::cos(2 * y) << "\n";
        }
    if (with_normals)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                double x = -extent + 2 * extent * i / n, y = -extent + 2 * extent * j / n;
                double dzdx = 2 * a * std::cos(2 * x) * std::cos(2 * y), dzdy = -2 * a * std::sin(2 * x) * std::sin(2 * y);
                s << "vn " << -dzdx << " " << -dzdy << " 1\n";  // normalised by the loader
            }
    auto corner = [&](int i, int j) {
        int k = j * (n + 1) + i + 1;
        return with_normals ? std::to_string(k) + "//" + std::to_string(k) : std::to_string(k);
    };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)  // counter-clockwise seen from +z
            s << "f " << corner(i, j) << " " << corner(i + 1, j) << " " << corner(i + 1, j + 1) << " "
              << corner(i, j + 1) << "\n";
    return s.str();
}

// How far a case may be from the reference.
// The default is the strict bound of the top of this file; a case that relaxes it says why.
struct Bounds {
    double min_within2 = 0.995;  // fraction of the strict pixels within 2/255 in every channel
    int max_interior = 0;        // strict pixels off the silhouettes that differ by more than 2/255
    int max_diff = 255;          // the largest difference anywhere (the loose rows included), code values
    // Rows from this one to the bottom are where the reference is known to approximate: they
    // are left out of the two strict bounds above and bounded by max_diff and this fraction
    // of their pixels that may differ by more than 2/255.
    int loose_from_row = kHeight;
    double loose_max_over2 = 0.0;
};

struct Case {
    std::string name;
    SceneText scene;
    std::vector<std::pair<std::string, std::string>> files;  // written next to the scene
    bool per_pixel = true;                                   // also in the PerPixelPhong matrix
    bool fixed_function = true;  // also in the FixedFunction matrix (false: OpenGL's fixed function lacks it)
    Bounds fixed, phong;  // the defaults, unless a comment at the case says why not
    std::string skip_fixed, skip_phong;  // a reason: a suspected senca bug, described there
};

std::vector<Case> make_cases() {
    std::vector<Case> cases;
    auto add = [&](std::string name, SceneText scene) -> Case& {
        Case c;
        c.name = std::move(name);
        c.scene = std::move(scene);
        cases.push_back(std::move(c));
        return cases.back();
    };
    auto body = [](std::string b) {
        SceneText s;
        s.body = std::move(b);
        return s;
    };

    // Light types.
    add("light_directional", body(directional_light("[-1, -1, -1]") + kPlastic + sphere(4)));
    add("light_point", body(point_light("[2, 2, 3]") + kPlastic + sphere(4)));
    add("light_spot", body(spot_light("[1, 1, 3]", "[-1.3, -1.2, -3]", 30, 10) + kMatte + wall(48)));

    // Attenuation: a point light close to a wall.
    add("attenuation_constant", body(point_light("[0.3, 0.4, 1.2]", "attenuation = [2, 0, 0]\n") + kMatte + wall(48)));
    add("attenuation_linear", body(point_light("[0.3, 0.4, 1.2]", "attenuation = [0.3, 0.8, 0]\n") + kMatte + wall(48)));
    add("attenuation_quadratic",
        body(point_light("[0.3, 0.4, 1.2]", "attenuation = [0.2, 0, 0.9]\n") + kMatte + wall(48)));

    // Spot cutoffs (exponent 0: a hard edge), each placed so that its edge crosses the wall.
    add("spot_cutoff_10", body(spot_light("[0, 0, 3]", "[0.3, 0.2, -3]", 10, 0) + kMatte + wall(48)));
    add("spot_cutoff_30", body(spot_light("[0, 0, 3]", "[0.2, -0.1, -3]", 30, 0) + kMatte + wall(48)));
    add("spot_cutoff_60", body(spot_light("[0, 0, 1.5]", "[1, 0, -1]", 60, 0) + kMatte + wall(48)));
    add("spot_cutoff_90", body(spot_light("[0, 0, 1]", "[1, 0, -0.3]", 90, 0) + kMatte + wall(48)));
    // Spot exponents at cutoff 45.
    for (int e : {0, 5, 50})
        add("spot_exponent_" + std::to_string(e),
            body(spot_light("[0, 0, 2.5]", "[0.2, 0.1, -1]", 45, e) + kMatte + wall(48)));
    // A smooth penumbra (glTF's inner and outer cone): the GLSL program only, fixed-function
    // OpenGL's cone edge is hard. With exponent 0 and with 5 (both factors apply), and an
    // inner cone of 0 (the penumbra is the whole cone).
    add("spot_penumbra", body(spot_light("[0, 0, 2.5]", "[0.2, 0.1, -1]", 40, 0, "inner_cutoff = 20\n") + kMatte +
                              wall(48)))
        .fixed_function = false;
    add("spot_penumbra_exponent",
        body(spot_light("[0, 0, 2]", "[-0.2, 0.1, -1]", 50, 5, "inner_cutoff = 0\n") + kMatte + wall(48)))
        .fixed_function = false;

    // Global ambient alone; emission alone.
    {
        SceneText s = body(kPlastic + sphere(3));
        s.shading = "global_ambient = [0.5, 0.4, 0.3]\n";
        add("global_ambient_only", s);
    }
    {
        SceneText s = body(
            "[[material]]\nname = \"lamp\"\nambient = [0.2, 0.2, 0.2]\nemission = [0.6, 0.3, 0.1]\n" + sphere(3));
        s.shading = "global_ambient = [0, 0, 0]\n";
        add("emission_only", s);
    }

    // Local viewer on and off: a highlight from a near point light.
    for (bool on : {true, false}) {
        SceneText s = body(point_light("[1.5, 1.5, 2]") + kPlastic + sphere(4));
        s.shading = std::string("local_viewer = ") + (on ? "true" : "false") + "\n";
        add(std::string("local_viewer_") + (on ? "on" : "off"), s);
    }

    // Shininess.
    for (int f : {1, 10, 128}) {
        std::string material = "[[material]]\nname = \"shiny\"\nambient = [0.2, 0.1, 0.1]\ndiffuse = [0.5, 0.3, 0.2]\n"
                               "specular = [0.8, 0.8, 0.8]\nshininess = " +
                               std::to_string(f) + "\n";
        add("shininess_" + std::to_string(f), body(directional_light("[-1, -1, -2]") + material + sphere(4)));
    }

    // Eight lights of every type and colour.
    add("lights_8",
        body(directional_light("[-1, -1, -1]", "diffuse = [0.3, 0.1, 0.1]\nspecular = [0.3, 0.3, 0.3]\n") +
             directional_light("[1, 0, -1]", "diffuse = [0.1, 0.2, 0.1]\nspecular = [0, 0.2, 0]\n") +
             directional_light("[0, 1, -0.5]", "diffuse = [0.1, 0.1, 0.3]\nambient = [0.05, 0.05, 0.05]\n") +
             point_light("[2, 2, 2]", "diffuse = [0.5, 0.4, 0.2]\nattenuation = [0.5, 0.2, 0]\n") +
             point_light("[-2, -1, 2]", "diffuse = [0.2, 0.3, 0.5]\nattenuation = [0.2, 0, 0.1]\n") +
             point_light("[0, -2.5, 1]", "diffuse = [0.3, 0.2, 0.2]\nspecular = [0.5, 0.1, 0.1]\n") +
             spot_light("[0, 3, 3]", "[0, -3, -3]", 20, 4, "diffuse = [0.5, 0.5, 0.2]\n") +
             spot_light("[-3, 0, 2]", "[3, 0, -2]", 35, 1, "diffuse = [0.2, 0.5, 0.3]\nattenuation = [1, 0.1, 0]\n") +
             kPlastic + sphere(5)));

    // Flat shading with the provoking vertex (OpenGL's GL_FLAT): fixed-function only.
    {
        SceneText s = body(point_light("[2, 2, 3]") + kPlastic + sphere(2));
        s.method = "flat";
        s.shading = "flat = \"provoking-vertex\"\n";
        add("flat_provoking_vertex", s).per_pixel = false;
    }
    // Smooth shading of a coarse sphere (large triangles, colours interpolated).
    add("smooth_coarse", body(point_light("[2, 2, 3]") + kPlastic +
                              "\n[[object]]\nmesh = \"uv-sphere\"\nsegments = 16\nrings = 8\nrotate = [20, 30, 0]\n"));

    // Planar fog on a floor wholly in front of the eye (Mesa's per-vertex fog coordinate is
    // then exact: z_eye is affine across every triangle), with two spheres above the horizon.
    // And radial fog there: Mesa interpolates the vertices' distances (a chord of the true
    // distance senca measures per pixel), which on these cells (0.33 x 1 units, 2 to 26
    // units away) stays under 1/255 (measured max 1): the default bounds hold.
    {
        const std::string floor_scene =
            directional_light("[-0.5, -1, -0.7]") + point_light("[1, 2, -6]", "attenuation = [0.5, 0.1, 0]\n") +
            kMatte + kPlastic +
            "\n[[object]]\nmesh = \"plane\"\ndivisions = 24\nmaterial = \"matte\"\nscale = [4, 1, 12]\n"
            "translate = [0, 0, -14]\n"
            "\n[[object]]\nmesh = \"sphere\"\nmaterial = \"plastic\"\nscale = 0.7\ntranslate = [-2, 2.1, -10]\n"
            "\n[[object]]\nmesh = \"sphere\"\nmaterial = \"plastic\"\nscale = 1.2\ntranslate = [3, 3.4, -20]\n";
        const std::string camera =
            "position = [0, 1, 0]\nlook_at = [0, 0.6, -10]\nfov_y = 45\nnear = 0.5\nfar = 60\n";
        for (const auto& [name, fog] : std::vector<std::pair<std::string, std::string>>{
                 {"fog_linear", "mode = \"linear\"\nstart = 2\nend = 25\n"},
                 {"fog_exp", "mode = \"exp\"\ndensity = 0.12\n"},
                 {"fog_exp2", "mode = \"exp2\"\ndensity = 0.08\n"},
                 {"fog_exp2_radial", "mode = \"exp2\"\ndensity = 0.08\ndistance = \"radial\"\n"}}) {
            SceneText s = body("[fog]\n" + fog + "color = [0.6, 0.5, 0.7]\n" + floor_scene);
            s.camera = camera;
            add(name, s);
        }
        // Height fog (beyond OpenGL: the GLSL program integrates the same optical depth per pixel).
        SceneText height = body("[fog]\nmode = \"height\"\ndensity = 0.15\nheight = 0\nfalloff = 0.6\n"
                                "color = [0.6, 0.5, 0.7]\n" + floor_scene);
        height.camera = camera;
        add("fog_height", height).fixed_function = false;
    }

    // A large floor through the near plane (two triangles, 30 units across, the eye above
    // its middle): clipping at the near plane, with and without fog.
    {
        const std::string floor_scene =
            point_light("[0.5, 1.5, -3]", "attenuation = [0.3, 0.1, 0.02]\n") + kMatte +
            "\n[[object]]\nmesh = \"plane\"\nmaterial = \"matte\"\nscale = 15\ntranslate = [0, -1, 0]\n";
        const std::string camera = "position = [0, 0, 0]\nlook_at = [0, -0.25, -1]\nfov_y = 60\nnear = 0.2\nfar = 60\n";
        auto floor = [&](const std::string& fog) {
            SceneText s = body(fog + floor_scene);
            s.camera = camera;
            return s;
        };
        add("near_plane_floor", floor(""));
        // Exp2 and linear fog: the reference uses the signed z_eye (GL_EYE_PLANE), which is
        // affine, so its clipped vertices get the exact fog coordinate: the default bounds.
        add("fog_exp2_floor_through_near", floor("[fog]\nmode = \"exp2\"\ndensity = 0.1\ncolor = [0.6, 0.5, 0.7]\n"));
        add("fog_linear_floor_through_near",
            floor("[fog]\nmode = \"linear\"\nstart = 1\nend = 20\ncolor = [0.6, 0.5, 0.7]\n"));
    }

    // A sphere cut by the near plane (at z = 0.9, 1.7 in front of the eye): the sphere with
    // a round hole, about 14 degrees across, through which its inside (back faces, lit
    // two-sided) shows.
    {
        SceneText s = body(point_light("[1.5, 1.5, 2.5]") + kPlastic + sphere(4));
        s.camera = "position = [0, 0, 2.6]\nlook_at = [0, 0, 0]\nfov_y = 50\nnear = 1.7\nfar = 10\n";
        s.shading = "two_sided = true\n";
        add("near_plane_sphere", s);
    }

    // Exp fog through the eye plane: Mesa's approximation, bounded loosely where it applies.
    // Exp fog needs |z_eye| (the reference sets GL_EYE_PLANE_ABSOLUTE_NV; the signed z_eye
    // would make exp(-density z_eye) > 1, "no fog"). Mesa computes the fog coordinate per
    // vertex and interpolates it, and |z_eye| is not affine across a triangle with vertices
    // on both sides of the eye plane: the interpolated |z| there is too large (a vertex 1.7
    // units behind the eye counts as 1.7 in front), so the reference fogs the near floor too
    // much; senca's per-sample |z_eye| is the exact one (and --glsl, per pixel, agrees with
    // senca at the default bounds). The floor is a 9x9 grid of 3.33-unit cells with the eye
    // above the middle of a cell (no grid line on the eye plane), so exactly the nearest
    // row of cells, z in [-1.67, 1.67], straddles the eye plane: its visible part, the
    // image below the projection of the line z = -1.67, is the loose band; the floor beyond
    // it (triangles wholly in front of the eye) must meet the default bounds. Measured: in
    // the band the reference's fog factor is nearly constant (the interpolated |z| stays
    // near 1.67) where senca's rises toward the bottom of the image, so 88 % of the band
    // differs by more than 2/255, at most by 22/255 (at the bottom row); above the band
    // the two agree within 1/255, and --glsl (per-pixel |z_eye|) agrees with senca
    // everywhere. The same floor as two triangles puts every pixel in such a triangle:
    // 81 % of the image then differs by more than 2/255, at most by 79/255.
    {
        const double pitch = std::atan2(0.5, 1.0), half_fov = 30.0 * M_PI / 180.0;
        const double grid_line = 15.0 / 9.0;  // eye-space depth of the first grid line in front
        const double below_axis = std::atan2(1.0, grid_line) - pitch;  // its angle below the view axis
        const int line_row = int(std::floor(kHeight / 2.0 * (1.0 + std::tan(below_axis) / std::tan(half_fov))));
        SceneText s = body("[fog]\nmode = \"exp\"\ndensity = 0.5\ncolor = [0.15, 0.1, 0.3]\n" +
                           directional_light("[0.3, -1, -0.5]") + kMatte +
                           "\n[[object]]\nmesh = \"plane\"\ndivisions = 9\nmaterial = \"matte\"\nscale = 15\n"
                           "translate = [0, -1, 0]\n");
        s.camera = "position = [0, 0, 0]\nlook_at = [0, -0.5, -1]\nfov_y = 60\nnear = 0.2\nfar = 60\n";
        Case& c = add("fog_exp_floor_through_eye_plane", s);
        c.fixed.loose_from_row = line_row - 1;  // a row of margin for the line's own pixels
        c.fixed.max_diff = 26;                  // measured 22
        c.fixed.loose_max_over2 = 0.95;         // measured 0.88
    }

    // Tiny triangles: a 5-subdivision icosphere (20480 triangles) about 45 pixels across,
    // and a finely divided wall (2 x 160^2 triangles, each under a pixel).
    add("tiny_triangles_sphere", body(point_light("[2, 2, 3]") + kPlastic + sphere(5, "scale = 0.6\n")));
    add("tiny_triangles_wall", body(point_light("[0.5, 0.5, 1.5]") + kMatte + wall(160, 1.6)));
    // Screen-filling triangles: a wall of two triangles covering the whole image.
    add("screen_filling", body(point_light("[0.5, 0.3, 1.2]", "attenuation = [0.2, 0.3, 0.1]\n") + kMatte +
                               wall(1, 10.0)));

    // Meshes from OBJ files: with their own normals, and with computed ones.
    {
        const std::string scene = point_light("[1.5, 2, 3]") + kPlastic +
                                  "\n[[object]]\nmesh = \"field.obj\"\nmaterial = \"plastic\"\nrotate = [-15, 10, 0]\n";
        add("obj_given_normals", body(scene)).files = {{"field.obj", height_field_obj(true)}};
        add("obj_computed_normals", body(scene)).files = {{"field.obj", height_field_obj(false)}};
    }

    // Facing: a wall turned towards the camera beside one turned away (its back to the
    // camera), both tilted, lit from the front.
    {
        const std::string walls =
            point_light("[0, 1, 3]") + kPlastic +
            "\n[[object]]\nmesh = \"plane\"\ndivisions = 16\nrotate = [80, 20, 0]\nscale = 0.9\ntranslate = [-1.1, 0, 0]\n"
            "\n[[object]]\nmesh = \"plane\"\ndivisions = 16\nrotate = [-80, -20, 0]\nscale = 0.9\ntranslate = [1.1, 0, "
            "0]\n";
        for (const auto& [name, key] : std::vector<std::pair<std::string, std::string>>{
                 {"two_sided_on", "two_sided = true\n"},
                 {"two_sided_off", "two_sided = false\n"},
                 {"cull_back", "cull = \"back\"\n"},
                 {"cull_front", "cull = \"front\"\n"}}) {
            SceneText s = body(walls);
            s.shading = key;
            add(name, s);
        }
        // A closed cube culled: only its three front faces remain, as without culling.
        SceneText s = body(point_light("[2, 3, 4]") + kPlastic +
                           "\n[[object]]\nmesh = \"cube\"\nrotate = [25, 35, 0]\nscale = 1.1\n");
        s.shading = "cull = \"back\"\n";
        add("cull_back_cube", s);
    }

    // An orthographic camera: a sphere beside a cube.
    {
        SceneText s = body(point_light("[2, 2, 4]") + kPlastic + sphere(4, "scale = 0.9\ntranslate = [-1.2, 0, 0]\n") +
                           "\n[[object]]\nmesh = \"cube\"\nrotate = [25, 35, 0]\nscale = 0.7\ntranslate = [1.4, 0, 0]\n");
        s.camera = "projection = \"orthographic\"\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nheight = 4\nnear = 0.5\n"
                   "far = 50\n";
        add("orthographic", s);
    }
    return cases;
}

const std::vector<Case>& all_cases() {
    static const std::vector<Case> cases = make_cases();
    return cases;
}

// ---- Comparing ----

int code(float v) { return int(std::lround(v * 255.0f)); }

struct Comparison {
    double psnr = 0;          // over all channels and pixels, 8-bit peak 255; infinity when equal
    double within2 = 0;       // fraction of the strict pixels (above the loose rows) within 2/255
    int max_diff = 0;         // largest channel difference, anywhere
    int over2 = 0;            // strict pixels that differ by more than 2
    int interior = 0;         // of those, the ones off the silhouettes
    int loose_pixels = 0;     // pixels in the loose rows
    int loose_over2 = 0;      // of those, the ones that differ by more than 2
    double coverage[2] = {};  // fraction of pixels covered, senca and reference
    std::vector<std::string> examples;  // a few interior outliers, "x,y senca=(..) ref=(..)"
};

Comparison compare(const Image& a, const Image& b, int loose_from_row) {
    Comparison c;
    const int w = a.width, h = a.height;
    const size_t n = size_t(w) * size_t(h);
    std::vector<std::array<int, 3>> ca(n), cb(n);
    for (size_t i = 0; i < n; ++i) {
        ca[i] = {code(a.pixels[i].x), code(a.pixels[i].y), code(a.pixels[i].z)};
        cb[i] = {code(b.pixels[i].x), code(b.pixels[i].y), code(b.pixels[i].z)};
    }
    const std::array<int, 3> background = {0, 255, 0};
    // Coverage masks and the silhouette band: pixels within 1 (8-neighbourhood) of a pixel
    // whose mask differs from one of its 8 neighbours, in either image.
    std::vector<char> silhouette(n, 0);
    for (const auto* codes : {&ca, &cb}) {
        std::vector<char> mask(n), boundary(n, 0);
        int covered = 0;
        for (size_t i = 0; i < n; ++i) covered += mask[i] = (*codes)[i] != background;
        c.coverage[codes == &ca ? 0 : 1] = double(covered) / double(n);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int u = x + dx, v = y + dy;
                        if (u >= 0 && v >= 0 && u < w && v < h && mask[size_t(v) * w + u] != mask[size_t(y) * w + x])
                            boundary[size_t(y) * w + x] = 1;
                    }
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        int u = x + dx, v = y + dy;
                        if (u >= 0 && v >= 0 && u < w && v < h && boundary[size_t(v) * w + u])
                            silhouette[size_t(y) * w + x] = 1;
                    }
    }
    double squared = 0;
    int within = 0, strict = 0;
    for (size_t i = 0; i < n; ++i) {
        int d = 0;
        for (int k = 0; k < 3; ++k) {
            int e = std::abs(ca[i][k] - cb[i][k]);
            squared += double(e) * e;
            d = std::max(d, e);
        }
        c.max_diff = std::max(c.max_diff, d);
        if (int(i / w) >= loose_from_row) {
            ++c.loose_pixels;
            c.loose_over2 += d > 2;
            continue;
        }
        ++strict;
        if (d <= 2) {
            ++within;
            continue;
        }
        ++c.over2;
        if (silhouette[i]) continue;
        ++c.interior;
        if (c.examples.size() < 8) {
            char text[160];
            std::snprintf(text, sizeof text, "(%d,%d) senca=(%d,%d,%d) ref=(%d,%d,%d)", int(i % w), int(i / w),
                          ca[i][0], ca[i][1], ca[i][2], cb[i][0], cb[i][1], cb[i][2]);
            c.examples.push_back(text);
        }
    }
    double mse = squared / (3.0 * double(n));
    c.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : INFINITY;
    c.within2 = strict > 0 ? double(within) / double(strict) : 1.0;
    return c;
}

// ---- The tests ----

// The comparison itself, on made-up images (needs no reference): a square moved by one
// pixel differs only on its silhouette; a changed pixel inside it is an interior outlier.
TEST(ConformanceCompare, SilhouettesAndInteriorPixels) {
    auto square = [](int x0) {
        Image image(40, 30, Color{0, 1, 0});
        for (int y = 10; y < 20; ++y)
            for (int x = x0; x < x0 + 10; ++x) image.at(x, y) = Color{0.5f, 0.25f, 0.75f};
        return image;
    };
    const Image a = square(10), b = square(11);
    Comparison same = compare(a, a, 30);
    EXPECT_EQ(same.max_diff, 0);
    EXPECT_TRUE(std::isinf(same.psnr));
    EXPECT_EQ(same.within2, 1.0);
    EXPECT_DOUBLE_EQ(same.coverage[0], 100.0 / 1200.0);

    Comparison moved = compare(a, b, 30);
    EXPECT_EQ(moved.over2, 20);  // the column that only a covers and the one only b covers
    EXPECT_EQ(moved.interior, 0);
    EXPECT_EQ(moved.max_diff, 255 - 64);  // green: the background 255, the square 0.25

    Image c = a;
    c.at(15, 15) = Color{0.5f + 3.0f / 255.0f, 0.25f, 0.75f};  // 3/255 off, 4 pixels from the edge
    c.at(16, 15) = Color{0.5f + 2.0f / 255.0f, 0.25f, 0.75f};  // 2/255: within the bound
    Comparison inside = compare(a, c, 30);
    EXPECT_EQ(inside.over2, 1);
    EXPECT_EQ(inside.interior, 1);
    EXPECT_EQ(inside.max_diff, 3);
    EXPECT_NEAR(inside.psnr, 10.0 * std::log10(255.0 * 255.0 / ((9.0 + 4.0) / 3600.0)), 1e-9);

    // Rows from loose_from_row on are counted apart.
    Comparison loose = compare(a, c, 15);
    EXPECT_EQ(loose.over2, 0);
    EXPECT_EQ(loose.loose_pixels, 40 * 15);
    EXPECT_EQ(loose.loose_over2, 1);
}

enum class Mode { FixedFunction, PerPixelPhong };

void check_case(const Case& c, Mode mode) {
#ifndef SENCA_GL_REFERENCE
    (void)c;
    (void)mode;
    GTEST_SKIP() << "senca_gl_reference is not built (OSMesa not found: install libosmesa6-dev)";
#else
    const bool phong = mode == Mode::PerPixelPhong;
    const std::string& skip = phong ? c.skip_phong : c.skip_fixed;
    if (!skip.empty()) GTEST_SKIP() << skip;
    const Bounds& bounds = phong ? c.phong : c.fixed;

    const std::string dir = test::scratch_dir();
    for (const auto& [name, text] : c.files) test::write_file(dir, name, text);
    const std::string scene = test::write_file(dir, "scene.toml", c.scene.toml());
    const std::string ours = dir + "/senca.png", theirs = dir + "/reference.png";

    test::CommandResult r = test::run_senca("render " + quote(scene) + " -o " + quote(ours) + " --quiet" +
                                            (phong ? " --shading phong" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_reference(quote(scene) + " -o " + quote(theirs) + (phong ? " --glsl --shading phong" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;

    // SENCA_CONFORMANCE_KEEP=DIR keeps every case's scene and both images there, to look at.
    if (const char* keep = std::getenv("SENCA_CONFORMANCE_KEEP")) {
        const std::string prefix = std::string(keep) + "/" + c.name + (phong ? "-phong" : "");
        std::filesystem::create_directories(keep);
        const auto overwrite = std::filesystem::copy_options::overwrite_existing;
        std::filesystem::copy_file(scene, prefix + ".toml", overwrite);
        std::filesystem::copy_file(ours, prefix + "-senca.png", overwrite);
        std::filesystem::copy_file(theirs, prefix + "-reference.png", overwrite);
    }
    const Image a = read_image(ours, OutputEncoding::Linear), b = read_image(theirs, OutputEncoding::Linear);
    ASSERT_EQ(a.width, kWidth);
    ASSERT_EQ(a.height, kHeight);
    ASSERT_EQ(b.width, kWidth);
    ASSERT_EQ(b.height, kHeight);
    const Comparison m = compare(a, b, bounds.loose_from_row);
    const std::string label = c.name + (phong ? "/phong" : "");
    std::printf("conformance: %s psnr=%.1f dB within2=%.2f%% max=%d over2=%d interior=%d coverage=%.1f%%",
                label.c_str(), m.psnr, 100.0 * m.within2, m.max_diff, m.over2, m.interior, 100.0 * m.coverage[0]);
    if (m.loose_pixels > 0)
        std::printf(" loose_rows=%d..%d loose_over2=%.2f%%", bounds.loose_from_row, kHeight - 1,
                    100.0 * m.loose_over2 / m.loose_pixels);
    std::printf("\n");
    std::fflush(stdout);

    // Something was drawn, by both (a scene that renders nothing would compare equal).
    EXPECT_GT(m.coverage[0], 0.01) << label;
    EXPECT_GT(m.coverage[1], 0.01) << label;
    EXPECT_GE(m.within2, bounds.min_within2) << label;
    EXPECT_LE(m.max_diff, bounds.max_diff) << label;
    if (m.loose_pixels > 0) {
        EXPECT_LE(double(m.loose_over2) / m.loose_pixels, bounds.loose_max_over2) << label << ": the loose rows";
    }
    std::string examples;
    for (const std::string& e : m.examples) examples += "\n  " + e;
    EXPECT_LE(m.interior, bounds.max_interior) << label << ": pixels off the silhouettes differ by more than 2/255:"
                                               << examples;
#endif
}

class FixedFunction : public testing::TestWithParam<size_t> {};
class PerPixelPhong : public testing::TestWithParam<size_t> {};

TEST_P(FixedFunction, MatchesMesa) { check_case(all_cases()[GetParam()], Mode::FixedFunction); }
TEST_P(PerPixelPhong, MatchesMesaGlsl) { check_case(all_cases()[GetParam()], Mode::PerPixelPhong); }

std::vector<size_t> indices(bool per_pixel) {
    std::vector<size_t> out;
    for (size_t i = 0; i < all_cases().size(); ++i)
        if (per_pixel ? all_cases()[i].per_pixel : all_cases()[i].fixed_function) out.push_back(i);
    return out;
}
std::string case_name(const testing::TestParamInfo<size_t>& info) { return all_cases()[info.param].name; }

INSTANTIATE_TEST_SUITE_P(Conformance, FixedFunction, testing::ValuesIn(indices(false)), case_name);
INSTANTIATE_TEST_SUITE_P(Conformance, PerPixelPhong, testing::ValuesIn(indices(true)), case_name);

}  // namespace
