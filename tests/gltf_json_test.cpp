// The glTF JSON check (scene/gltf_json.h): wrong types senca reads are errors naming their JSON
// path, wrong types it can do without are warnings.
#include "scene/gltf_json.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"

namespace senca {
namespace {

std::string error_of(const std::string& json) {
    try {
        check_gltf_json("m.gltf", json);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

TEST(GltfJson, WrongTypesSencaReadsAreErrors) {
    EXPECT_EQ(error_of(R"({"nodes": [{"translation": [0, "1", 0]}]})"),
              "m.gltf: nodes[0].translation[1]: expected a number, not a string");
    EXPECT_EQ(error_of(R"({"nodes": [{"scale": [1, 1]}]})"), "m.gltf: nodes[0].scale: expected 3 numbers, not 2");
    EXPECT_EQ(error_of(R"({"nodes": [{"mesh": -1}]})"), "m.gltf: nodes[0].mesh: expected an integer >= 0, not the integer -1");
    EXPECT_EQ(error_of(R"({"nodes": [{"mesh": 1.5}]})"), "m.gltf: nodes[0].mesh: expected an integer >= 0, not the number 1.5");
    EXPECT_EQ(error_of(R"({"meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 9}]}]})"),
              "m.gltf: meshes[0].primitives[0].mode: expected a primitive mode 0..6, not 9");
    EXPECT_EQ(error_of(R"({"meshes": [{"primitives": [{}]}]})"),
              "m.gltf: meshes[0].primitives[0].attributes: missing (the specification requires it)");
    EXPECT_EQ(error_of(R"({"materials": [{"alphaMode": "mask"}]})"),
              "m.gltf: materials[0].alphaMode: expected \"OPAQUE\", \"MASK\" or \"BLEND\", not \"mask\"");
    EXPECT_EQ(error_of(R"({"materials": [{"emissiveTexture": {"index": 0, "texCoord": "0"}}]})"),
              "m.gltf: materials[0].emissiveTexture.texCoord: expected an integer >= 0, not a string");
    EXPECT_EQ(error_of(R"({"extensions": {"KHR_lights_punctual": {"lights": [{"color": [1, 1, true]}]}}})"),
              "m.gltf: extensions.KHR_lights_punctual.lights[0].color[2]: expected a number, not a boolean");
    EXPECT_EQ(error_of(R"({"materials": [{"extensions": {"KHR_materials_emissive_strength": []}}]})"),
              "m.gltf: materials[0].extensions.KHR_materials_emissive_strength: expected an object, not an array");
    EXPECT_EQ(error_of(R"([1, 2])"), "m.gltf: the glTF JSON must be an object, not an array");
}

TEST(GltfJson, WrongTypesSencaDoesWithoutAreWarnings) {
    const std::vector<std::string> warnings = check_gltf_json("m.gltf", R"({"meshes": [{"name": 7, "primitives": []}],
        "accessors": [{"componentType": 5126, "count": 1, "type": "SCALAR", "min": ["a"]}],
        "extensions": {"EXT_unknown": 3}})");
    ASSERT_EQ(warnings.size(), 3u);
    EXPECT_EQ(warnings[0], "meshes[0].name: expected a string, not the integer 7 (ignored)");
    EXPECT_EQ(warnings[1], "accessors[0].min[0]: expected a number, not a string (ignored)");
    EXPECT_EQ(warnings[2], "extensions.EXT_unknown: expected an object, not the integer 3 (ignored)");
    // Not JSON at all: left to tinygltf, which says where.
    EXPECT_TRUE(check_gltf_json("m.gltf", "{ nodes: ").empty());
}

}  // namespace
}  // namespace senca
