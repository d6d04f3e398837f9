// Vertex colours drawn as the diffuse colour (scene/vertex_colors.h): a square whose colours vary
// along x under a light straight above, against Lambert's k_d c I cos in flat (centroid and
// provoking vertex), Gouraud and Phong shading and k_d c I cos / pi in the path tracer; the
// loaders' colours (PLY, Collada, glTF COLOR_0 as VEC3 float and VEC4 normalized unsigned byte,
// OBJ's `v x y z r g b`) and the scene file's `vertex_colors = false`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "raster/rasterizer.h"
#include "scene/assimp_loader.h"
#include "scene/gltf_loader.h"
#include "scene/obj_loader.h"
#include "scene/scene_loader.h"
#include "scene/vertex_colors.h"
#include "shading/surface.h"
#include "test_support.h"
#include "texture/node.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

const std::string kModels = "/usr/share/assimp/models/";

constexpr int kSize = 40;          // pixels a side
constexpr float kShown = 2.5f;     // world units a side: the square [-1, 1]^2 and a margin
const Color kDiffuse{0.5f, 0.8f, 1.0f};

// The colour field of the square's vertices: linear in x, so that its interpolation anywhere
// on the square (Gouraud's, Phong's, the path tracer's) is the field itself.
Color color_at(float x) {
    const float u = (x + 1) * 0.5f;
    return {0.25f + 0.5f * u, 0.9f - 0.6f * u, 0.5f};
}

// The world point (x, z) at the centre of pixel (px, py) of test::looking_down(kShown).
float world_x(int px) { return (2 * (px + 0.5f) / kSize - 1) * kShown * 0.5f; }
float world_z(int py) { return -(1 - 2 * (py + 0.5f) / kSize) * kShown * 0.5f; }

// The square y = 0 over [-1, 1]^2 facing +y in two triangles, (v0 v3 v2) where z >= x and
// (v0 v2 v1), its normals +y, its vertex colours color_at(x); no ambient, no specular; a white
// directional light straight down.
Scene colored_square() {
    Scene scene;
    scene.output.width = scene.output.height = kSize;
    scene.camera = test::looking_down(kShown);
    scene.shading.global_ambient = {0, 0, 0};
    scene.shadows.enabled = false;
    Material paint;
    paint.name = "paint";
    paint.ambient = {0, 0, 0};
    paint.diffuse = kDiffuse;
    paint.specular = {0, 0, 0};
    scene.materials.push_back(paint);
    Mesh& mesh = scene.mesh;
    mesh.positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
    mesh.normals.assign(4, Vec3{0, 1, 0});
    for (const Vec3& p : mesh.positions) mesh.colors.push_back(color_at(p.x));
    mesh.indices = {0, 3, 2, 0, 2, 1};
    mesh.material_ids = {0, 0};
    apply_vertex_colors(mesh, scene.materials);
    Light light;
    light.type = LightType::Directional;
    light.direction = {0, -1, 0};
    light.ambient = {0, 0, 0};
    light.diffuse = {1, 1, 1};
    light.specular = {0, 0, 0};
    scene.lights.push_back(light);
    return scene;
}

// Checks every pixel inside the square (and away from its diagonal) against expected(x, z).
template <class Expected>
void expect_pixels(const Image& image, Expected expected, float tolerance, const std::string& what) {
    int checked = 0;
    for (int py = 0; py < kSize; ++py)
        for (int px = 0; px < kSize; ++px) {
            const float x = world_x(px), z = world_z(py);
            if (std::abs(x) > 0.95f || std::abs(z) > 0.95f || std::abs(z - x) < 0.1f) continue;
            const Color want = expected(x, z), got = image.at(px, py);
            ASSERT_NEAR(got.x, want.x, tolerance) << what << " at pixel " << px << ", " << py;
            ASSERT_NEAR(got.y, want.y, tolerance) << what << " at pixel " << px << ", " << py;
            ASSERT_NEAR(got.z, want.z, tolerance) << what << " at pixel " << px << ", " << py;
            ++checked;
        }
    EXPECT_GT(checked, kSize * kSize / 3) << what;
}

Image draw_raster(const Scene& scene) { return Rasterizer(scene).render(RenderOptions{}).color; }

}  // namespace

// The coloured variant: diffuse = scale(constant p_d, vertex-color), ambient alike, inspectable
// as any node; triangles whose colours are all white keep their material.
TEST(VertexColors, MaterialVariantIsAScaleByTheVertexColourNode) {
    Material paint;
    paint.name = "paint";
    paint.diffuse = {0.5f, 0.25f, 1.0f};
    paint.ambient = {0.2f, 0.4f, 0.1f};
    const Material m = vertex_colored_material(paint);
    EXPECT_EQ(m.name, "paint (vertex colours)");
    ASSERT_TRUE(m.textures.diffuse && m.textures.ambient);
    const TextureNodeDescription d = m.textures.diffuse->description();
    EXPECT_EQ(d.kind, TextureNodeKind::Scale);
    ASSERT_EQ(d.inputs.size(), 2u);
    EXPECT_EQ(d.inputs[0].node->description().kind, TextureNodeKind::Constant);
    EXPECT_EQ(d.inputs[1].node->description().kind, TextureNodeKind::VertexColor);
    EXPECT_EQ(texture_node_kind_name(TextureNodeKind::VertexColor), "vertex-color");
    ShadingPoint point;
    point.vertex_color = {0.5f, 1.0f, 0.25f};
    const Material at = material_at(m, point);
    EXPECT_EQ(at.diffuse, (Color{0.25f, 0.25f, 0.25f}));
    EXPECT_EQ(at.ambient, (Color{0.1f, 0.4f, 0.025f}));
    EXPECT_EQ(at.specular, paint.specular);

    // Two triangles, one of white vertices: only the other gets the variant.
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {2, 2, 0}};
    mesh.colors = {Color(1.0f), Color(1.0f), Color(1.0f), {1, 0, 0}, Color(1.0f), Color(1.0f)};
    mesh.indices = {0, 1, 2, 3, 4, 5};
    mesh.material_ids = {0, 0};
    std::vector<Material> materials = {paint};
    apply_vertex_colors(mesh, materials);
    ASSERT_EQ(materials.size(), 2u);
    EXPECT_EQ(mesh.material_ids, (std::vector<uint32_t>{0, 1}));
    EXPECT_EQ(materials[1].name, "paint (vertex colours)");
    // A mesh without colours is left alone.
    Mesh plain = mesh;
    plain.colors.clear();
    plain.material_ids = {0, 0};
    apply_vertex_colors(plain, materials);
    EXPECT_EQ(materials.size(), 2u);
    EXPECT_EQ(plain.material_ids, (std::vector<uint32_t>{0, 0}));
}

// Colours follow the mesh through copies, appends (white for a mesh without) and transforms.
TEST(VertexColors, MeshOperationsKeepTheColours) {
    Mesh a;
    a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    a.colors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    a.indices = {0, 1, 2};
    a.material_ids = {0};
    EXPECT_TRUE(a.has_colors());
    const uint32_t copy = copy_vertex(a, 1);
    EXPECT_EQ(a.colors[copy], (Color{0, 1, 0}));
    Mesh b = a;
    b.colors.clear();
    Mesh joined = b;
    append_mesh(joined, a);
    ASSERT_TRUE(joined.has_colors());
    EXPECT_EQ(joined.colors[0], Color(1.0f));
    EXPECT_EQ(joined.colors[4], (Color{1, 0, 0}));
    transform_mesh(joined, Mat4::scale({-1, 1, 1}));
    EXPECT_EQ(joined.colors[5], (Color{0, 1, 0}));
}

// Lambert under the light straight above (n.l = 1): k_d c in every method, c where it is taken.
TEST(VertexColors, RasterMethodsDrawKdTimesTheColour) {
    Scene scene = colored_square();
    ASSERT_EQ(scene.materials.size(), 2u);  // paint and its coloured variant
    const auto interpolated = [](float x, float) { return kDiffuse * color_at(x); };
    scene.shading.method = ShadingMethod::Phong;
    expect_pixels(draw_raster(scene), interpolated, 2e-5f, "phong");
    scene.shading.method = ShadingMethod::Gouraud;
    expect_pixels(draw_raster(scene), interpolated, 2e-5f, "gouraud");
    scene.shading.method = ShadingMethod::Flat;
    // The centroid of (v0 v3 v2) is at x = -1/3, of (v0 v2 v1) at x = 1/3.
    expect_pixels(draw_raster(scene), [](float x, float z) { return kDiffuse * color_at(z > x ? -1.0f / 3 : 1.0f / 3); }, 2e-5f,
                  "flat");
    scene.shading.flat = FlatSource::ProvokingVertex;  // the last vertex: v2 and v1, both at x = 1
    expect_pixels(draw_raster(scene), [](float, float) { return kDiffuse * color_at(1); }, 2e-5f, "flat provoking vertex");
    // Supersampled and in perspective the colour is the same field.
    scene.shading.method = ShadingMethod::Phong;
    scene.output.samples = 4;
    expect_pixels(draw_raster(scene), interpolated, 2e-5f, "phong 4 samples");
}

// The path tracer's Lambertian BRDF k_d c / pi at the hit, under irradiance 1 (direct light only);
// the box filter's mean of a linear field over the pixel is its value at the centre.
TEST(VertexColors, PathTracerDrawsKdTimesTheColourOverPi) {
    const Scene scene = colored_square();
    trace::TraceSettings settings;
    settings.samples_per_pixel = 16;
    settings.max_depth = 0;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    const float pi = 3.14159265358979f;
    expect_pixels(image, [&](float x, float) { return kDiffuse * color_at(x) * (1 / pi); }, 2e-4f, "trace");
}

// PLY: float-color.ply's one triangle is blue (0, 0, 1) at every vertex, its material assimp's
// default: white where it has vertex colours, so the triangle is drawn blue.
TEST(VertexColors, PlyColoursAreDrawn) {
    LoadOptions small;
    small.width = 64, small.height = 48;
    const Scene scene = load_scene(kModels + "PLY/float-color.ply", small);
    ASSERT_TRUE(scene.mesh.has_colors());
    for (const Color& c : scene.mesh.colors) EXPECT_EQ(c, (Color{0, 0, 1}));
    for (const std::string& w : scene.warnings) EXPECT_EQ(w.find("vertex colours"), std::string::npos) << w;
    const Material& drawn = scene.materials[scene.mesh.material_ids[0]];
    EXPECT_TRUE(drawn.textures.diffuse);
    ShadingPoint point;
    point.vertex_color = {0, 0, 1};
    EXPECT_EQ(material_at(drawn, point).diffuse, (Color{0, 0, 1}));  // a white diffuse times blue
    const Image image = draw_raster(scene);
    int covered = 0;
    for (const Color& c : image.pixels) {
        if (c.x + c.y + c.z == 0) continue;
        ++covered;
        EXPECT_GT(c.z, 0.2f);
        EXPECT_LT(c.x, 0.5f * c.z);  // blue: red and green are the specular highlight alone
        EXPECT_NEAR(c.x, c.y, 1e-6f);
    }
    EXPECT_GT(covered, 64 * 48 / 20);
}

// Collada: kwxport_test_vcolors.dae has per-vertex colours of several hues; they are read.
TEST(VertexColors, ColladaColoursAreRead) {
    const AssimpModel model = load_assimp(kModels + "Collada/kwxport_test_vcolors.dae");
    ASSERT_TRUE(model.mesh.has_colors());
    Color lo(1e9f), hi(-1e9f);
    for (const Color& c : model.mesh.colors) lo = min(lo, c), hi = max(hi, c);
    EXPECT_GT(hi.x - lo.x, 0.5f);
    EXPECT_GT(hi.y - lo.y, 0.5f);
}

namespace {

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[v & 63] : '=';
    }
    return out;
}

template <class T>
void put(std::vector<unsigned char>& out, const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    out.insert(out.end(), p, p + sizeof(T));
}

// A glTF of the square (normals +y), its COLOR_0 color_at(x) as VEC3 floats, or as VEC4
// normalized unsigned bytes of the codes given, and a material of base colour factor kDiffuse.
std::string square_gltf(bool bytes, const unsigned char codes[4][4] = nullptr) {
    const float positions[4][3] = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
    std::vector<unsigned char> data;
    for (const auto& p : positions)
        for (float c : p) put(data, c);
    for (int i = 0; i < 4; ++i)
        for (float c : {0.0f, 1.0f, 0.0f}) put(data, c);
    const size_t color_offset = data.size();
    if (bytes) {
        for (int i = 0; i < 4; ++i)
            for (int c = 0; c < 4; ++c) data.push_back(codes[i][c]);
    } else {
        for (const auto& p : positions) {
            const Color c = color_at(p[0]);
            for (float v : {c.x, c.y, c.z}) put(data, v);
        }
    }
    const size_t index_offset = data.size();
    for (uint16_t i : {0, 3, 2, 0, 2, 1}) put(data, i);
    const size_t color_length = index_offset - color_offset;
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "COLOR_0": 2}, "indices": 3, "material": 0}]}],
  "materials": [{"name": "paint", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.8, 1.0, 1.0], "metallicFactor": 0}}],
  "buffers": [{"byteLength": )" + std::to_string(data.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
           base64(data) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                  {"buffer": 0, "byteOffset": )" + std::to_string(color_offset) + R"(, "byteLength": )" +
           std::to_string(color_length) + R"(},
                  {"buffer": 0, "byteOffset": )" + std::to_string(index_offset) + R"(, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [-1, 0, -1], "max": [1, 0, 1]},
                {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
                {"bufferView": 1, "componentType": )" + std::string(bytes ? "5121, \"normalized\": true" : "5126") +
           R"(, "count": 4, "type": ")" + (bytes ? "VEC4" : "VEC3") + R"("},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
}

// A scene file drawing MESH with material paint (k_d kDiffuse, no ambient or specular) under
// the light straight above, seen as test::looking_down(kShown) sees it.
std::string square_scene(const std::string& mesh, const std::string& object_keys = "", const std::string& method = "phong") {
    return R"([output]
width = 40
height = 40
background = [0, 0, 0]
encoding = "linear"

[camera]
projection = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 2.5

[shading]
method = ")" + method + R"("
global_ambient = [0, 0, 0]

[shadows]
enabled = false

[[light]]
type = "directional"
direction = [0, -1, 0]
ambient = [0, 0, 0]
diffuse = [1, 1, 1]
specular = [0, 0, 0]

[[material]]
name = "paint"
ambient = [0, 0, 0]
diffuse = [0.5, 0.8, 1.0]
specular = [0, 0, 0]

[[object]]
mesh = ")" + mesh + R"("
material = "paint"
)" + object_keys;
}

}  // namespace

// glTF COLOR_0 as VEC3 floats: read as they are, drawn as base colour factor x COLOR_0.
TEST(VertexColors, GltfColourAsFloats) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "square.gltf", square_gltf(false));
    const GltfModel model = load_gltf(path);
    ASSERT_TRUE(model.mesh.has_colors());
    for (size_t v = 0; v < model.mesh.vertex_count(); ++v)
        EXPECT_EQ(model.mesh.colors[v], color_at(model.mesh.positions[v].x)) << v;
    // As a model: its material times the colour (the base colour factor x COLOR_0).
    const Scene scene = load_scene(path);
    const Material& drawn = scene.materials[scene.mesh.material_ids[0]];
    ShadingPoint point;
    point.vertex_color = {0.5f, 0.25f, 1.0f};
    EXPECT_EQ(material_at(drawn, point).diffuse, (Color{0.25f, 0.2f, 1.0f}));
    // As an object with the scene's material: Lambert k_d c.
    const std::string scene_path = test::write_file(dir, "scene.toml", square_scene("square.gltf"));
    expect_pixels(draw_raster(load_scene(scene_path)), [](float x, float) { return kDiffuse * color_at(x); }, 2e-5f, "gltf float");
}

// glTF COLOR_0 as VEC4 normalized unsigned bytes: code / 255, the alpha not read.
TEST(VertexColors, GltfColourAsNormalizedBytes) {
    const unsigned char codes[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 128}, {0, 0, 255, 0}, {51, 102, 204, 255}};
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "square.gltf", square_gltf(true, codes));
    const GltfModel model = load_gltf(path);
    ASSERT_TRUE(model.mesh.has_colors());
    ASSERT_EQ(model.mesh.vertex_count(), 4u);
    for (int v = 0; v < 4; ++v)
        for (int c = 0; c < 3; ++c) EXPECT_EQ((&model.mesh.colors[size_t(v)].x)[c], codes[v][c] / 255.0f) << v << " " << c;
    // A pixel on the diagonal v0 v2 (red at x = -1, blue at x = 1): Phong's colour there is
    // theirs interpolated along it, whichever triangle the pixel is in.
    const std::string scene_path = test::write_file(dir, "scene.toml", square_scene("square.gltf"));
    const Image image = draw_raster(load_scene(scene_path));
    const float x = world_x(10), t = (x + 1) / 2;  // pixel (10, 10) is at x = z = -0.59375
    ASSERT_EQ(world_z(10), x);
    const Color along = Color{1, 0, 0} * (1 - t) + Color{0, 0, 1} * t;
    const Color got = image.at(10, 10), want = kDiffuse * along;
    EXPECT_NEAR(got.x, want.x, 1e-5f);
    EXPECT_NEAR(got.y, want.y, 1e-5f);
    EXPECT_NEAR(got.z, want.z, 1e-5f);
    // Integers that are not normalized are refused, naming the file.
    std::string text = square_gltf(true, codes);
    text.replace(text.find("5121, \"normalized\": true"), std::strlen("5121, \"normalized\": true"), "5121");
    const std::string bad = test::write_file(dir, "bad.gltf", text);
    try {
        load_gltf(bad);
        FAIL() << "not refused";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.gltf"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("COLOR_0"), std::string::npos) << e.what();
    }
}

namespace {

// The square as an OBJ, each v with its colour color_at(x) (or none).
std::string square_obj(bool colors) {
    std::string text;
    const float p[4][3] = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
    for (const auto& v : p) {
        text += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]);
        if (colors) {
            const Color c = color_at(v[0]);
            char buffer[96];
            std::snprintf(buffer, sizeof buffer, " %.9g %.9g %.9g", c.x, c.y, c.z);
            text += buffer;
        }
        text += "\n";
    }
    text += "vn 0 1 0\nf 1//1 4//1 3//1\nf 1//1 3//1 2//1\n";
    return text;
}

}  // namespace

// OBJ's `v x y z r g b`: read where every v has them, drawn as k_d c; vertex_colors = false
// draws the material alone.
TEST(VertexColors, ObjColoursAndTurningThemOff) {
    const std::string dir = test::scratch_dir();
    const std::string path = test::write_file(dir, "square.obj", square_obj(true));
    const ObjModel model = load_obj(path);
    ASSERT_TRUE(model.mesh.has_colors());
    for (size_t v = 0; v < model.mesh.vertex_count(); ++v)
        EXPECT_EQ(model.mesh.colors[v], color_at(model.mesh.positions[v].x)) << v;
    EXPECT_FALSE(load_obj(test::write_file(dir, "plain.obj", square_obj(false))).mesh.has_colors());

    for (const char* method : {"flat", "gouraud", "phong"}) {
        SCOPED_TRACE(method);
        const Scene on = load_scene(test::write_file(dir, "on.toml", square_scene("square.obj", "", method)));
        const bool flat = std::string(method) == "flat";
        expect_pixels(draw_raster(on), [&](float x, float z) { return kDiffuse * color_at(flat ? (z > x ? -1.0f / 3 : 1.0f / 3) : x); },
                      2e-5f, "obj colours");
        const Scene off = load_scene(test::write_file(dir, "off.toml", square_scene("square.obj", "vertex_colors = false\n", method)));
        EXPECT_FALSE(off.mesh.has_colors());
        EXPECT_EQ(off.materials.size(), 1u);
        expect_pixels(draw_raster(off), [](float, float) { return kDiffuse; }, 2e-5f, "vertex_colors = false");
    }
    // A colour that is not one is refused at its line.
    const std::string bad = test::write_file(dir, "bad.obj", "v 0 0 0 1 1 1\nv 1 0 0 1 -2 1\nv 0 0 1 1 1 1\nf 1 2 3\n");
    try {
        load_obj(bad);
        FAIL() << "not refused";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.obj:2:"), std::string::npos) << e.what();
    }
    // vertex_colors must be a boolean.
    const std::string wrong = test::write_file(dir, "wrong.toml", square_scene("square.obj", "vertex_colors = \"no\"\n"));
    EXPECT_THROW(load_scene(wrong), InputError);
}

// The command draws a coloured PLY (exit status 0, an image).
TEST(VertexColors, CommandRendersTheColouredPly) {
    const std::string out = test::scratch_dir() + "/fc.png";
    const test::CommandResult r = test::run_senca("render " + kModels + "PLY/float-color.ply -o " + out + " --size 64x48 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(test::file_exists(out));
    EXPECT_EQ(r.output.find("vertex colours are not drawn"), std::string::npos) << r.output;
}
