// Three teapots built in code, one per specular exponent, rendered into memory by the
// rasterizer and by the path tracer, then written side by side: senca's C++ API in one page.
//   teapots OUTPUT.png [WIDTH]
#include <senca/senca.h>

#include <cstdio>
#include <string>

namespace api = senca::api;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: teapots OUTPUT.png [WIDTH]\n");
        return 2;
    }
    const int width = argc > 2 ? std::stoi(argv[2]) : 480;
    try {
        api::Scene scene;
        scene.set("camera", api::Table{{"position", {0, 2.4, 9.5}}, {"look_at", {0, 0.5, 0}}, {"fov_y", 30}});
        scene.set("shading.specular", "blinn");
        scene.add("light", api::Table{{"type", "point"}, {"position", {3, 6, 5}}, {"diffuse", {1, 1, 1}}, {"specular", {1, 1, 1}},
                                      {"attenuation", {0, 0, 0.025}}});
        scene.add("light", api::Table{{"type", "directional"}, {"direction", {0.3, -1, -0.5}}, {"diffuse", {0.2, 0.22, 0.3}}});
        const double exponents[] = {5, 30, 200};
        for (int i = 0; i < 3; ++i) {
            const std::string name = "plastic " + std::to_string(i);
            scene.add("material", api::Table{{"name", name}, {"ambient", {0.2, 0.05, 0.04}}, {"diffuse", {0.7, 0.12, 0.1}},
                                             {"specular", {0.6, 0.6, 0.6}}, {"shininess", exponents[i]}});
            scene.add("object", api::Table{{"mesh", "teapot"}, {"material", name}, {"translate", {2.9 * (i - 1), 0, 0}}, {"scale", 0.5}});
        }
        // A floor from arrays: two triangles, counter-clockwise seen from above.
        scene.add_mesh("floor", {{-6, 0, -4, 6, 0, -4, 6, 0, 4, -6, 0, 4}, {}, {}, {0, 2, 1, 0, 3, 2}});
        scene.add("material", api::Table{{"name", "floor"}, {"diffuse", {0.5, 0.5, 0.5}}, {"specular", {0, 0, 0}}});
        scene.add("object", api::Table{{"mesh", "floor"}, {"material", "floor"}});

        api::RenderSettings settings;
        settings.width = width;
        settings.height = width / 2;
        settings.spp = 16;
        const api::Image sheet = api::compare(scene, {"raster", "trace"}, settings);
        api::write_image(argv[1], sheet, api::output_encoding(scene));
        const api::Scene::Summary summary = scene.summary();
        std::printf("%s: %d x %d, %zu triangles, %zu lights (senca %s)\n", argv[1], sheet.width, sheet.height,
                    summary.triangles, summary.lights, api::version());
        return 0;
    } catch (const senca::InputError& e) {
        std::fprintf(stderr, "teapots: %s\n", e.what());
        return 2;
    } catch (const senca::Error& e) {
        std::fprintf(stderr, "teapots: %s\n", e.what());
        return 1;
    }
}
