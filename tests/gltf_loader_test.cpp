// glTF 2.0 loading: small files written here with hand-known contents (node transforms, strips
// and fans, texture coordinates, materials, cameras, lights), the Khronos sample models Debian's
// assimp-testmodels ships, and its malformed files.
#include <gtest/gtest.h>

#include <cmath>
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
    EXPECT_TRUE(gltf_fails(kSamples + "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "NaN or infinity"));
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
