// The conformance matrix: small scenes, one feature each, as TOML text (and the OBJ meshes they
// read), shared by the suites that render them: tests/conformance_test.cpp (senca against Mesa's
// OpenGL) and tests/gl_conformance_test.cpp (the GL backend against the CPU rasterizer).
//
// Every scene: classic mode (clamp = true), specular = "blinn", encoding = "linear",
// samples = 1, 200x150, shadows off (but in the GL-only shadow cases), background pure green
// (0, 1, 0), which no surface here
// produces (every material has red in its ambient part and every scene global ambient light,
// or, the emission case, red emission; fog colours have red too: a covered pixel has red > 0).
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace senca::conformance {

constexpr int kWidth = 200, kHeight = 150;

// The common header: [output], [camera] (default: 5 units in front of the origin) and
// [shading] (method and any extra keys), then the case's own tables.
struct SceneText {
    std::string method = "gouraud";
    std::string camera = "position = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov_y = 45\nnear = 0.5\nfar = 50\n";
    std::string shading;  // extra [shading] keys
    std::string body;     // [fog], [[light]], [[material]], [[object]]
    std::string shadows;  // [shadows] keys; empty: enabled = false

    std::string toml() const {
        std::ostringstream s;
        s << "[output]\nwidth = " << kWidth << "\nheight = " << kHeight
          << "\nbackground = [0, 1, 0]\nencoding = \"linear\"\nsamples = 1\n\n"
          << "[camera]\n"
          << camera << "\n[shading]\nmethod = \"" << method << "\"\nspecular = \"blinn\"\nclamp = true\n"
          << shading << "\n"
          // OpenGL draws no shadows: the reference refuses scenes that ask for them.
          << "[shadows]\n" << (shadows.empty() ? "enabled = false\n" : shadows) << "\n"
          << body;
        return s.str();
    }
};

// Materials used by the cases; each has red in its ambient part (see the top).
inline const std::string kPlastic = R"(
[[material]]
name = "plastic"
ambient = [0.25, 0.15, 0.1]
diffuse = [0.7, 0.45, 0.3]
specular = [0.6, 0.6, 0.6]
shininess = 32
)";
inline const std::string kMatte = R"(
[[material]]
name = "matte"
ambient = [0.3, 0.3, 0.35]
diffuse = [0.6, 0.65, 0.7]
)";

inline std::string sphere(int subdivisions, const std::string& extra = "") {
    return "\n[[object]]\nmesh = \"sphere\"\nsubdivisions = " + std::to_string(subdivisions) + "\n" + extra;
}
// A square facing the camera (+z), [-s, s]^2 at z = 0, divisions^2 quads.
inline std::string wall(int divisions, double s = 2.0, const std::string& material = "matte") {
    return "\n[[object]]\nmesh = \"plane\"\ndivisions = " + std::to_string(divisions) + "\nmaterial = \"" + material +
           "\"\nrotate = [90, 0, 0]\nscale = " + std::to_string(s) + "\n";
}
inline std::string point_light(const std::string& position, const std::string& extra = "") {
    return "\n[[light]]\ntype = \"point\"\nposition = " + position + "\n" + extra;
}
inline std::string directional_light(const std::string& direction, const std::string& extra = "") {
    return "\n[[light]]\ntype = \"directional\"\ndirection = " + direction + "\n" + extra;
}
inline std::string spot_light(const std::string& position, const std::string& direction, double cutoff, double exponent,
                       const std::string& extra = "") {
    std::ostringstream s;
    s << "\n[[light]]\ntype = \"spot\"\nposition = " << position << "\ndirection = " << direction
      << "\ncutoff = " << cutoff << "\nexponent = " << exponent << "\n"
      << extra;
    return s.str();
}

// A height field z = a sin(2x) cos(2y) over [-1.5, 1.5]^2, facing +z, as an OBJ: with its
// exact normals (vn) or without them (senca computes angle-weighted vertex normals).
inline std::string height_field_obj(bool with_normals) {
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

// How far a case may be from Mesa's reference (tests/conformance_test.cpp).
// The default is the strict bound described there; a case that relaxes it says why.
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
    // Also rendered with --shading phong: in PerPixelPhong (against Mesa's GLSL program) and by
    // the GL backend (false: flat with the provoking vertex, where per-pixel means nothing).
    bool per_pixel = true;
    bool fixed_function = true;  // also in the FixedFunction matrix (false: OpenGL's fixed function lacks it)
    // In the suites against Mesa at all; false: only the GL backend's comparison with the
    // rasterizer renders it (shadows, reflectance models, texture nodes: the reference has none).
    bool reference = true;
    Bounds fixed, phong;  // the defaults, unless a comment at the case says why not
    std::string skip_fixed, skip_phong;  // a reason: a suspected senca bug, described there
};

inline std::vector<Case> make_cases() {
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

    // Beyond the reference, for the GL backend against the rasterizer only (reference = false).
    // The reflectance models (bsdf), each on a sphere under a point and a directional light.
    for (const auto& [name, keys] : std::vector<std::pair<std::string, std::string>>{
             {"lambert", "diffuse = [0.6, 0.3, 0.2]\n"},
             {"phong", "diffuse = [0.6, 0.3, 0.2]\nspecular = [0.3, 0.3, 0.3]\nshininess = 40\n"},
             {"oren-nayar", "diffuse = [0.6, 0.3, 0.2]\nroughness = 1.0\n"},
             {"conductor", "specular = [1.0, 0.71, 0.29]\nroughness = 0.35\n"},
             {"plastic", "diffuse = [0.6, 0.3, 0.2]\nspecular = [0.04, 0.04, 0.04]\nroughness = 0.3\n"},
             {"metallic-roughness", "diffuse = [0.95, 0.64, 0.54]\nmetallic = 0.7\nroughness = 0.5\n"}}) {
        std::string id = name;
        std::replace(id.begin(), id.end(), '-', '_');
        add("bsdf_" + id, body(point_light("[2, 2, 3]") + directional_light("[-1, 0.5, -1]") +
                               "\n[[material]]\nname = \"m\"\nbsdf = \"" + name + "\"\nambient = [0.2, 0.1, 0.1]\n" +
                               keys + sphere(4)))
            .reference = false;
    }
    // Shadows: a sphere in front of a wall casts one, from each type of light (the shadow maps'
    // defaults: 2048 texels, a 3 x 3 filter).
    for (const auto& [name, light] : std::vector<std::pair<std::string, std::string>>{
             {"shadow_directional", directional_light("[-0.3, -0.4, -1]")},
             {"shadow_point", point_light("[0.8, 1, 3]", "attenuation = [0.5, 0.1, 0]\n")},
             {"shadow_spot", spot_light("[0.8, 1, 3]", "[-0.8, -1, -3]", 35, 2, "inner_cutoff = 25\n")}}) {
        SceneText s = body(light + kPlastic + kMatte + wall(48) +
                           "\n[[object]]\nmesh = \"sphere\"\nsubdivisions = 4\nmaterial = \"plastic\"\n"
                           "scale = 0.5\ntranslate = [-0.2, -0.2, 1]\n");
        s.shadows = "enabled = true\n";
        add(name, s).reference = false;
    }
    // Texture nodes and alpha masks: a checker in the diffuse colour, and a sphere cut out by a
    // grid (its inside, lit two-sided, shows through the holes).
    add("texture_checker", body(directional_light("[-1, -1, -1]") +
                                "\n[[material]]\nname = \"checker\"\nambient = [0.2, 0.1, 0.1]\n"
                                "diffuse = { texture = \"checker\", scale = 6, a = [0.8, 0.6, 0.4], b = [0.3, 0.2, 0.5] }\n" +
                                sphere(4)))
        .reference = false;
    {
        SceneText s = body(directional_light("[-1, -1, -1]") +
                           "\n[[material]]\nname = \"cut\"\nambient = [0.2, 0.1, 0.1]\ndiffuse = [0.6, 0.5, 0.4]\n"
                           "opacity = { texture = \"grid\", scale = 6, width = 0.18, a = [0, 0, 0], b = [1, 1, 1] }\n"
                           "alpha_cutoff = 0.5\n" +
                           sphere(4));
        s.shading = "two_sided = true\n";
        add("alpha_mask", s).reference = false;
    }
    return cases;
}

inline const std::vector<Case>& all_cases() {
    static const std::vector<Case> cases = make_cases();
    return cases;
}

}  // namespace senca::conformance
