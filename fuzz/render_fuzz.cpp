// The whole path from a file to an image: the input loaded as a scene, then rendered at 16x16 by
// the rasterizer in each shading method and by the path tracer at one sample per pixel, so that
// a value a loader lets pass is caught where it would do harm. Every pixel must be finite.
//
// The input's first line names its format: "toml", "obj" (an OBJ and its MTL, as in
// obj_mtl_fuzz.cpp), "gltf" or "glb"; the rest is the file.
#include <cmath>

#include "fuzz/fuzz_support.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace {

void check_finite(const senca::Image& image) {
    for (const senca::Color& c : image.pixels)
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    senca::fuzz::limit_memory_budget();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace senca;
    const std::string_view input = fuzz::as_text(data, size);
    const size_t newline = input.find('\n');
    if (newline == std::string_view::npos) return 0;
    const std::string_view format = input.substr(0, newline), file = input.substr(newline + 1);
    std::string path;
    if (format == "obj") path = fuzz::write_obj_with_mtl(file);
    else if (format == "toml" || format == "gltf" || format == "glb") path = fuzz::write_input_file(file, "input." + std::string(format));
    else return 0;

    fuzz::refuse_bad_input([&] {
        LoadOptions load;
        load.width = load.height = 16;
        Scene scene = load_scene(path, load);
        // Small shadow maps and one thread: the render's cost, not the scene's, is what varies
        // between inputs here, and it must stay well inside libFuzzer's time per input.
        scene.shadows.resolution = std::min(scene.shadows.resolution, 64);
        RenderOptions options;
        options.threads = 1;
        for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
            scene.shading.method = method;
            check_finite(make_renderer("raster", scene)->render(options).color);
        }
        RendererSettings settings;
        settings.trace.samples_per_pixel = 1;
        check_finite(make_renderer("trace", scene, settings)->render(options).color);
    });
    return 0;
}
