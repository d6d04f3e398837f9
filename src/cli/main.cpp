// The `senca` command: render, compare, info and merge.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/option_checks.h"
#include "cli/progress_bar.h"
#include "cli/submit_command.h"
#include "cli/texture_command.h"
#include "cli/view_command.h"
#include "core/error.h"
#include "core/image_file.h"
#include "core/simd_path.h"
#include "core/text.h"
#include "core/tone_map.h"
#include "gl/gl_renderer.h"
#include "render/comparison.h"
#include "render/frame_pattern.h"
#include "render/interruption.h"
#include "render/renderer.h"
#include "render/sample_parts.h"
#include "render/sample_passes.h"
#include "render/scene_overrides.h"
#include "render/timed_render.h"
#include "scene/key_suggestion.h"
#include "scene/scene_check.h"
#include "scene/scene_loader.h"
#include "senca/version.h"
#include "trace/path_tracer.h"

namespace senca {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// A path trace's sample passes last about this long, so a SIGTERM (a scheduler's, which kills
// after a grace period of tens of seconds) waits at most about that for the pass in flight.
constexpr double kStopWithinSeconds = 1.0;

// Options shared by `render` and `compare`; empty ones leave the scene's value.
struct RenderFlags {
    std::string input, output, size, shading, specular;
    int samples = 0, threads = 0, repeat = 1;
    bool quiet = false, passes = false;
    std::optional<float> exposure;  // stops, for 8-bit outputs
    std::string tone_map;           // a name of core/tone_map.h
    // The backend and the path tracer's settings (`compare --backends` uses the trace ones too).
    std::string backend = "raster";
    int spp = 64, max_depth = 8;
    bool spp_given = false;  // --spp on the command line (it excludes --time)
    uint32_t seed = 0;
    std::string sample_range;  // "A:B": only samples A..B-1 of every pixel, an EXR part for `merge`
    std::string part;          // "I/K": task I's sample range of K (render/sample_parts.h)
    double time_budget = 0;    // --time SECONDS: trace passes of samples until the budget is used
    std::string backends;      // `compare --backends raster,trace`
    bool backends_given = false;
    std::string filter = "box";  // the path tracer's pixel filter: box or gaussian
    int gpu = -1;                // --gpu N: the EGL device of --backend gl (-1: the first that works)
    std::optional<int> frame;    // --frame N of an animated scene
    std::string frames;          // --frames A:B, one output per frame (a %04d pattern in -o)
};

void add_common_flags(CLI::App& command, RenderFlags& flags, bool with_shading) {
    command.add_option("input", flags.input, "scene file (.toml), mesh (.obj) or glTF model (.gltf, .glb)")->required();
    command.add_option("-o,--output", flags.output, "output image: .png, .ppm, .exr or .hdr")->required();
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
    command.add_option_function<float>(
        "--exposure", [&flags](const float& ev) { flags.exposure = ev; },
        "exposure in stops of 8-bit outputs: x 2^EV before the tone map");
    command.add_option("--tone-map", flags.tone_map, "tone map of 8-bit outputs: clamp, reinhard, reinhard-white, aces, filmic");
}

// The path tracer's options, shared by `render --backend trace` and `compare --backends`.
void add_trace_flags(CLI::App& command, RenderFlags& flags) {
    command.add_option("--spp", flags.spp, "trace: samples per pixel (default 64)")->check(CLI::Range(1, 1 << 20));
    command.add_option("--max-depth", flags.max_depth, "trace: most bounces of a path (default 8)")
        ->check(CLI::Range(0, 1024));
    command.add_option("--seed", flags.seed, "trace: seed of the random numbers (default 0)");
    command.add_option("--filter", flags.filter, "trace: pixel filter, box (1 px) or gaussian (sigma 0.5 px)")
        ->check(CLI::IsMember({"box", "gaussian"}));
}

// The command-line overrides of a loaded scene (render/scene_overrides.h applies them).
SceneOverrides overrides_of(const RenderFlags& flags) {
    SceneOverrides o;
    if (!flags.size.empty()) parse_size(flags.size, o);
    if (!flags.shading.empty()) o.method = parse_shading_method(flags.shading);
    if (!flags.specular.empty()) o.specular = parse_specular_model(flags.specular);
    if (flags.samples) o.samples = flags.samples;
    o.exposure = flags.exposure;
    if (!flags.tone_map.empty()) o.tone_map = parse_tone_map(flags.tone_map);
    return o;
}

// An image as an 8-bit file shows it: exposure and tone map applied (identity: unchanged).
// EXR and HDR files keep linear radiance.
Image displayed(const Image& image, const Scene& scene, ImageFormat format) {
    return is_linear_format(format) ? image : apply_tone_mapping(image, scene.output.tone_mapping);
}

// Writes a render: tone mapped for PNG and PPM, linear for EXR.
void write_output(const std::string& path, const Image& image, const Scene& scene, const ImageMetadata& metadata = {}) {
    write_image(path, displayed(image, scene, image_format_for(path)), scene.output.encoding, metadata);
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

// One frame by a backend, with a progress bar (total_paths: the path tracer's count, for its rate).
void render_frame(Renderer& renderer, const RenderFlags& flags, bool passes, const std::string& label,
                  RenderOutput& frame, double total_paths = 0) {
    ProgressBar bar(label, !flags.quiet, total_paths);
    RenderOptions options;
    options.threads = flags.threads;
    options.passes = passes;
    options.progress = [&bar](float f) { bar.update(f); };
    renderer.render(options, frame);  // reuses the frame's images
}

RendererSettings renderer_settings(const RenderFlags& flags) {
    return senca::renderer_settings(flags.spp, flags.max_depth, flags.seed, flags.filter == "gaussian", flags.gpu);
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

int run_render(const RenderFlags& flags);

// --frames A:B: each frame rendered as --frame N to its name of the output pattern, in order; a
// signal ends the sequence after the frame it stopped.
int run_render_frames(const RenderFlags& flags) {
    if (flags.frame) throw InputError("--frame and --frames exclude each other");
    const FrameRange range = parse_frame_range(flags.frames);
    if (range.count() > 1 && !has_frame_pattern(flags.output))
        throw InputError(flags.output, 0, "--frames " + flags.frames + " renders " + std::to_string(range.count()) +
                                              " frames: the output name needs a frame-number pattern, e.g. out-%04d.png");
    check_frames_in_animation(flags.input, range);  // before the first frame is written
    for (int frame = range.first; frame <= range.last; ++frame) {
        RenderFlags one = flags;
        one.frames.clear();
        one.frame = frame;
        if (const int status = run_render(one); status != 0) return status;
    }
    return 0;
}

int run_render(const RenderFlags& flags) {
    if (!flags.frames.empty()) return run_render_frames(flags);
    if (has_frame_pattern(flags.output)) {
        if (!flags.frame) throw InputError(flags.output, 0, "the output name has a frame-number pattern: give --frame N or --frames A:B");
        RenderFlags one = flags;
        one.output = frame_path(flags.output, *flags.frame);
        return run_render(one);
    }
    const Clock::time_point command_start = Clock::now();
    const ImageFormat format = check_output_path(flags.output);  // a bad output name fails before the work
    const bool trace = flags.backend == "trace";
    const bool timed = flags.time_budget > 0;
    if (timed) {
        if (!trace) throw InputError("--time: renders passes of samples of --backend trace only");
        if (flags.spp_given)
            throw InputError("--time and --spp exclude each other: --time renders as many samples as fit in its budget");
        if (!flags.sample_range.empty()) throw InputError("--time and --sample-range exclude each other");
        if (flags.repeat > 1) throw InputError("--time and --repeat exclude each other");
    }
    std::optional<SampleRange> range;
    if (!flags.part.empty()) {
        if (!flags.sample_range.empty()) throw InputError("--part and --sample-range exclude each other");
        if (timed) throw InputError("--time and --part exclude each other");
        if (!trace) throw InputError("--part: splits the samples of --backend trace only");
        range = parse_part_flag(flags.part, flags.spp);
    }
    if (!flags.sample_range.empty() || range) {
        if (!trace) throw InputError("--sample-range: splits the samples of --backend trace only");
        if (!range) range = parse_sample_range_flag(flags.sample_range, flags.spp);
        if (format != ImageFormat::Exr)
            throw InputError(flags.output, 0, std::string(flags.part.empty() ? "--sample-range" : "--part") +
                                                  " writes a part for senca merge, which must be .exr (linear floats)");
    }
    auto load_start = Clock::now();
    const SceneOverrides overrides = overrides_of(flags);
    LoadOptions load = load_options(overrides);
    load.passes = flags.passes;
    load.frame = flags.frame;
    Scene scene = load_scene(flags.input, load);
    apply_overrides(scene, overrides);
    check_output_memory(scene, flags.passes);  // the size and --passes against the memory budget
    print_warnings(scene, flags);
    if (trace && flags.passes) throw InputError("--passes: the lighting-term images come from --backend raster or gl");
    RendererSettings settings = renderer_settings(flags);
    if (timed) settings.trace.samples_per_pixel = kMaxSamplesPerPixel;  // passes pick their ranges from 0..max-1
    if (range) {
        settings.trace.sample_begin = range->begin;
        settings.trace.sample_end = range->end;
    }
    // A single trace renders in passes and stops between two on SIGINT or SIGTERM, keeping its samples.
    const bool in_passes = trace && !timed && flags.repeat <= 1;
    std::unique_ptr<trace::PathTracer> tracer;
    std::unique_ptr<Renderer> renderer;
    if (timed || in_passes)
        tracer = std::make_unique<trace::PathTracer>(scene, settings.trace);
    else
        renderer = make_renderer(flags.backend, scene, settings);
    double load_ms = ms_since(load_start);
    double upload_ms = -1;
    if (auto* gpu = dynamic_cast<gl::GlRenderer*>(renderer.get())) upload_ms = gpu->upload_ms();

    RenderOutput frame;
    ImageMetadata metadata;
    std::optional<StopOnSignals> stop_on_signals;  // only where the render polls it: a signal ends the others at once
    if (timed || in_passes) stop_on_signals.emplace();
    int exit_status = 0;
    if (timed) {
        ProgressBar bar("trace", !flags.quiet);
        const TimedRender timed_render = render_for_time(
            *tracer, scene.output.width, scene.output.height, flags.time_budget, command_start, flags.threads,
            [&bar](float f, double paths) { bar.update(f, paths); }, &StopOnSignals::requested);
        frame.color = timed_render.color;
        const int n = timed_render.samples;
        std::fprintf(stderr, "senca: --time %g: %d samples per pixel in %.2f s%s\n", flags.time_budget, n,
                     timed_render.seconds, StopOnSignals::requested() ? " (stopped by a signal)" : "");
        if (StopOnSignals::requested()) exit_status = StopOnSignals::exit_status();
        // The header of an --spp n render's whole part: it merges like one.
        if (format == ImageFormat::Exr) metadata = sample_part_metadata({{0, n}}, n, flags.seed, flags.max_depth);
    } else if (in_passes) {
        const SampleRange whole = range ? *range : SampleRange{0, flags.spp};
        PassedRender passed;
        {
            ProgressBar bar("trace", !flags.quiet, double(scene.output.width) * scene.output.height * whole.count());
            passed = render_in_passes(*tracer, scene.output.width, scene.output.height, whole, flags.threads,
                                      kStopWithinSeconds, &StopOnSignals::requested,
                                      [&bar](float f) { bar.update(f); });
        }
        frame.color = std::move(passed.color);
        if (passed.stopped) {
            const SampleRange kept{whole.begin, whole.begin + passed.samples};
            const std::string what = std::string("senca: ") + StopOnSignals::signal_name() + ": stopped after " +
                                     std::to_string(passed.samples) + " of samples " + format_sample_ranges({whole});
            if (passed.samples == 0 || format != ImageFormat::Exr) {
                std::fprintf(stderr, "%s; nothing written (%s)\n", what.c_str(),
                             passed.samples == 0 ? "no sample pass had ended"
                                                 : "only an .exr output keeps the samples of a stopped render");
                return StopOnSignals::exit_status();
            }
            metadata = sample_part_metadata({kept}, flags.spp, flags.seed, flags.max_depth);
            write_output(flags.output, frame.color, scene, metadata);
            std::fprintf(stderr, "%s; %s holds samples %s, a part for senca merge\n", what.c_str(),
                         flags.output.c_str(), format_sample_ranges({kept}).c_str());
            return StopOnSignals::exit_status();
        }
    } else {
        const double total_paths =
            trace ? double(scene.output.width) * scene.output.height * (range ? range->count() : flags.spp) : 0.0;
        std::vector<double> times, gpu_times;
        for (int i = 0; i < std::max(1, flags.repeat); ++i) {
            auto start = Clock::now();
            render_frame(*renderer, flags, flags.passes, trace ? "trace" : "render", frame, total_paths);
            times.push_back(ms_since(start));
            gpu_times.push_back(frame.stats.gpu_ms);
        }
        if (flags.repeat > 1) {
            std::fprintf(stderr, "load_ms=%.3f\n", load_ms);
            if (upload_ms >= 0) std::fprintf(stderr, "upload_ms=%.3f\n", upload_ms);
            std::fprintf(stderr, "render_ms_median=%.3f\n", median(times));
            if (frame.stats.simd_path) std::fprintf(stderr, "simd_path=%s\n", frame.stats.simd_path);
            if (upload_ms >= 0) std::fprintf(stderr, "gpu_ms_median=%.3f\n", median(gpu_times));
        }
    }
    if (range) metadata = sample_part_metadata({*range}, flags.spp, flags.seed, flags.max_depth);
    write_output(flags.output, frame.color, scene, metadata);
    if (flags.passes) {
        write_output(pass_path(flags.output, "ambient"), frame.ambient, scene);
        write_output(pass_path(flags.output, "diffuse"), frame.diffuse, scene);
        write_output(pass_path(flags.output, "specular"), frame.specular, scene);
        write_output(pass_path(flags.output, "emission"), frame.emission, scene);
        write_output(pass_path(flags.output, "reflection"), frame.reflection, scene);
        write_output(pass_path(flags.output, "background"), frame.background, scene);
    }
    return exit_status;
}

// --backends raster,trace: the backends in the order given, at least one, none twice.
std::vector<std::string> parse_backends(const std::string& list) {
    std::vector<std::string> backends;
    size_t start = 0;
    while (true) {
        const size_t comma = list.find(',', start);
        const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (name != "raster" && name != "trace" && name != "gl")
            throw InputError("--backends: expected a comma-separated list of raster, gl and trace, e.g. raster,trace, got '" +
                             list + "'");
        if (std::find(backends.begin(), backends.end(), name) != backends.end())
            throw InputError("--backends: " + name + " is listed twice in '" + list + "'");
        backends.push_back(name);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return backends;
}

int run_compare(const RenderFlags& flags) {
    const ImageFormat format = check_output_path(flags.output);
    const std::vector<std::string> backends =
        flags.backends_given ? parse_backends(flags.backends) : std::vector<std::string>{};
    const SceneOverrides overrides = overrides_of(flags);
    Scene scene = load_scene(flags.input, load_options(overrides));
    apply_overrides(scene, overrides);
    check_output_memory(scene, false);
    print_warnings(scene, flags);
    const double paths = double(scene.output.width) * scene.output.height * flags.spp;  // a trace panel's, for its rate
    std::vector<ComparisonPanel> panels =
        comparison_panels(scene, backends, renderer_settings(flags), [&](Renderer& renderer, const std::string& label, RenderOutput& frame) {
            render_frame(renderer, flags, false, label, frame, renderer.name() == "trace" ? paths : 0.0);
        });
    for (ComparisonPanel& panel : panels) panel.image = displayed(panel.image, scene, format);
    write_image(flags.output, side_by_side(std::move(panels)), scene.output.encoding);
    return 0;
}

struct MergeFlags {
    std::vector<std::string> parts;
    std::string output;
    bool complete = false;  // an incomplete set is an error, not a note
};

// `senca merge`: the sample-count-weighted mean of parts rendered with --sample-range.
int run_merge(const MergeFlags& flags) {
    if (check_output_path(flags.output) != ImageFormat::Exr)
        throw InputError(flags.output, 0, "senca merge writes an .exr file (the parts' linear mean)");
    ImageMetadata metadata;
    const Image merged = merge_sample_parts(flags.parts, metadata);
    const int spp = metadata.ints[kSppKey];
    const std::vector<SampleRange> missing =
        missing_samples(*parse_sample_ranges(metadata.strings[kSampleRangeKey]), spp);
    if (!missing.empty()) {
        const std::string line = "samples " + format_sample_ranges(missing) + " of " + std::to_string(spp) +
                                 " are missing (render them with --sample-range A:B and merge again)";
        if (flags.complete) throw InputError("senca merge --complete: " + line);
        std::fprintf(stderr, "senca: note: %s\n", line.c_str());
    }
    write_image(flags.output, merged, OutputEncoding::Linear, metadata);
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

int run_info(const std::string& input, bool gl_context, int gpu) {
    if (gl_context) {
        std::fputs(gl::describe_context(gpu).c_str(), stdout);
        if (input.empty()) return 0;
    }
    if (input.empty()) {  // what this program runs on: its version and the rasterizer's SIMD path
        std::printf("senca %s\n", SENCA_VERSION);
        std::printf("simd:       %s\n", describe_simd_path().c_str());
        return 0;
    }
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
    if (const std::optional<Animation> animation = read_scene_animation(input))
        std::fputs(describe_animation(*animation).c_str(), stdout);
    std::printf("simd:       %s\n", describe_simd_path().c_str());
    return 0;
}

// `senca` alone: the commands and where their options are listed (on stderr: exit status 2).
void print_usage(const CLI::App& app) {
    std::string usage = "usage: senca COMMAND INPUT [OPTIONS]\n\ncommands:\n";
    for (const CLI::App* command : app.get_subcommands({})) {
        std::string name = command->get_name();
        name.resize(std::max<size_t>(name.size(), 8), ' ');
        usage += "  " + name + "  " + command->get_description() + "\n";
    }
    usage += "\nsenca COMMAND --help lists a command's options; senca --version prints the version.\n";
    std::fputs(usage.c_str(), stderr);
}

int run(int argc, char** argv) {
    CLI::App app{"senca: the classic lighting and shading models, by scan conversion"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("senca ") + SENCA_VERSION);

    RenderFlags render_flags;
    CLI::App* render = app.add_subcommand("render", "render a scene or a mesh to an image");
    add_common_flags(*render, render_flags, true);
    render->add_flag("--passes", render_flags.passes,
                     "also write OUT-ambient, -diffuse, -specular, -emission, -reflection and -background: they add up to the image");
    render->add_option("--repeat", render_flags.repeat, "render N times; print load_ms and render_ms_median on stderr")
        ->check(CLI::Range(1, 100000));
    render->add_option("--backend", render_flags.backend,
                       "raster (scan conversion on the CPU), gl (OpenGL 4.5, the same model on the GPU) or trace (path tracing)")
        ->check(CLI::IsMember({"raster", "gl", "trace"}));
    render->add_option("--gpu", render_flags.gpu, "gl: the EGL device to render on (0, 1, ...; default: the first that works)")
        ->check(CLI::Range(0, 64));
    add_trace_flags(*render, render_flags);
    render->add_option("--sample-range", render_flags.sample_range,
                       "trace: render only samples A..B-1 of every pixel (A:B), an .exr part for senca merge");
    render->add_option("--part", render_flags.part,
                       "trace: task I's samples of a render split in K parts (I/K, I from 0), an .exr part for senca merge");
    render->add_option("--frame", render_flags.frame, "the frame N of an animated scene (default: its first)");
    render->add_option("--frames", render_flags.frames, "frames A:B of an animated scene, each to -o's name with %04d as its number");
    render->add_option("--time", render_flags.time_budget,
                       "trace: render passes of samples for SECONDS (instead of --spp), report the spp reached")
        ->check(CLI::Range(1e-3, 1e7));

    RenderFlags compare_flags;
    CLI::App* compare = app.add_subcommand(
        "compare", "flat | Gouraud | Phong side by side, labelled; or the backends (--backends raster,trace)");
    add_common_flags(*compare, compare_flags, false);
    compare->add_option("--backends", compare_flags.backends,
                        "the same scene by each backend side by side: raster and gl (the scene's method), trace (the trace flags)");
    compare->add_option("--gpu", compare_flags.gpu, "gl: the EGL device to render on")->check(CLI::Range(0, 64));
    add_trace_flags(*compare, compare_flags);

    std::string info_input;
    CLI::App* info = app.add_subcommand("info", "triangles, vertices, materials, lights and bounds of a scene; "
                                                "with no scene the version and the rasterizer's SIMD path");
    bool info_gl = false;
    int info_gpu = -1;
    info->add_option("input", info_input, "scene file (.toml), mesh (.obj) or glTF model (.gltf, .glb)");
    info->add_flag("--gl", info_gl, "the OpenGL context --backend gl would use: platform, vendor, renderer, version");
    info->add_option("--gpu", info_gpu, "with --gl: that EGL device")->check(CLI::Range(0, 64));

    MergeFlags merge_flags;
    CLI::App* merge = app.add_subcommand("merge", "the sample-count-weighted mean of --sample-range parts (.exr)");
    merge->add_option("parts", merge_flags.parts, "parts rendered with --sample-range (.exr)")->required();
    merge->add_option("-o,--output", merge_flags.output, "output image: .exr")->required();
    merge->add_flag("--complete", merge_flags.complete,
                    "fail, writing nothing, unless the parts hold every sample 0..spp-1 (it names the missing ranges)");

    TextureCommandFlags texture_flags;
    CLI::App* texture = add_texture_command(app, texture_flags);
    ViewCommandFlags view_flags;
    CLI::App* view = add_view_command(app, view_flags);
    SubmitCommandFlags submit_flags;
    CLI::App* submit = add_submit_command(app, submit_flags);

    if (argc <= 1) {
        print_usage(app);
        return 2;
    }
    CLI::App* chosen = &app;  // the command whose options the words after it are
    if (argv[1][0] != '-') {
        std::string command = argv[1];
        if (command != "render" && command != "compare" && command != "info" && command != "merge" && command != "texture" &&
            command != "view" && command != "submit") {
            // `senca scene.toml`: there is no default command; say how to render it.
            static constexpr std::string_view kCommands[] = {"render", "compare", "info", "merge", "texture", "submit", "view"};
            const bool file_like = command.find_first_of("./") != std::string::npos || std::filesystem::exists(command);
            if (file_like)
                std::fprintf(stderr, "senca: unknown command '%s' (to render it: senca render %s -o OUT.png)\n",
                             command.c_str(), command.c_str());
            else if (const std::optional<std::string> nearest = nearest_key(command, kCommands))
                std::fprintf(stderr, "senca: unknown command '%s'; did you mean %s?\n", command.c_str(), nearest->c_str());
            else
                std::fprintf(stderr,
                             "senca: unknown command '%s' (use render, compare, info, merge, texture, submit or view; see "
                             "senca --help)\n",
                             command.c_str());
            return 2;
        }
        chosen = app.get_subcommand(command);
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
        // A misspelt option is the likelier cause of any parse error it comes with (a required
        // option "missing", a value taken as a positional argument): name it first.
        const std::vector<std::string> words(argv + (chosen == &app ? 1 : 2), argv + argc);
        if (const std::optional<std::string> unknown = unknown_option_message(*chosen, words))
            std::fprintf(stderr, "senca: %s\n", unknown->c_str());
        else
            std::fprintf(stderr, "senca: %s\n", e.what());
        return 2;
    }
    render_flags.spp_given = render->get_option("--spp")->count() > 0;
    compare_flags.backends_given = compare->get_option("--backends")->count() > 0;
    // Exit status 2 for an option the render would ignore, before anything is loaded.
    if (*render) {
        refuse_ignored_options(*render, {render_flags.backend}, "this render is --backend " + render_flags.backend);
        return run_render(render_flags);
    }
    if (*compare) {
        if (compare_flags.backends_given)
            refuse_ignored_options(*compare, parse_backends(compare_flags.backends),
                                   "this comparison is --backends " + compare_flags.backends);
        else
            refuse_ignored_options(*compare, {"raster"}, "compare without --backends draws the rasterizer's three methods");
        return run_compare(compare_flags);
    }
    if (*merge) return run_merge(merge_flags);
    if (*texture) return run_texture_command(texture_flags);
    if (*view) return run_view_command(view_flags);
    if (*submit) return run_submit_command(submit_flags, *submit);
    if (info->get_option("--gpu")->count() > 0 && !info_gl) throw InputError("--gpu: chooses the device of senca info --gl only");
    return run_info(info_input, info_gl, info_gpu);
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
