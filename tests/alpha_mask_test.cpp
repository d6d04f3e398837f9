// Alpha masks (cut-outs, shading/surface.h): a plane with a checker opacity over a floor, seen from
// above, shows the floor through its cut cells and itself in its kept cells, in both backends, and
// its shadow on the floor has holes where the cells are cut; glTF's alphaMode and MTL's map_d
// become masks; a scene file's opacity node needs an alpha_cutoff.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "scene/gltf_loader.h"
#include "scene/obj_loader.h"
#include "scene/scene_loader.h"
#include "shading/surface.h"
#include "test_support.h"
#include "trace/path_tracer.h"

namespace senca {
namespace {

constexpr float kPi = 3.14159265358979f;

// A 4 x 4 floor (red 0.8) seen from straight above (orthographic, 16 pixels per world unit, image
// up = -z), and 1 above it a 2 x 2 plate (green 0.8, red 0.2) whose opacity is a checker of 4 x 4
// cells (0.5 world units, 8 pixels), cut out at 0.5. Pixel (px, py) sees x = (px + 0.5) / 16 - 2,
// z = (py + 0.5) / 16 - 2. No ambient, no specular: a pixel's red is 0.8 or 0.2 times n.l.
// `plate` chooses the plate: "masked", "solid" (the same without its mask) or "none".
std::string lattice_scene(const std::string& sun_direction, bool shadows, const std::string& plate) {
    std::string text =
        "[output]\nwidth = 64\nheight = 64\nencoding = \"linear\"\nsamples = 1\n"
        "[camera]\nprojection = \"orthographic\"\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\n"
        "height = 4\nnear = 0.1\nfar = 20\n"
        "[shading]\nmethod = \"phong\"\nglobal_ambient = [0, 0, 0]\nclamp = false\n"
        "[shadows]\nenabled = " + std::string(shadows ? "true" : "false") + "\n"
        "[[light]]\ntype = \"directional\"\ndirection = " + sun_direction + "\nspecular = [0, 0, 0]\n"
        "[[material]]\nname = \"floor\"\nambient = [0, 0, 0]\ndiffuse = [0.8, 0.1, 0.1]\n"
        "[[material]]\nname = \"plate\"\nambient = [0, 0, 0]\ndiffuse = [0.2, 0.8, 0.1]\n";
    if (plate == "masked")
        text += "opacity = { texture = \"checker\", scale = 4, a = [0, 0, 0], b = [1, 1, 1] }\nalpha_cutoff = 0.5\n";
    text += "[[object]]\nmesh = \"plane\"\nscale = 2\nmaterial = \"floor\"\n";
    // 16 divisions: triangles of 2 pixels, small enough for the rasterizer's block path.
    if (plate != "none")
        text += "[[object]]\nmesh = \"plane\"\ndivisions = 16\ntranslate = [0, 1, 0]\nmaterial = \"plate\"\n";
    return text;
}

Scene scene_from(const std::string& text) { return load_scene(test::write_file(test::scratch_dir(), "scene.toml", text)); }

// The plate's checker at world (x, z): the plane's uv is u = (x + 1) / 2, v = (1 - z) / 2, and the
// checker's b (opacity 1, kept) lies where exactly one of floor(4u), floor(4v) is odd.
bool kept(float x, float z) {
    const int cu = int(std::floor(4.0f * (x + 1.0f) / 2.0f)), cv = int(std::floor(4.0f * (1.0f - z) / 2.0f));
    return ((cu + cv) & 1) == 1;
}
float world_x(int px) { return (px + 0.5f) / 16.0f - 2.0f; }
float world_z(int py) { return (py + 0.5f) / 16.0f - 2.0f; }
// Whether a pixel's centre is at least `margin` pixels inside its 8-pixel cell (cells start at
// multiples of 8 pixels, the plate's and its 45-degree shadow's alike).
bool inside_cell(int p, int margin) { return p % 8 >= margin && p % 8 < 8 - margin; }

Image raster(const Scene& scene) { return Rasterizer(scene).render({}).color; }
Image trace(const Scene& scene) {
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    settings.max_depth = 0;  // direct light only: exactly the raster image's diffuse term over pi
    return trace::PathTracer(scene, settings).render({}).color;
}

TEST(AlphaMask, CutCellsShowTheFloorAndKeptCellsThePlateInBothBackends) {
    // The sun straight down: the floor's red is 0.8 (n.l = 1), the plate's 0.2. Over the plate, a
    // pixel equals the floor-only image where its cell is cut and the unmasked plate's where it is
    // kept. Every sample of a pixel lies inside one cell (cell edges are pixel edges), so the
    // images compare to float rounding: 1e-5. The tracer (direct light, Lambert f = p_d / pi, no
    // noise for a directional light on flat surfaces) gives the raster value over pi, to 1e-5.
    const std::string sun = "[0, -1, 0]";
    const Scene masked = scene_from(lattice_scene(sun, false, "masked"));
    const Scene solid = scene_from(lattice_scene(sun, false, "solid"));
    const Scene floor = scene_from(lattice_scene(sun, false, "none"));
    const Image r_masked = raster(masked), r_solid = raster(solid), r_floor = raster(floor);
    const Image t_masked = trace(masked), t_solid = trace(solid), t_floor = trace(floor);
    int cut = 0, kept_cells = 0;
    for (int py = 16; py < 48; ++py)
        for (int px = 16; px < 48; ++px) {
            const bool keep = kept(world_x(px), world_z(py));
            const Image& r_expected = keep ? r_solid : r_floor;
            const Image& t_expected = keep ? t_solid : t_floor;
            const float red = keep ? 0.2f : 0.8f;
            ASSERT_NEAR(r_masked.at(px, py).x, red, 1e-5f) << px << "," << py;
            ASSERT_NEAR(r_masked.at(px, py).y, r_expected.at(px, py).y, 1e-5f) << px << "," << py;
            ASSERT_NEAR(t_masked.at(px, py).x, red / kPi, 1e-5f) << px << "," << py;
            ASSERT_NEAR(t_masked.at(px, py).y, t_expected.at(px, py).y, 1e-5f) << px << "," << py;
            (keep ? kept_cells : cut)++;
        }
    EXPECT_EQ(cut, 512);  // half of the plate's 32 x 32 pixels
    EXPECT_EQ(kept_cells, 512);
}

TEST(AlphaMask, TheCutOutPlatesShadowHasHolesInBothBackends) {
    // The sun at 45 degrees along +x: plate point (x, 1, z) shadows floor point (x + 1, 0, z), so
    // the floor strip x in (1, 2) beside the plate is shadowed exactly where (x - 1, z) is a kept
    // cell. Lit: red 0.8 n.l = 0.8 / sqrt 2 (over pi traced); shadowed: 0 (no ambient). The shadow
    // map's percentage-closer filter blurs its edges by under a pixel here (a texel is about 0.003
    // world units = 0.05 pixels), so pixels 2 pixels inside a cell are compared, to 1e-4 (the
    // shadow map's depth bias leaves them untouched; the tracer's shadow rays are exact).
    const Scene masked = scene_from(lattice_scene("[1, -1, 0]", true, "masked"));
    const Image r = raster(masked), t = trace(masked);
    const float lit = 0.8f / std::sqrt(2.0f);
    int shadowed = 0, holes = 0;
    for (int py = 16; py < 48; ++py)
        for (int px = 48; px < 64; ++px) {
            if (!inside_cell(px, 2) || !inside_cell(py, 2)) continue;
            const bool in_shadow = kept(world_x(px) - 1.0f, world_z(py));
            const float red = in_shadow ? 0.0f : lit;
            ASSERT_NEAR(r.at(px, py).x, red, 1e-4f) << px << "," << py;
            ASSERT_NEAR(t.at(px, py).x, red / kPi, 1e-4f) << px << "," << py;
            (in_shadow ? shadowed : holes)++;
        }
    EXPECT_EQ(shadowed, 64);  // 2 x 4 cells of 4 x 4 compared pixels each, half of them kept
    EXPECT_EQ(holes, 64);
}

TEST(AlphaMask, APointLightsCubeMapShadowHasTheHolesToo) {
    // A point light 3 above the origin (a cube of perspective maps): plate point (x, 1, z) shadows
    // floor point (1.5 x, 0, 1.5 z). Where the camera sees the floor (through a cut cell or beside
    // the plate), it is dark (no ambient) exactly where (X / 1.5, Z / 1.5) is a kept cell, and
    // otherwise as lit as without the plate: to 1e-4 in the rasterizer, to float rounding (1e-5)
    // in the tracer, whose camera rays are the same in both renders. Floor points whose plate
    // point lies within 0.1 world units (2.4 floor pixels) of a cell edge are skipped: the shadow
    // map's filter blurs the edge there.
    auto with_bulb = [](std::string text) {
        const size_t at = text.find("[[light]]");
        const size_t end = text.find("[[material]]");
        return text.replace(at, end - at, "[[light]]\ntype = \"point\"\nposition = [0, 3, 0]\nspecular = [0, 0, 0]\n");
    };
    const Scene masked = scene_from(with_bulb(lattice_scene("[0, -1, 0]", true, "masked")));
    const Scene floor = scene_from(with_bulb(lattice_scene("[0, -1, 0]", true, "none")));
    const Image r = raster(masked), r_floor = raster(floor), t = trace(masked), t_floor = trace(floor);
    auto near_edge = [](float plate) {
        const float f = (plate + 1.0f) / 0.5f;  // cells of 0.5 from -1
        return std::fabs(f - std::round(f)) * 0.5f < 0.1f;
    };
    int shadowed = 0, lit = 0;
    for (int py = 0; py < 64; ++py)
        for (int px = 0; px < 64; ++px) {
            const float x = world_x(px), z = world_z(py);
            const bool over_plate = std::fabs(x) < 1 && std::fabs(z) < 1;
            if (over_plate && kept(x, z)) continue;  // the camera sees the plate here
            const float sx = x / 1.5f, sz = z / 1.5f;
            if (near_edge(sx) || near_edge(sz)) continue;
            const bool in_shadow = std::fabs(sx) < 1 && std::fabs(sz) < 1 && kept(sx, sz);
            ASSERT_NEAR(r.at(px, py).x, in_shadow ? 0.0f : r_floor.at(px, py).x, 1e-4f) << px << "," << py;
            ASSERT_NEAR(t.at(px, py).x, in_shadow ? 0.0f : t_floor.at(px, py).x, 1e-5f) << px << "," << py;
            (in_shadow ? shadowed : lit)++;
        }
    EXPECT_GT(shadowed, 200);
    EXPECT_GT(lit, 800);
}

TEST(AlphaMask, MaskedTrianglesTakeTheGeneralPathInEveryShadingMethod) {
    // Gouraud and flat colour the same cells as Phong: the floor's red where cut, the plate's where kept.
    for (const char* method : {"gouraud", "flat"}) {
        std::string text = lattice_scene("[0, -1, 0]", false, "masked");
        text.replace(text.find("method = \"phong\""), 16, std::string("method = \"") + method + "\"");
        const Image r = raster(scene_from(text));
        for (int py = 16; py < 48; py += 3)
            for (int px = 16; px < 48; px += 3)
                ASSERT_NEAR(r.at(px, py).x, kept(world_x(px), world_z(py)) ? 0.2f : 0.8f, 1e-5f) << method;
    }
}

TEST(AlphaMask, SurfacePresentComparesAlphaWithTheCutoff) {
    Material m;
    ShadingPoint point;
    EXPECT_TRUE(surface_present(m, point));  // no mask: opaque, whatever the opacity
    m.opacity = 0.0f;
    EXPECT_TRUE(surface_present(m, point));
    m.alpha_cutoff = 0.5f;
    EXPECT_FALSE(surface_present(m, point));
    m.opacity = 0.5f;  // alpha >= cutoff keeps the point (glTF 2.0 section 3.9.4)
    EXPECT_TRUE(surface_present(m, point));
    m.opacity = 0.49f;
    EXPECT_FALSE(surface_present(m, point));
}

TEST(AlphaMask, SceneFileOpacityNodeNeedsACutoffInRange) {
    std::string text = lattice_scene("[0, -1, 0]", false, "masked");
    const std::string without = std::string(text).replace(text.find("alpha_cutoff = 0.5\n"), 19, "");
    try {
        scene_from(without);
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_NE(e.message().find("needs an 'alpha_cutoff'"), std::string::npos) << e.message();
        EXPECT_GT(e.line(), 0);
    }
    const std::string outside = std::string(text).replace(text.find("alpha_cutoff = 0.5"), 18, "alpha_cutoff = 1.5");
    EXPECT_THROW(scene_from(outside), InputError);
    // A constant opacity with a cutoff is allowed: 1 draws the whole plate.
    std::string constant = lattice_scene("[0, -1, 0]", false, "solid");
    constant.replace(constant.find("diffuse = [0.2, 0.8, 0.1]\n"), 26, "diffuse = [0.2, 0.8, 0.1]\nalpha_cutoff = 0.5\n");
    const Scene scene = scene_from(constant);
    EXPECT_NEAR(raster(scene).at(20, 20).x, 0.2f, 1e-5f);
}

// A 2 x 2 RGBA PNG, white, alpha 255 in its top-left and bottom-right texels and 0 in the others.
const char* kCheckerPng =
    "iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAYAAABytg0kAAAAEUlEQVR4nGP4DwEMDCACxAIAgJEN837B/94AAAAASUVORK5CYII=";

// Alpha at senca's uv (v up: texel row 0 of the image is v in (0.5, 1)).
float alpha(const Material& m, float u, float v) {
    ShadingPoint point;
    point.lookup.uv = {u, v};
    return alpha_at(m, point);
}

TEST(AlphaMask, GltfAlphaModes) {
    // No sample model of Debian's assimp-testmodels has alphaMode MASK, so a hand-written file: a
    // triangle and four materials: MASK (cutoff 0.6, factor alpha 0.8, the PNG above), MASK with
    // the default cutoff and a factor alpha of 0.3 (cut everywhere), BLEND (a cut-out at 0.5, with
    // a warning), OPAQUE (no mask, though its texture has alpha). The texture's 8-bit alpha is
    // exact at texel centres: 0.8 x 1 and 0.8 x 0, to 1e-6.
    const std::string buffer = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";  // (0,0,0) (1,0,0) (0,1,0)
    const std::string json = R"({"asset": {"version": "2.0"},
  "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" + buffer + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]}],
  "images": [{"uri": "data:image/png;base64,)" + std::string(kCheckerPng) + R"("}],
  "samplers": [{"magFilter": 9728, "minFilter": 9728}],
  "textures": [{"source": 0, "sampler": 0}],
  "materials": [
    {"name": "mask", "alphaMode": "MASK", "alphaCutoff": 0.6,
     "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.8], "baseColorTexture": {"index": 0}}},
    {"name": "faint", "alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.3]}},
    {"name": "blend", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
    {"name": "opaque", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
    const GltfModel model = load_gltf(test::write_file(test::scratch_dir(), "alpha.gltf", json));
    ASSERT_GE(model.materials.size(), 4u);
    const Material &mask = model.materials[0], &faint = model.materials[1], &blend = model.materials[2],
                   &opaque = model.materials[3];
    ASSERT_TRUE(alpha_masked(mask));
    EXPECT_FLOAT_EQ(mask.alpha_cutoff, 0.6f);
    EXPECT_NEAR(alpha(mask, 0.25f, 0.75f), 0.8f, 1e-6f);  // top-left texel
    EXPECT_NEAR(alpha(mask, 0.75f, 0.75f), 0.0f, 1e-6f);  // top-right
    EXPECT_NEAR(alpha(mask, 0.25f, 0.25f), 0.0f, 1e-6f);  // bottom-left
    EXPECT_NEAR(alpha(mask, 0.75f, 0.25f), 0.8f, 1e-6f);  // bottom-right
    ShadingPoint point;
    point.lookup.uv = {0.25f, 0.75f};
    EXPECT_TRUE(surface_present(mask, point));
    point.lookup.uv = {0.75f, 0.75f};
    EXPECT_FALSE(surface_present(mask, point));
    EXPECT_FLOAT_EQ(faint.alpha_cutoff, 0.5f);  // glTF's default alphaCutoff
    EXPECT_FALSE(surface_present(faint, point));
    EXPECT_FLOAT_EQ(blend.alpha_cutoff, 0.5f);
    EXPECT_NEAR(alpha(blend, 0.25f, 0.75f), 1.0f, 1e-6f);
    EXPECT_FALSE(alpha_masked(opaque));
    EXPECT_FALSE(opaque.textures.opacity);
    EXPECT_TRUE(surface_present(opaque, point));
    bool blend_warned = false;
    for (const std::string& w : model.warnings) {
        EXPECT_EQ(w.find("not drawn"), std::string::npos) << w;
        blend_warned = blend_warned || (w.find("BLEND") != std::string::npos && w.find("cut-out") != std::string::npos);
    }
    EXPECT_TRUE(blend_warned);
}

TEST(AlphaMask, MtlMapDIsACutOutAtHalf) {
    // map_d: a 2 x 2 grey PPM (255, 0 / 0, 255; linear data) times d = 0.8, cut at 0.5; a constant
    // d of 0.3 without a map stays opaque. 8-bit codes are exact: 0.8 and 0, to 1e-6.
    const std::string dir = test::scratch_dir();
    std::string ppm = "P6\n2 2\n255\n";
    for (unsigned char code : {255, 0, 0, 255}) ppm += std::string(3, char(code));
    test::write_file(dir, "mask.ppm", ppm);
    test::write_file(dir, "leaf.mtl", "newmtl leaf\nKd 0.2 0.6 0.1\nd 0.8\nmap_d mask.ppm\n\nnewmtl glass\nd 0.3\n");
    const std::string obj = test::write_file(
        dir, "leaf.obj",
        "mtllib leaf.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
        "usemtl leaf\nf 1/1 2/2 3/3\nusemtl glass\nf 1/1 3/3 2/2\n");
    const ObjModel model = load_obj(obj);
    const Material* leaf = nullptr;
    const Material* glass = nullptr;
    for (const Material& m : model.materials) {
        if (m.name == "leaf") leaf = &m;
        if (m.name == "glass") glass = &m;
    }
    ASSERT_TRUE(leaf && glass);
    for (const std::string& w : model.warnings) EXPECT_EQ(w.find("map_d"), std::string::npos) << w;
    ASSERT_TRUE(alpha_masked(*leaf));
    EXPECT_FLOAT_EQ(leaf->alpha_cutoff, 0.5f);
    EXPECT_NEAR(alpha(*leaf, 0.25f, 0.75f), 0.8f, 1e-6f);
    EXPECT_NEAR(alpha(*leaf, 0.75f, 0.75f), 0.0f, 1e-6f);
    EXPECT_NEAR(alpha(*leaf, 0.75f, 0.25f), 0.8f, 1e-6f);
    EXPECT_FALSE(alpha_masked(*glass));
    EXPECT_FLOAT_EQ(glass->opacity, 0.3f);
}

}  // namespace
}  // namespace senca
