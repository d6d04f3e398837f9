// The path tracer's scattering models from the scene file: lossless ones vanish in a furnace.
#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"
#include "test_support.h"
#include "trace/path_tracer.h"

using namespace senca;

namespace {

// A camera at the centre of a closed sphere of radius 10 (winding reversed: its fronts face
// inward) that emits Le and reflects nothing, with an object in front of the camera.
Scene emitting_enclosure(Color le, const Material& object_material) {
    Scene scene;
    scene.output.width = scene.output.height = 16;
    scene.camera.position = {0, 0, 0};
    scene.camera.look_at = {0, 0, -1};
    scene.camera.fov_y_degrees = 60;
    scene.camera.near = 0.1f;
    scene.camera.far = 100;
    Material emitter;
    emitter.diffuse = {0, 0, 0};
    emitter.emission = le;
    scene.materials = {emitter, object_material};
    Mesh enclosure = make_icosphere(3);
    transform_mesh(enclosure, Mat4::scale({10, 10, 10}));
    for (size_t t = 0; t < enclosure.triangle_count(); ++t)
        std::swap(enclosure.indices[3 * t + 1], enclosure.indices[3 * t + 2]);
    Mesh object = make_icosphere(3);
    transform_mesh(object, Mat4::translate({0, 0, -4}) * Mat4::scale({1.5f, 1.5f, 1.5f}));
    object.material_ids.assign(object.triangle_count(), 1);
    append_mesh(enclosure, object);
    // Flat facets: with interpolated normals a reflected or refracted direction near the
    // silhouette can point into the facet it leaves (the shading-normal problem), and such a
    // path ends; the point here is the scattering models, not that approximation.
    enclosure.normals.clear();
    scene.mesh = enclosure;
    return scene;
}

// Without Russian roulette each path ends on the emitter with throughput exactly 1 (mirror
// reflectance 1; glass: reflection 1, refraction 1/eta^2 in and eta^2 out), so every pixel is
// Le. The only loss would be a path still bouncing after max_depth: light caught by total
// internal reflection between the facets can bounce dozens of times (at max_depth 64 about
// 0.4 % of paths were cut, visible at 16 spp), so max_depth is far above that.
void expect_invisible(const Material& m) {
    const Color le{1.0f, 0.5f, 0.25f};
    Scene scene = emitting_enclosure(le, m);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 16;
    settings.max_depth = 2000;  // light caught by total internal reflection between facets bounces long
    settings.roulette_depth = 100000;  // off: roulette would make single paths 0 or 1/q, noise not loss
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    for (int y = 0; y < scene.output.height; ++y)
        for (int x = 0; x < scene.output.width; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(image.at(x, y)[c], le[c], 0.005f * le[c]) << "pixel " << x << "," << y;
}

}  // namespace

TEST(Scattering, PerfectMirrorVanishesInAFurnace) {
    Material mirror;
    mirror.bsdf = ScatteringModel::Mirror;
    mirror.specular = {1, 1, 1};
    expect_invisible(mirror);
}

TEST(Scattering, GlassVanishesInAFurnace) {
    for (float ior : {1.33f, 1.5f, 2.4f}) {
        SCOPED_TRACE(ior);
        Material glass;
        glass.bsdf = ScatteringModel::Glass;
        glass.ior = ior;
        expect_invisible(glass);
    }
}

TEST(Scattering, TintedMirrorReflectsItsColour) {
    // A mirror of reflectance (0.5, 0.25, 1) in the same furnace: where the camera sees the
    // sphere, the pixel is Le times the reflectance; around it, Le.
    Material mirror;
    mirror.bsdf = ScatteringModel::Mirror;
    mirror.specular = {0.5f, 0.25f, 1.0f};
    Scene scene = emitting_enclosure({1, 1, 1}, mirror);
    trace::TraceSettings settings;
    settings.samples_per_pixel = 4;
    const Image image = trace::PathTracer(scene, settings).render({}).color;
    const Color centre = image.at(8, 8), corner = image.at(0, 0);
    EXPECT_NEAR(centre.x, 0.5f, 1e-3f);
    EXPECT_NEAR(centre.y, 0.25f, 1e-3f);
    EXPECT_NEAR(centre.z, 1.0f, 1e-3f);
    EXPECT_NEAR(corner.y, 1.0f, 1e-3f);
}

TEST(Scattering, SceneFileKeys) {
    std::string dir = test::scratch_dir();
    std::string path = test::write_file(dir, "s.toml",
                                        "[[material]]\nname = \"steel\"\nbsdf = \"conductor\"\nspecular = [0.9, 0.9, 0.9]\n"
                                        "roughness = 0.3\n\n"
                                        "[[material]]\nname = \"water\"\nbsdf = \"glass\"\nior = 1.33\n");
    Scene scene = load_scene(path);
    ASSERT_EQ(scene.materials.size(), 2u);
    EXPECT_EQ(scene.materials[0].bsdf, ScatteringModel::Conductor);
    EXPECT_FLOAT_EQ(scene.materials[0].roughness, 0.3f);
    EXPECT_EQ(scene.materials[1].bsdf, ScatteringModel::Glass);
    EXPECT_FLOAT_EQ(scene.materials[1].ior, 1.33f);
    // Bad values name the line.
    std::string bad = test::write_file(dir, "bad.toml", "[[material]]\nname = \"x\"\nbsdf = \"glas\"\n");
    try {
        load_scene(bad);
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(std::string(e.what()).find("glass"), std::string::npos) << e.what();
    }
    std::string bad_ior = test::write_file(dir, "ior.toml", "[[material]]\nname = \"x\"\nior = 0.5\n");
    EXPECT_THROW(load_scene(bad_ior), InputError);
}
