// The `senca` command: render, compare and info.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <optional>
#include <regex>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/progress_bar.h"
#include "core/error.h"
#include "core/image_file.h"
#include "core/text.h"
#include "raster/rasterizer.h"
#include "scene/scene_loader.h"
#include "trace/path_tracer.h"

namespace senca {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// Options shared by `render` and `compare`; empty ones leave the scene's value.
struct RenderFlags {
    std::string input, output, size, shading, specular;
    int samples = 0, threads = 0, repeat = 1;
    bool quiet = false, passes = false;
    // `render` only: the backend and the path tracer's settings.
    std::string backend = "raster";
    int spp = 64, max_depth = 8;
    uint32_t seed = 0;
};

void add_common_flags(CLI::App& command, RenderFlags& flags, bool with_shading) {
    command.add_option("input", flags.input, "scene file (.toml) or mesh (.obj)")->required();
    command.add_option("-o,--output", flags.output, "output image: .png, .ppm or .exr")->required();
    command.add_option("--size", flags.size, "image size WxH, e.g. 1920x1080");
    if (with_shading)
        command.add_option("--shading", flags.shading, "surface rendering method")
            ->check(CLI::IsMember({"flat", "gouraud", "phong"}));
    command.add_option("--specular", flags.specular, "specular term: phong (r.v) or blinn (n.h)")
        ->check(CLI::IsMember({"phong", "blinn"}));
    command.add_option("--samples", flags.samples, "supersamples per pixel: 1, 4 or 16")
        ->check(CLI::Validator(
            [](std::string& value) {
                return value == "1" || value == "4" || value == "16" ? std::string()
                                                                       : "must be 1, 4 or 16, not '" + value + "'";
            },
            "1|4|16"));
    command.add_option("--threads", flags.threads, "worker threads (0: one per core)")->check(CLI::Range(0, 1024));
    command.add_flag("--quiet", flags.quiet, "no progress bar");
}

// Applies the command-line overrides to a loaded scene.
void apply_flags(Scene& scene, const RenderFlags& flags) {
    if (!flags.size.empty()) {
        std::smatch m;
        if (!std::regex_match(flags.size, m, std::regex(R"((\d{1,6})x(\d{1,6}))")))
            throw InputError("--size: expected WIDTHxHEIGHT, e.g. 800x600, got '" + flags.size + "'");
        int w = std::stoi(m[1]), h = std::stoi(m[2]);
        if (w < 1 || h < 1 || w > 16384 || h > 16384 || double(w) * h > 64e6)
            throw InputError("--size: " + flags.size + " is out of range (1..16384 per side, at most 64 Mpixels)");
        scene.output.width = w;
        scene.output.height = h;
        if (scene.camera_framed) frame_camera(scene);  // fit the new aspect ratio
    }
    if (flags.shading == "flat") scene.shading.method = ShadingMethod::Flat;
    if (flags.shading == "gouraud") scene.shading.method = ShadingMethod::Gouraud;
    if (flags.shading == "phong") scene.shading.method = ShadingMethod::Phong;
    if (flags.specular == "phong") scene.shading.specular = SpecularModel::Phong;
    if (flags.specular == "blinn") scene.shading.specular = SpecularModel::Blinn;
    if (flags.samples) scene.output.samples = flags.samples;
}

void print_warnings(const Scene& scene, const RenderFlags& flags) {
    if (flags.quiet) return;
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "senca: warning: %s\n", w.c_str());
}

// "out.png" + "ambient" -> "out-ambient.png"
std::string pass_path(const std::string& output, const std::string& pass) {
    std::filesystem::path p(output);
    return (p.parent_path() / (p.stem().string() + "-" + pass + p.extension().string())).string();
}

template <class Renderer>
void render_frame(const Renderer& rasterizer, const RenderFlags& flags, bool passes, const std::string& label,
                  RenderOutput& frame) {
    ProgressBar bar(label, !flags.quiet);
    RenderOptions options;
    options.threads = flags.threads;
    options.passes = passes;
    options.progress = [&bar](float f) { bar.update(f); };
    if constexpr (std::is_same_v<Renderer, Rasterizer>)
        rasterizer.render(options, frame);  // reuses the frame's images
    else
        frame = rasterizer.render(options);
}

int run_render(const RenderFlags& flags) {
    check_output_path(flags.output);  // a bad output name fails before the work
    auto load_start = Clock::now();
    Scene scene = load_scene(flags.input);
    apply_flags(scene, flags);
    print_warnings(scene, flags);
    const bool trace = flags.backend == "trace";
    if (trace && flags.passes) throw InputError("--passes: the lighting-term images come from --backend raster only");
    std::unique_ptr<Rasterizer> rasterizer;
    std::unique_ptr<trace::PathTracer> tracer;
    if (trace) {
        trace::TraceSettings settings;
        settings.samples_per_pixel = flags.spp;
        settings.max_depth = flags.max_depth;
        settings.seed = flags.seed;
        tracer = std::make_unique<trace::PathTracer>(scene, settings);
    } else {
        rasterizer = std::make_unique<Rasterizer>(scene);
    }
    double load_ms = ms_since(load_start);

    RenderOutput frame;
    std::vector<double> times;
    for (int i = 0; i < std::max(1, flags.repeat); ++i) {
        auto start = Clock::now();
        if (trace)
            render_frame(*tracer, flags, false, "trace", frame);
        else
            render_frame(*rasterizer, flags, flags.passes, "render", frame);
        times.push_back(ms_since(start));
    }
    if (flags.repeat > 1) {
        std::sort(times.begin(), times.end());
        size_t n = times.size();
        double median = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
        std::fprintf(stderr, "load_ms=%.3f\nrender_ms_median=%.3f\n", load_ms, median);
    }
    OutputEncoding encoding = scene.output.encoding;
    write_image(flags.output, frame.color, encoding);
    if (flags.passes) {
        write_image(pass_path(flags.output, "ambient"), frame.ambient, encoding);
        write_image(pass_path(flags.output, "diffuse"), frame.diffuse, encoding);
        write_image(pass_path(flags.output, "specular"), frame.specular, encoding);
        write_image(pass_path(flags.output, "emission"), frame.emission, encoding);
    }
    return 0;
}

int run_compare(const RenderFlags& flags) {
    check_output_path(flags.output);
    Scene scene = load_scene(flags.input);
    apply_flags(scene, flags);
    print_warnings(scene, flags);
    const int w = scene.output.width, h = scene.output.height;
    if (double(w) * 3 > 16384) throw InputError("--size: three panels of width " + std::to_string(w) + " are too wide");
    struct Panel {
        ShadingMethod method;
        const char* label;
    };
    const Panel panels[3] = {{ShadingMethod::Flat, "flat"}, {ShadingMethod::Gouraud, "Gouraud"}, {ShadingMethod::Phong, "Phong"}};
    Image sheet(3 * w, h);
    for (int i = 0; i < 3; ++i) {
        scene.shading.method = panels[i].method;
        Rasterizer rasterizer(scene);
        RenderOutput frame;
        render_frame(rasterizer, flags, false, panels[i].label, frame);
        Image& panel = frame.color;
        draw_label(panel, std::max(4, h / 40), std::max(4, h / 40), panels[i].label, std::max(12.0f, h / 18.0f), {1, 1, 1});
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) sheet.at(i * w + x, y) = panel.at(x, y);
    }
    write_image(flags.output, sheet, scene.output.encoding);
    return 0;
}

const char* light_type_name(LightType type) {
    switch (type) {
        case LightType::Directional: return "directional";
        case LightType::Point: return "point";
        case LightType::Spot: return "spot";
    }
    return "?";
}

int run_info(const std::string& input) {
    Scene scene = load_scene(input);
    const Mesh& mesh = scene.mesh;
    Bounds b = mesh_bounds(mesh);
    std::printf("file:       %s\n", input.c_str());
    std::printf("triangles:  %zu\n", mesh.triangle_count());
    std::printf("vertices:   %zu\n", mesh.vertex_count());
    std::printf("materials:  %zu\n", scene.materials.size());
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        size_t used = std::count(mesh.material_ids.begin(), mesh.material_ids.end(), uint32_t(i));
        std::printf("  %-20s %zu triangles\n", scene.materials[i].name.c_str(), used);
    }
    std::printf("lights:     %zu\n", scene.lights.size());
    for (const Light& l : scene.lights) std::printf("  %s\n", light_type_name(l.type));
    if (b.empty())
        std::printf("bounds:     empty\n");
    else
        std::printf("bounds:     [%g, %g, %g] .. [%g, %g, %g]\n", b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z);
    std::printf("image:      %dx%d, %d sample%s per pixel\n", scene.output.width, scene.output.height,
                scene.output.samples, scene.output.samples == 1 ? "" : "s");
    return 0;
}

int run(int argc, char** argv) {
    CLI::App app{"senca: the classic lighting and shading models, by scan conversion"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "senca 0.1.0");

    RenderFlags render_flags;
    CLI::App* render = app.add_subcommand("render", "render a scene or a mesh to an image");
    add_common_flags(*render, render_flags, true);
    render->add_flag("--passes", render_flags.passes,
                     "also write OUT-ambient, OUT-diffuse, OUT-specular and OUT-emission images");
    render->add_option("--repeat", render_flags.repeat, "render N times; print load_ms and render_ms_median on stderr")
        ->check(CLI::Range(1, 100000));
    render->add_option("--backend", render_flags.backend, "raster (scan conversion, the classic model) or trace (path tracing)")
        ->check(CLI::IsMember({"raster", "trace"}));
    render->add_option("--spp", render_flags.spp, "trace: samples per pixel (default 64)")->check(CLI::Range(1, 1 << 20));
    render->add_option("--max-depth", render_flags.max_depth, "trace: most bounces of a path (default 8)")
        ->check(CLI::Range(0, 1024));
    render->add_option("--seed", render_flags.seed, "trace: seed of the random numbers (default 0)");

    RenderFlags compare_flags;
    CLI::App* compare = app.add_subcommand("compare", "flat | Gouraud | Phong side by side, labelled");
    add_common_flags(*compare, compare_flags, false);

    std::string info_input;
    CLI::App* info = app.add_subcommand("info", "triangles, vertices, materials, lights and bounds of a scene");
    info->add_option("input", info_input, "scene file (.toml) or mesh (.obj)")->required();

    if (argc > 1 && argv[1][0] != '-') {
        std::string command = argv[1];
        if (command != "render" && command != "compare" && command != "info") {
            std::fprintf(stderr, "senca: unknown command '%s' (use render, compare or info; see senca --help)\n",
                         command.c_str());
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ConversionError& e) {
        std::fprintf(stderr, "senca: %s is not a valid value (see senca --help)\n", e.what());
        return 2;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "senca: %s\n", e.what());
        return 2;
    }
    if (*render) return run_render(render_flags);
    if (*compare) return run_compare(compare_flags);
    return run_info(info_input);
}

}  // namespace
}  // namespace senca

int main(int argc, char** argv) {
    try {
        return senca::run(argc, argv);
    } catch (const senca::InputError& e) {
        std::fprintf(stderr, "senca: %s\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "senca: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "senca: %s\n", e.what());
        return 1;
    }
}
