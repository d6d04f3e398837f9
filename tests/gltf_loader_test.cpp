// glTF 2.0 loading: small files written here with hand-known contents (node transforms, strips
// and fans, texture coordinates, materials, cameras, lights), the Khronos sample models Debian's
// assimp-testmodels ships, and its malformed files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image_file.h"
#include "shading/surface.h"
#include "scene/gltf_loader.h"
#include "scene/scene_loader.h"
#include "test_support.h"

namespace senca {
namespace {

const std::string kSamples = "/usr/share/assimp/models/glTF2/";

const std::string& dir() {
    static const std::string d = test::scratch_dir();
    return d;
}

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t n = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) n |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) n |= bytes[i + 2];
        out += table[(n >> 18) & 63];
        out += table[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? table[n & 63] : '=';
    }
    return out;
}

template <class T>
void append(std::vector<unsigned char>& buffer, const std::vector<T>& values) {
    const size_t at = buffer.size();
    buffer.resize(at + values.size() * sizeof(T));
    std::memcpy(buffer.data() + at, values.data(), values.size() * sizeof(T));
}

// A glTF with one buffer (a data URI) holding: 4 positions of a unit square in the xy plane, 4
// texcoords, 6 u16 indices (two triangles), then whatever `extra_bytes` adds; `body` supplies
// the JSON after the buffer views and accessors for those.
struct SquareFile {
    std::vector<unsigned char> buffer;
    std::string json_head() const {
        return R"({"asset": {"version": "2.0"},
  "buffers": [{"byteLength": )" +
               std::to_string(buffer.size()) + R"(, "uri": "data:application/octet-stream;base64,)" + base64(buffer) +
               R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],)";
    }
};

SquareFile square() {
    SquareFile f;
    append(f.buffer, std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
    append(f.buffer, std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0});  // glTF: v down, (0, 0) top-left
    append(f.buffer, std::vector<uint16_t>{0, 1, 2, 0, 2, 3});
    return f;
}

std::string write_gltf(const std::string& name, const std::string& text) { return test::write_file(dir(), name, text); }

testing::AssertionResult gltf_fails(const std::string& path, const std::string& part) {
    try {
        load_gltf(path);
    } catch (const InputError& e) {
        if (e.file() != path) return testing::AssertionFailure() << "file is " << e.file();
        if (e.message().find(part) == std::string::npos)
            return testing::AssertionFailure() << "message \"" << e.message() << "\" lacks \"" << part << "\"";
        return testing::AssertionSuccess();
    }
    return testing::AssertionFailure() << "no InputError";
}

TEST(GltfLoader, NodeTransformsTexcoordsMaterialsAndFlatNormals) {
    SquareFile f = square();
    // The square under a parent (translate x+10) and a child (rotate 90 degrees about y,
    // quaternion (0, sin 45, 0, cos 45), scale 2): world x' = 10 + 2 z, z' = -2 x, y' = 2 y.
    const std::string text = f.json_head() + R"(
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "materials": [{"name": "copper", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.5, 0.8],
                 "metallicFactor": 0.7, "roughnessFactor": 0.3}, "emissiveFactor": [0.1, 0.2, 0.3],
                 "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 5}}, "doubleSided": true}],
  "nodes": [{"translation": [10, 0, 0], "children": [1]},
            {"rotation": [0, 0.70710678, 0, 0.70710678], "scale": [2, 2, 2], "mesh": 0}],
  "scenes": [{"nodes": [0]}], "scene": 0})";
    GltfModel m = load_gltf(write_gltf("square.gltf", text));
    ASSERT_EQ(m.mesh.triangle_count(), 2u);
    // No NORMAL: flat normals, three vertices per triangle; the square's +z normal turned by the
    // rotation to +x.
    ASSERT_EQ(m.mesh.vertex_count(), 6u);
    for (const Vec3& n : m.mesh.normals) {
        EXPECT_NEAR(n.x, 1, 1e-6f);
        EXPECT_NEAR(n.y, 0, 1e-6f);
        EXPECT_NEAR(n.z, 0, 1e-6f);
    }
    // Vertex 1 of the file, (1, 0, 0), lands at (10, 0, -2) with texcoord (1, 1 - 1) = (1, 0).
    const Vec3 p = m.mesh.positions[m.mesh.indices[1]];
    EXPECT_NEAR(p.x, 10, 1e-5f);
    EXPECT_NEAR(p.y, 0, 1e-5f);
    EXPECT_NEAR(p.z, -2, 1e-5f);
    const Vec2 uv = m.mesh.texcoords[m.mesh.indices[1]];
    EXPECT_FLOAT_EQ(uv.x, 1);
    EXPECT_FLOAT_EQ(uv.y, 0);  // glTF v = 1 (bottom row) is senca's v = 0
    // Vertex 2, (1, 1, 0) -> (10, 2, -2), glTF uv (1, 0) -> (1, 1).
    const Vec3 q = m.mesh.positions[m.mesh.indices[2]];
    EXPECT_NEAR(q.y, 2, 1e-5f);
    EXPECT_FLOAT_EQ(m.mesh.texcoords[m.mesh.indices[2]].y, 1);
    // The material.
    ASSERT_EQ(m.materials.size(), 1u);
    const Material& mat = m.materials[0];
    EXPECT_EQ(mat.name, "copper");
    EXPECT_EQ(mat.bsdf, ScatteringModel::MetallicRoughness);
    EXPECT_FLOAT_EQ(mat.diffuse.y, 0.6f);
    EXPECT_FLOAT_EQ(mat.opacity, 0.8f);
    EXPECT_FLOAT_EQ(mat.metallic, 0.7f);
    EXPECT_FLOAT_EQ(mat.roughness, 0.3f);
    EXPECT_NEAR(mat.emission.z, 1.5f, 1e-6f);  // 0.3 x emissive strength 5
    EXPECT_TRUE(m.double_sided);
    // Tangents from the texcoords: u increases along the file's x, which the transform turned to -z.
    ASSERT_TRUE(m.mesh.has_tangents());
    EXPECT_NEAR(m.mesh.tangents[0].z, -1, 1e-5f);
}

TEST(GltfLoader, StripsFansCamerasAndLights) {
    SquareFile f = square();
    // Strip 0 1 3 2 and fan 0 1 2 3 both make the square, front faces toward +z.
    append(f.buffer, std::vector<uint16_t>{0, 1, 3, 2, 0, 1, 2, 3});
    std::string text = f.json_head();
    text.replace(text.find(R"({"buffer": 0, "byteOffset": 80, "byteLength": 12}])"),
                 std::string(R"({"buffer": 0, "byteOffset": 80, "byteLength": 12}])").size(),
                 R"({"buffer": 0, "byteOffset": 80, "byteLength": 12},
                  {"buffer": 0, "byteOffset": 92, "byteLength": 8}, {"buffer": 0, "byteOffset": 100, "byteLength": 8}])");
    text.replace(text.find(R"("count": 6, "type": "SCALAR"}],)"), std::string(R"("count": 6, "type": "SCALAR"}],)").size(),
                 R"("count": 6, "type": "SCALAR"},
                {"bufferView": 3, "componentType": 5123, "count": 4, "type": "SCALAR"},
                {"bufferView": 4, "componentType": 5123, "count": 4, "type": "SCALAR"}],)");
    text += R"(
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 3, "mode": 5},
                             {"attributes": {"POSITION": 0}, "indices": 4, "mode": 6}]}],
  "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1, "zfar": 50, "aspectRatio": 2}}],
  "extensions": {"KHR_lights_punctual": {"lights": [
      {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 8, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
      {"type": "directional", "intensity": 3}]}},
  "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0.5, 0.5, 4]},
            {"translation": [0, 5, 0], "rotation": [-0.70710678, 0, 0, 0.70710678],
             "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"extensions": {"KHR_lights_punctual": {"light": 1}}}],
  "scenes": [{"nodes": [0, 1, 2, 3]}]})";
    GltfModel m = load_gltf(write_gltf("strips.gltf", text));
    ASSERT_EQ(m.mesh.triangle_count(), 4u);
    for (size_t t = 0; t < 4; ++t) {  // every triangle counter-clockwise from +z
        const Vec3 a = m.mesh.positions[m.mesh.indices[3 * t]], b = m.mesh.positions[m.mesh.indices[3 * t + 1]],
                   c = m.mesh.positions[m.mesh.indices[3 * t + 2]];
        EXPECT_GT(cross(b - a, c - a).z, 0) << t;
    }
    // No material: glTF's default (white, metallic 1, roughness 1).
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_FLOAT_EQ(m.materials[0].metallic, 1.0f);
    // The camera at (0.5, 0.5, 4) looking down -z, 0.5 rad field of view, aspect 2.
    ASSERT_TRUE(m.camera.has_value());
    EXPECT_NEAR(m.camera->position.z, 4, 1e-6f);
    EXPECT_NEAR(m.camera->forward().z, -1, 1e-6f);
    EXPECT_NEAR(m.camera->fov_y_degrees, 0.5 * 180 / M_PI, 1e-4);
    EXPECT_FLOAT_EQ(m.camera->far, 50);
    ASSERT_TRUE(m.aspect.has_value());
    EXPECT_FLOAT_EQ(*m.aspect, 2);
    // The spot at (0, 5, 0) turned -90 degrees about x: its -z axis points down, -y.
    ASSERT_EQ(m.lights.size(), 2u);
    const Light& spot = m.lights[0];
    EXPECT_EQ(spot.type, LightType::Spot);
    EXPECT_NEAR(spot.position.y, 5, 1e-5f);
    EXPECT_NEAR(spot.direction.y, -1, 1e-5f);
    EXPECT_NEAR(spot.cutoff_degrees, 0.6 * 180 / M_PI, 1e-4);
    EXPECT_NEAR(spot.inner_cutoff_degrees, 0.2 * 180 / M_PI, 1e-4);
    EXPECT_FLOAT_EQ(spot.diffuse.y, 4.0f);  // colour x intensity
    EXPECT_FLOAT_EQ(spot.quadratic_attenuation, 1.0f);
    EXPECT_FLOAT_EQ(spot.constant_attenuation, 0.0f);
    const Light& sun = m.lights[1];
    EXPECT_EQ(sun.type, LightType::Directional);
    EXPECT_NEAR(sun.direction.z, -1, 1e-6f);
    EXPECT_FLOAT_EQ(sun.diffuse.x, 3.0f);
}

TEST(GltfLoader, KhronosSampleModels) {
    // The two-cylinder engine (binary .glb): 121,496 triangles, its own camera (aspect 1).
    Scene engine = load_scene(kSamples + "2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    EXPECT_EQ(engine.mesh.triangle_count(), 121496u);
    EXPECT_EQ(engine.output.width, engine.output.height);
    EXPECT_FALSE(engine.camera_framed);
    EXPECT_EQ(engine.lights.size(), 3u);  // no lights in the file: the three-point defaults
    // The textured box three ways (external files, binary, embedded data URIs): the same mesh.
    for (const char* file : {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb",
                             "BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
        Scene box = load_scene(kSamples + file);
        EXPECT_EQ(box.mesh.triangle_count(), 12u) << file;
        EXPECT_EQ(box.mesh.vertex_count(), 24u) << file;
        EXPECT_TRUE(box.mesh.has_texcoords()) << file;
        EXPECT_TRUE(box.camera_framed) << file;
        const Bounds b = mesh_bounds(box.mesh);
        EXPECT_NEAR(b.extent().x, 1.0f, 1e-5f) << file;
    }
    // ClearCoatTest: 19 materials; "BaseNorm_Base" (material 9) has a normal texture, material 0 none.
    GltfModel coat = load_gltf(kSamples + "ClearCoat-glTF/ClearCoatTest.gltf");
    ASSERT_EQ(coat.materials.size(), 19u);
    EXPECT_EQ(coat.materials[9].name, "BaseNorm_Base");
    EXPECT_TRUE(coat.materials[9].textures.normal);
    EXPECT_FLOAT_EQ(coat.materials[9].textures.normal_scale, 1.0f);
    EXPECT_FALSE(coat.materials[0].textures.normal);
    // Two cameras: the first one met is used.
    GltfModel cameras = load_gltf(kSamples + "cameras/Cameras.gltf");
    ASSERT_TRUE(cameras.camera.has_value());
    EXPECT_EQ(cameras.camera->projection, Projection::Perspective);
    EXPECT_NEAR(cameras.camera->fov_y_degrees, 0.7 * 180 / M_PI, 1e-4);
}

TEST(GltfLoader, BaseColourTexturesAreBound) {
    // BoxTextured's base colour is CesiumLogoFlat.png times a factor of 1: at the centre of
    // texel (x, y) (row 0 at the top, so v = 1 - (y + 0.5) / h in senca's v-up convention) a
    // point lookup is that texel, sRGB-decoded, for the external, binary and embedded files.
    const Image logo = read_image(kSamples + "BoxTextured-glTF/CesiumLogoFlat.png", OutputEncoding::Srgb);
    for (const char* file : {"BoxTextured-glTF/BoxTextured.gltf", "BoxTextured-glTF-Binary/BoxTextured.glb",
                             "BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
        GltfModel m = load_gltf(kSamples + file);
        ASSERT_EQ(m.materials.size(), 1u) << file;
        ASSERT_TRUE(m.materials[0].textures.diffuse) << file;
        for (auto [x, y] : {std::pair{10, 20}, std::pair{100, 37}, std::pair{200, 150}}) {
            ShadingPoint point;
            point.lookup.uv = {(x + 0.5f) / logo.width, 1.0f - (y + 0.5f) / logo.height};
            const Color texel = logo.at(x, y), got = material_at(m.materials[0], point).diffuse;
            EXPECT_NEAR(got.x, texel.x, 1e-5f) << file << " " << x << "," << y;
            EXPECT_NEAR(got.y, texel.y, 1e-5f) << file;
            EXPECT_NEAR(got.z, texel.z, 1e-5f) << file;
        }
    }
}

// The base colour a material gives at glTF texture coordinates (u, v) (v down), point-sampled.
Color base_colour_at(const Material& material, float u, float v) {
    ShadingPoint point;
    point.lookup.uv = {u, 1.0f - v};
    return material_at(material, point).diffuse;
}

TEST(GltfLoader, TextureTransformRotationFollowsTheExtensionsExample) {
    // The extension's example (KHR_texture_transform README): offset [0, 1], rotation pi/2 and
    // scale 0.5 read the lower-left quadrant of the image, turned: uv' = (v / 2, 1 - u / 2) in
    // glTF's coordinates (u right, v down), for u' = u cos r + v sin r, v' = -u sin r + v cos r
    // scaled and offset. On a 4 x 4 image the four texel centres of that quadrant come from
    // the points below (texel (x, y), y from the top).
    Image codes(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) codes.at(x, y) = Color((16 * y + x) / 255.0f, (200 - 10 * x) / 255.0f, (9 * y) / 255.0f);
    write_image(dir() + "/codes.png", codes, OutputEncoding::Linear);  // code values exactly
    const Image texels = read_image(dir() + "/codes.png", OutputEncoding::Srgb);
    SquareFile f = square();
    const std::string text = f.json_head() + R"(
  "extensionsUsed": ["KHR_texture_transform"],
  "images": [{"uri": "codes.png"}], "textures": [{"source": 0}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform":
                 {"offset": [0, 1], "rotation": 1.57079632679, "scale": [0.5, 0.5]}}}}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    GltfModel m = load_gltf(write_gltf("rotated.gltf", text));
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
    struct Case {
        float u, v;
        int x, y;
    };
    for (const Case& c : {Case{0.75f, 0.25f, 0, 2}, Case{0.25f, 0.25f, 0, 3}, Case{0.75f, 0.75f, 1, 2},
                          Case{0.25f, 0.75f, 1, 3}}) {
        // At a texel centre the (trilinear, no footprint: bilinear) lookup is that texel; cos(r)
        // is 5e-12 rather than 0, far below the 1e-5 of an sRGB-decoded code.
        const Color got = base_colour_at(m.materials[0], c.u, c.v), texel = texels.at(c.x, c.y);
        EXPECT_NEAR(got.x, texel.x, 1e-5f) << c.u << "," << c.v;
        EXPECT_NEAR(got.y, texel.y, 1e-5f) << c.u << "," << c.v;
        EXPECT_NEAR(got.z, texel.z, 1e-5f) << c.u << "," << c.v;
    }
}

TEST(GltfLoader, TextureTransformTestSampleTurnsTheArrowToTheCorrectMarker) {
    // TextureTransformTest (Khronos sample, in assimp-testmodels): on the "Rotation" quad
    // (rotation 22.5 degrees about uv (0, 0), its top-left corner) the arrow of Arrow.png, which
    // points from that corner along the diagonal, must point to the green "Correct" marker at
    // uv (0.421, 1.016), not to the red one at (1.016, 0.421) that the opposite direction gives,
    // nor along the diagonal (rotation ignored). 0.45 along each direction lies on the arrow's
    // shaft (black) only for the correct one. The diagonal then reads the white background;
    // the "Error" direction reads uv' = (0.45, 0), the image's top row: its grey border.
    GltfModel m = load_gltf(kSamples + "textureTransform/TextureTransformTest.gltf");
    ASSERT_GE(m.materials.size(), 4u);
    const Material& rotation = m.materials[3];
    ASSERT_EQ(rotation.name, "Rotation");
    const auto grey = [&](float du, float dv) {
        const float length = std::hypot(du, dv);
        const Color c = base_colour_at(rotation, 0.45f * du / length, 0.45f * dv / length);
        return (c.x + c.y + c.z) / 3;
    };
    EXPECT_LT(grey(0.421f, 1.016f), 0.1f);  // "Correct"
    EXPECT_GT(grey(1.016f, 0.421f), 0.5f);  // "Error": rotated the opposite way
    EXPECT_GT(grey(1.0f, 1.0f), 0.9f);      // "Not supported": not rotated
    EXPECT_TRUE(std::find_if(m.warnings.begin(), m.warnings.end(), [](const std::string& w) {
                    return w.find("rotation") != std::string::npos;
                }) == m.warnings.end());
}

TEST(GltfLoader, PrimitivesReadTheTexcoordSetTheirMaterialsTexturesUse) {
    // The square with a second set of texture coordinates, TEXCOORD_1, unlike TEXCOORD_0.
    SquareFile f = square();
    const std::vector<float> set1{0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f};
    append(f.buffer, set1);  // at byte 92
    std::string text = f.json_head();
    const std::string views_end = R"({"buffer": 0, "byteOffset": 80, "byteLength": 12}])";
    text.replace(text.find(views_end), views_end.size(),
                 R"({"buffer": 0, "byteOffset": 80, "byteLength": 12}, {"buffer": 0, "byteOffset": 92, "byteLength": 32}])");
    const std::string accessors_end = R"("count": 6, "type": "SCALAR"}],)";
    text.replace(text.find(accessors_end), accessors_end.size(),
                 R"("count": 6, "type": "SCALAR"}, {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2"}],)");
    write_image(dir() + "/grey.png", Image(2, 2), OutputEncoding::Linear);
    // Material 0: both textures on set 1; material 1: set 1 by KHR_texture_transform's texCoord;
    // material 2 mixes sets 1 and 0. Mesh 3 draws material 0 without a TEXCOORD_1.
    text += R"(
  "extensionsUsed": ["KHR_texture_transform"],
  "images": [{"uri": "grey.png"}], "textures": [{"source": 0}],
  "materials": [
    {"name": "on-one", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1},
                                                 "metallicRoughnessTexture": {"index": 0, "texCoord": 1}}},
    {"name": "overridden", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
                 "extensions": {"KHR_texture_transform": {"texCoord": 1}}}}},
    {"name": "mixed", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}},
     "emissiveTexture": {"index": 0}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 3}, "indices": 2, "material": 0}]},
             {"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 3}, "indices": 2, "material": 1}]},
             {"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "TEXCOORD_1": 3}, "indices": 2, "material": 2}]},
             {"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "nodes": [{"mesh": 0}, {"mesh": 1}, {"mesh": 2}, {"mesh": 3}], "scenes": [{"nodes": [0, 1, 2, 3]}]})";
    GltfModel m = load_gltf(write_gltf("two-sets.gltf", text));
    // No normals: flat ones, so each part has 6 vertices, the file's vertices 0 1 2 0 2 3.
    ASSERT_EQ(m.mesh.vertex_count(), 24u);
    ASSERT_TRUE(m.mesh.has_texcoords());
    const std::vector<float> set0{0, 1, 1, 1, 1, 0, 0, 0};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int part = 0; part < 3; ++part) {
        const std::vector<float>& expected = part < 2 ? set1 : set0;
        for (int k = 0; k < 6; ++k) {
            const Vec2 uv = m.mesh.texcoords[size_t(6 * part + k)];
            EXPECT_FLOAT_EQ(uv.x, expected[size_t(2 * order[k])]) << part << " " << k;
            EXPECT_FLOAT_EQ(uv.y, 1.0f - expected[size_t(2 * order[k] + 1)]) << part << " " << k;  // v flipped
        }
    }
    // The mixing material is named; the primitive without the set its material reads too.
    const auto warned = [&](const std::string& part) {
        return std::any_of(m.warnings.begin(), m.warnings.end(), [&](const std::string& w) { return w.find(part) != std::string::npos; });
    };
    EXPECT_TRUE(warned("material 'mixed' reads texture coordinate sets 0, 1: only TEXCOORD_0 is read"));
    EXPECT_TRUE(warned("lacks the TEXCOORD_1 its material 'on-one' reads"));
    EXPECT_FALSE(warned("'on-one' reads texture coordinate sets"));
    EXPECT_FALSE(warned("'overridden'"));
    // The last part has no texture coordinates: its triangles are marked untextured.
    ASSERT_EQ(m.mesh.textured_triangles.size(), 8u);
    EXPECT_EQ(m.mesh.textured_triangles[0], 1);
    EXPECT_EQ(m.mesh.textured_triangles[7], 0);
}

TEST(GltfLoader, BoxTexcoordsSampleMixesSetsWithAWarningNamingItsMaterial) {
    // boxTexcoords.gltf (assimp-testmodels): base colour on set 0, metallic-roughness on set 1.
    GltfModel m = load_gltf(kSamples + "BoxTexcoords-glTF/boxTexcoords.gltf");
    EXPECT_TRUE(m.mesh.has_texcoords());
    EXPECT_NE(std::find(m.warnings.begin(), m.warnings.end(),
                        "material 'Material' reads texture coordinate sets 0, 1: only TEXCOORD_0 is read; textures on "
                        "other sets use it instead"),
              m.warnings.end());
}

TEST(GltfLoader, CorruptEmbeddedImagesFailNamingTheFileAndTheImage) {
    SquareFile f = square();
    const std::string junk = base64(std::vector<unsigned char>{'n', 'o', 't', ' ', 'a', ' ', 'P', 'N', 'G'});
    const std::string text = f.json_head() + R"(
  "images": [{"uri": "data:image/png;base64,)" + junk + R"("}], "textures": [{"source": 0}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    const std::string path = write_gltf("junk-image.gltf", text);
    EXPECT_TRUE(gltf_fails(path, "image 0: cannot read image: not PNG, JPEG or Radiance HDR data"));
    try {
        load_gltf(path);
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();  // one line
    }
}

TEST(GltfLoader, AsAnObjectInASceneFile) {
    const std::string scene = test::write_file(dir(), "with-gltf.toml",
                                               "[[material]]\nname = \"mine\"\n\n[[object]]\nmesh = \"" + kSamples +
                                                   "BoxTextured-glTF-Binary/BoxTextured.glb\"\nscale = 3\n");
    Scene s = load_scene(scene);
    EXPECT_EQ(s.mesh.triangle_count(), 12u);
    ASSERT_EQ(s.materials.size(), 2u);  // the scene's, then the file's
    EXPECT_EQ(s.mesh.material_ids[0], 1u);
    EXPECT_TRUE(s.materials[1].textures.diffuse);
    EXPECT_NEAR(mesh_bounds(s.mesh).extent().x, 3.0f, 1e-5f);  // the object's scale applies
}

TEST(GltfLoaderErrors, MalformedFilesFailWithTheirReason) {
    EXPECT_TRUE(gltf_fails(kSamples + "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
                           "accessor 2 (POSITION of mesh 0): value 0 is infinite"));
    EXPECT_TRUE(gltf_fails(kSamples + "IndexOutOfRange/IndexOutOfRange.gltf", "is past the last vertex"));
    EXPECT_TRUE(gltf_fails(kSamples + "MissingBin/BoxTextured.gltf", "BoxTextured0.bin"));
    EXPECT_TRUE(gltf_fails(kSamples + "RecursiveNodes/RecursiveNodes.gltf", "a cycle?"));
    EXPECT_TRUE(gltf_fails(kSamples + "TestNoRootNode/SceneWithoutNodes.gltf", "no triangles"));
    EXPECT_TRUE(gltf_fails(dir() + "/absent.glb", "cannot open"));
    EXPECT_TRUE(gltf_fails(write_gltf("syntax.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ }"),
                           "cannot read the glTF file"));
    EXPECT_TRUE(gltf_fails(write_gltf("required.gltf", R"({"asset": {"version": "2.0"},
        "extensionsRequired": ["KHR_draco_mesh_compression"], "extensionsUsed": ["KHR_draco_mesh_compression"]})"),
                           "requires the extension KHR_draco_mesh_compression"));
    // An accessor that reads past its buffer.
    SquareFile f = square();
    std::string text = f.json_head();
    text.replace(text.find(R"("count": 4, "type": "VEC3")"), std::string(R"("count": 4, "type": "VEC3")").size(),
                 R"("count": 40, "type": "VEC3")");
    text += R"("meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    EXPECT_TRUE(gltf_fails(write_gltf("overrun.gltf", text), "reads past the end of its buffer"));
}

// A .glb file (glTF 2.0 section 4.4): the 12-byte header, the JSON chunk (padded with spaces to
// 4 bytes), the binary chunk (padded with zeros).
std::string write_glb(const std::string& name, std::string json, std::vector<unsigned char> bin) {
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin.push_back(0);
    std::vector<unsigned char> out;
    auto u32 = [&](uint32_t v) { append(out, std::vector<uint32_t>{v}); };
    u32(0x46546C67u), u32(2), u32(uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(uint32_t(json.size())), u32(0x4E4F534Au);
    out.insert(out.end(), json.begin(), json.end());
    u32(uint32_t(bin.size())), u32(0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
    return test::write_file(dir(), name, std::string(out.begin(), out.end()));
}

// A .glb of one triangle list of these positions (its accessor claiming `count` of them when
// that is given), its node with `node` (e.g. a translation).
std::string square_glb(const std::string& name, const std::vector<float>& positions, const std::string& node,
                       size_t count = 0) {
    std::vector<unsigned char> bin;
    append(bin, positions);
    const std::string json = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": )" + std::to_string(bin.size()) +
                             R"(}], "bufferViews": [{"buffer": 0, "byteLength": )" + std::to_string(bin.size()) +
                             R"(}], "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" +
                             std::to_string(count ? count : positions.size() / 3) + R"(, "type": "VEC3"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0)" + node + R"(}], "scenes": [{"nodes": [0]}]})";
    return write_glb(name, json, bin);
}

TEST(GltfLoaderErrors, NonFiniteAccessorValuesNameTheAccessorAndTheValue) {
    const float nan = std::nanf("");
    const std::string path = square_glb("nan.glb", {0, 0, 0, 1, 0, 0, 0, 1, nan}, "");
    EXPECT_TRUE(gltf_fails(path, "accessor 0 (POSITION of mesh 0): value 8 is NaN"));
    EXPECT_EQ(test::refusal_by_both_backends(path, path + ": accessor 0 (POSITION of mesh 0): value 8 is NaN"), "");
}

TEST(GltfLoaderErrors, NodeTransformsOutOfTheSupportedRange) {
    // A translation of 1e30: finite, but outside the range every world-space coordinate must be in.
    const std::string far = square_glb("far.glb", {0, 0, 0, 1, 0, 0, 0, 1, 0}, R"(, "translation": [1e30, 0, 0])");
    const std::string message = "node 0 (mesh 0): its world transform takes vertex 0 of a primitive out of range: it is "
                                "at (1e+30, 0, 0), outside the supported range (every coordinate within +-1e18)";
    EXPECT_TRUE(gltf_fails(far, message));
    EXPECT_EQ(test::refusal_by_both_backends(far, far + ": " + message), "");
    // Vertices of 3.4e38 (finite floats) under a scale of 10: beyond float range.
    const std::string big = square_glb("big.glb", {0, 0, 0, 3.4e38f, 0, 0, 0, 1, 0}, R"(, "scale": [10, 10, 10])");
    EXPECT_TRUE(gltf_fails(big, "node 0 (mesh 0): its world transform takes vertex 1 of a primitive out of range: it "
                                "(inf, 0, 0) is infinite"));
    // 1e300 in the JSON is a double beyond float range.
    const std::string huge = square_glb("huge.glb", {0, 0, 0, 1, 0, 0, 0, 1, 0}, R"(, "scale": [1, 1e300, 1])");
    EXPECT_TRUE(gltf_fails(huge, "nodes[0].scale[1] is beyond float range"));
    // Within the range the model loads where its node puts it.
    const GltfModel m = load_gltf(square_glb("near.glb", {0, 0, 0, 1, 0, 0, 0, 1, 0}, R"(, "translation": [1e17, 0, 0])"));
    EXPECT_EQ(m.mesh.positions[0].x, 1e17f);
}

TEST(GltfLoaderErrors, TrianglesOverTheMemoryBudgetAreRefusedFromTheAccessorCounts) {
    // An accessor claiming 30000 positions (10000 triangles, 1.9 MiB at 192 bytes each) over a
    // 1 MiB budget: refused before its data is read (there are only 3 positions in the buffer).
    const std::string path = square_glb("claims.glb", {0, 0, 0, 1, 0, 0, 0, 1, 0}, "", 30000);
    setenv("SENCA_MEMORY_BUDGET_MIB", "1", 1);
    EXPECT_TRUE(gltf_fails(path, "the meshes of 10000 triangles would take 1.9 MiB of memory, over the budget of 1.0 MiB "
                                 "(SENCA_MEMORY_BUDGET_MIB); use a coarser model"));
    unsetenv("SENCA_MEMORY_BUDGET_MIB");
    EXPECT_TRUE(gltf_fails(path, "reads past the end of its buffer"));
}

TEST(GltfLoaderErrors, CamerasAndLightsOutOfRange) {
    SquareFile f = square();
    const std::string text = f.json_head() + R"(
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 2}]}],
  "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
  "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 5e18]}],
  "scenes": [{"nodes": [0, 1]}]})";
    EXPECT_TRUE(gltf_fails(write_gltf("far-camera.gltf", text),
                           "camera 0: its node places it out of range: its position is at (0, 0, 5e+18), outside the "
                           "supported range"));
}

// Debian's assimp-testmodels has one file per wrong JSON type: tinygltf reads each as if the
// property were absent, senca refuses what it would use and warns about what it can do without.
TEST(GltfLoaderErrors, PropertiesOfTheWrongTypeNameTheirJsonPath) {
    const std::string wrong = kSamples + "wrongTypes/";
    EXPECT_TRUE(gltf_fails(wrong + "badArray.gltf", "meshes[0].primitives: expected an array, not an object"));
    EXPECT_TRUE(gltf_fails(wrong + "badObject.gltf", "materials[0].pbrMetallicRoughness: expected an object, not an array"));
    EXPECT_TRUE(gltf_fails(wrong + "badUint.gltf", "materials[0].pbrMetallicRoughness.baseColorTexture.index: expected an "
                                                   "integer >= 0, not the integer -1"));
    EXPECT_TRUE(gltf_fails(wrong + "badNumber.gltf", "materials[0].normalTexture.index: missing (the specification requires it)"));
    EXPECT_TRUE(gltf_fails(wrong + "badExtension.gltf", "materials[0].pbrMetallicRoughness.baseColorTexture.extensions."
                                                        "KHR_texture_transform: expected an object, not a string"));
    EXPECT_TRUE(gltf_fails(kSamples + "SchemaFailures/sceneWrongType.gltf", "scene: expected an integer >= 0, not a string"));
    // A scene's name is only a name: a warning, and the model is drawn.
    const GltfModel named = load_gltf(wrong + "badString.gltf");
    ASSERT_EQ(named.warnings.size(), 1u);
    EXPECT_EQ(named.warnings[0], "scenes[0].name: expected a string, not the integer 42 (ignored)");
    EXPECT_EQ(named.mesh.triangle_count(), 12u);
    // The command: exit 2, the path, no image.
    EXPECT_EQ(test::refusal_by_both_backends(wrong + "badObject.gltf",
                                             wrong + "badObject.gltf: materials[0].pbrMetallicRoughness: expected an "
                                                     "object, not an array"),
              "");
}

TEST(GltfLoader, TruncatedTriangleListsAreDrawnWithAWarning) {
    // TruncatedCube: 35 positions in triangle mode (not a multiple of 3), TruncatedIndexedCube 35 indices.
    const GltfModel m = load_gltf(kSamples + "IncorrectVertexArrays/Cube.gltf");
    auto has = [&](const std::string& w) { return std::find(m.warnings.begin(), m.warnings.end(), w) != m.warnings.end(); };
    EXPECT_TRUE(has("meshes[1].primitives[0] ('TruncatedCube'): 35 vertices in triangle mode are not a multiple of 3 (the "
                    "specification requires it); the last 2 are not drawn"));
    EXPECT_TRUE(has("meshes[5].primitives[0] ('TruncatedIndexedCube'): 35 indices in triangle mode are not a multiple of "
                    "3 (the specification requires it); the last 2 are not drawn"));
    // Cube and IndexedCube (12 triangles each) and the two truncated ones (11 each).
    EXPECT_EQ(m.mesh.triangle_count(), 46u);
}

TEST(GltfLoader, RendersFromTheCommandLine) {
    const std::string out = dir() + "/box.png";
    test::CommandResult r = test::run_senca("render " + kSamples + "BoxTextured-glTF-Binary/BoxTextured.glb -o " + out +
                                            " --size 64x64 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(test::file_exists(out));
    test::CommandResult bad = test::run_senca("render " + kSamples + "IndexOutOfRange/IndexOutOfRange.gltf -o " + dir() +
                                              "/bad.png --quiet");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_FALSE(test::file_exists(dir() + "/bad.png"));
}

}  // namespace
}  // namespace senca
