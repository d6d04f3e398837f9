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
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/progress_bar.h"
#include "cli/texture_command.h"
#include "core/error.h"
#include "core/image_file.h"
#include "core/text.h"
#include "core/tone_map.h"
#include "raster/rasterizer.h"
#include "scene/key_suggestion.h"
#include "scene/scene_check.h"
#include "scene/scene_loader.h"
#include "trace/accelerator.h"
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
    std::optional<float> exposure;  // stops, for 8-bit outputs
    std::string tone_map;           // a name of core/tone_map.h
    // The backend and the path tracer's settings (`compare --backends` uses the trace ones too).
    std::string backend = "raster";
    int spp = 64, max_depth = 8;
    bool spp_given = false;  // --spp on the command line (it excludes --time)
    uint32_t seed = 0;
    std::string sample_range;  // "A:B": only samples A..B-1 of every pixel, an EXR part for `merge`
    double time_budget = 0;    // --time SECONDS: trace passes of samples until the budget is used
    std::string backends;      // `compare --backends raster,trace`
    bool backends_given = false;
    std::string filter = "box";  // the path tracer's pixel filter: box or gaussian
};

// A half-open range of sample indices [begin, end).
struct SampleRange {
    int begin = 0, end = 0;
    int count() const { return end - begin; }
};

// The header attributes of a sample part (an EXR from --sample-range or `senca merge`).
constexpr const char* kSamplesKey = "senca.samples";          // int: how many samples each pixel holds
constexpr const char* kSampleRangeKey = "senca.sampleRange";  // string: "A:B", or "A:B,C:D" if not contiguous
constexpr const char* kSppKey = "senca.spp";                  // int: the samples per pixel of the whole render
constexpr const char* kSeedKey = "senca.seed";                // int: the seed (its 32 bits)
constexpr const char* kMaxDepthKey = "senca.maxDepth";        // int: the most bounces

// "A:B[,C:D...]", each 0 <= begin < end; nullopt if malformed.
std::optional<std::vector<SampleRange>> parse_sample_ranges(const std::string& text) {
    std::vector<SampleRange> ranges;
    const std::regex one(R"((\d{1,9}):(\d{1,9}))");
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string piece = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        std::smatch m;
        if (!std::regex_match(piece, m, one)) return std::nullopt;
        SampleRange r{std::stoi(m[1]), std::stoi(m[2])};
        if (r.begin >= r.end) return std::nullopt;
        ranges.push_back(r);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return ranges;
}

std::string format_sample_ranges(const std::vector<SampleRange>& ranges) {
    std::string s;
    for (const SampleRange& r : ranges) {
        if (!s.empty()) s += ",";
        s += std::to_string(r.begin) + ":" + std::to_string(r.end);
    }
    return s;
}

// --sample-range A:B for a render of `spp` samples per pixel: 0 <= A < B <= spp.
SampleRange parse_sample_range_flag(const std::string& text, int spp) {
    const std::regex pattern(R"((\d{1,9}):(\d{1,9}))");
    std::smatch m;
    if (!std::regex_match(text, m, pattern))
        throw InputError("--sample-range: expected A:B (samples A..B-1 of every pixel), e.g. 0:16, got '" + text + "'");
    const SampleRange r{std::stoi(m[1]), std::stoi(m[2])};
    if (r.begin >= r.end || r.end > spp)
        throw InputError("--sample-range: " + text + " is out of range (need 0 <= A < B <= --spp " + std::to_string(spp) +
                         ")");
    return r;
}

void add_common_flags(CLI::App& command, RenderFlags& flags, bool with_shading) {
    command.add_option("input", flags.input, "scene file (.toml), mesh (.obj) or glTF model (.gltf, .glb)")->required();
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

// --tone-map NAME: one of core/tone_map.h's operators, else a one-line error with the nearest name.
ToneMapOperator parse_tone_map(const std::string& name) {
    if (std::optional<ToneMapOperator> op = tone_map_from_name(name)) return *op;
    std::string message = "--tone-map: unknown tone map '" + name + "' (use ";
    const auto names = tone_map_names();
    for (size_t i = 0; i < names.size(); ++i) message += std::string(i ? ", " : "") + std::string(names[i]);
    message += ")";
    if (std::optional<std::string> nearest = nearest_key(name, names)) message += "; did you mean '" + *nearest + "'?";
    throw InputError(message);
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
    check_output_memory(scene, flags.passes);  // the size and --passes against the memory budget
    if (flags.shading == "flat") scene.shading.method = ShadingMethod::Flat;
    if (flags.shading == "gouraud") scene.shading.method = ShadingMethod::Gouraud;
    if (flags.shading == "phong") scene.shading.method = ShadingMethod::Phong;
    if (flags.specular == "phong") scene.shading.specular = SpecularModel::Phong;
    if (flags.specular == "blinn") scene.shading.specular = SpecularModel::Blinn;
    if (flags.samples) scene.output.samples = flags.samples;
    if (flags.exposure) {
        if (!std::isfinite(*flags.exposure) || std::abs(*flags.exposure) > 64)
            throw InputError("--exposure: must be in [-64, 64] stops");
        scene.output.tone_mapping.exposure = *flags.exposure;
    }
    if (!flags.tone_map.empty()) scene.output.tone_mapping.op = parse_tone_map(flags.tone_map);
}

// An image as an 8-bit file shows it: exposure and tone map applied (identity: unchanged).
// EXR files keep linear radiance.
Image displayed(const Image& image, const Scene& scene, ImageFormat format) {
    return format == ImageFormat::Exr ? image : apply_tone_mapping(image, scene.output.tone_mapping);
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

template <class Renderer>
void render_frame(const Renderer& rasterizer, const RenderFlags& flags, bool passes, const std::string& label,
                  RenderOutput& frame, double total_paths = 0) {
    ProgressBar bar(label, !flags.quiet, total_paths);
    RenderOptions options;
    options.threads = flags.threads;
    options.passes = passes;
    options.progress = [&bar](float f) { bar.update(f); };
    if constexpr (std::is_same_v<Renderer, Rasterizer>)
        rasterizer.render(options, frame);  // reuses the frame's images
    else
        frame = rasterizer.render(options);
}

// The most samples per pixel --time renders (the --spp limit).
constexpr int kMaxSpp = 1 << 20;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct TimedRender {
    Image color;      // the mean of samples 0..samples-1 of every pixel
    int samples = 0;  // per pixel
    double seconds = 0;
};

// --time: passes of samples, 1 then as many as the measured rate says fit in the time left,
// at most doubling the count so far (so the rate is measured again before the bigger passes).
// Each pass adds its samples to one running sum per pixel with their indices of a full render,
// so the image equals an --spp render of the count reached bit for bit. The budget runs from
// `start`; the last pass is predicted to end within it, so the overrun is the error of that
// prediction, at most about one pass. At least one sample is always rendered.
TimedRender render_for_time(const trace::PathTracer& tracer, const Scene& scene, const RenderFlags& flags,
                            Clock::time_point start) {
    const double budget = flags.time_budget;
    const double pixels = double(scene.output.width) * scene.output.height;
    Image sums(scene.output.width, scene.output.height);
    ProgressBar bar("trace", !flags.quiet);
    RenderOptions options;
    options.threads = flags.threads;
    const Clock::time_point render_start = Clock::now();
    int done = 0, pass = 1;
    while (pass > 0) {
        const int begin = done;
        options.progress = [&, begin, pass](float f) {
            bar.update(float(std::min(1.0, seconds_since(start) / budget)), (begin + double(f) * pass) * pixels);
        };
        tracer.accumulate(options, begin, begin + pass, sums);
        done += pass;
        const double seconds_per_sample = seconds_since(render_start) / done;  // one sample of every pixel
        const double left = budget - seconds_since(start);
        const double fit = std::floor(left / seconds_per_sample);
        pass = int(std::min({double(done), fit, double(kMaxSpp - done)}));
    }
    TimedRender result;
    result.seconds = seconds_since(start);
    result.samples = done;
    result.color = std::move(sums);
    for (Color& c : result.color.pixels) c = c / float(done);  // as PathTracer::render_pixel divides
    return result;
}

trace::TraceSettings trace_settings(const RenderFlags& flags) {
    trace::TraceSettings settings;
    settings.samples_per_pixel = flags.spp;
    settings.max_depth = flags.max_depth;
    settings.seed = flags.seed;
    settings.filter = flags.filter == "gaussian" ? trace::PixelFilter::Gaussian : trace::PixelFilter::Box;
    return settings;
}

int run_render(const RenderFlags& flags) {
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
    if (!flags.sample_range.empty()) {
        if (!trace) throw InputError("--sample-range: splits the samples of --backend trace only");
        range = parse_sample_range_flag(flags.sample_range, flags.spp);
        if (format != ImageFormat::Exr)
            throw InputError(flags.output, 0,
                             "--sample-range writes a part for senca merge, which must be .exr (linear floats)");
    }
    auto load_start = Clock::now();
    Scene scene = load_scene(flags.input);
    apply_flags(scene, flags);
    print_warnings(scene, flags);
    if (trace && flags.passes) throw InputError("--passes: the lighting-term images come from --backend raster only");
    std::unique_ptr<Rasterizer> rasterizer;
    std::unique_ptr<trace::PathTracer> tracer;
    if (trace) {
        trace::TraceSettings settings = trace_settings(flags);
        if (timed) settings.samples_per_pixel = kMaxSpp;  // passes pick their ranges from 0..kMaxSpp-1
        if (range) {
            settings.sample_begin = range->begin;
            settings.sample_end = range->end;
        }
        tracer = std::make_unique<trace::PathTracer>(scene, settings);
    } else {
        rasterizer = std::make_unique<Rasterizer>(scene);
    }
    double load_ms = ms_since(load_start);

    RenderOutput frame;
    ImageMetadata metadata;
    if (timed) {
        TimedRender timed_render = render_for_time(*tracer, scene, flags, command_start);
        frame.color = std::move(timed_render.color);
        const int n = timed_render.samples;
        std::fprintf(stderr, "senca: --time %g: %d samples per pixel in %.2f s\n", flags.time_budget, n,
                     timed_render.seconds);
        if (format == ImageFormat::Exr) {
            // The header of an --spp n render's whole part: it merges like one.
            metadata.ints[kSamplesKey] = n;
            metadata.strings[kSampleRangeKey] = format_sample_ranges({{0, n}});
            metadata.ints[kSppKey] = n;
            metadata.ints[kSeedKey] = static_cast<int>(flags.seed);
            metadata.ints[kMaxDepthKey] = flags.max_depth;
        }
    } else {
        const double total_paths =
            trace ? double(scene.output.width) * scene.output.height * (range ? range->count() : flags.spp) : 0.0;
        std::vector<double> times;
        for (int i = 0; i < std::max(1, flags.repeat); ++i) {
            auto start = Clock::now();
            if (trace)
                render_frame(*tracer, flags, false, "trace", frame, total_paths);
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
    }
    if (range) {
        metadata.ints[kSamplesKey] = range->count();
        metadata.strings[kSampleRangeKey] = format_sample_ranges({*range});
        metadata.ints[kSppKey] = flags.spp;
        metadata.ints[kSeedKey] = static_cast<int>(flags.seed);
        metadata.ints[kMaxDepthKey] = flags.max_depth;
    }
    write_output(flags.output, frame.color, scene, metadata);
    if (flags.passes) {
        write_output(pass_path(flags.output, "ambient"), frame.ambient, scene);
        write_output(pass_path(flags.output, "diffuse"), frame.diffuse, scene);
        write_output(pass_path(flags.output, "specular"), frame.specular, scene);
        write_output(pass_path(flags.output, "emission"), frame.emission, scene);
    }
    return 0;
}

// A labelled panel of a comparison sheet.
struct Panel {
    Image image;
    std::string label;
};

// The panels (each w x h) side by side, left to right, each labelled in its top-left corner.
Image side_by_side(std::vector<Panel>& panels, int w, int h) {
    Image sheet(int(panels.size()) * w, h);
    for (size_t i = 0; i < panels.size(); ++i) {
        Image& panel = panels[i].image;
        draw_label(panel, std::max(4, h / 40), std::max(4, h / 40), panels[i].label, std::max(12.0f, h / 18.0f), {1, 1, 1});
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) sheet.at(int(i) * w + x, y) = panel.at(x, y);
    }
    return sheet;
}

// --backends raster,trace: the backends in the order given, at least one, none twice.
std::vector<std::string> parse_backends(const std::string& list) {
    std::vector<std::string> backends;
    size_t start = 0;
    while (true) {
        const size_t comma = list.find(',', start);
        const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (name != "raster" && name != "trace")
            throw InputError("--backends: expected a comma-separated list of raster and trace, e.g. raster,trace, got '" +
                             list + "'");
        if (std::find(backends.begin(), backends.end(), name) != backends.end())
            throw InputError("--backends: " + name + " is listed twice in '" + list + "'");
        backends.push_back(name);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return backends;
}

const char* method_name(ShadingMethod method) {
    switch (method) {
        case ShadingMethod::Flat: return "flat";
        case ShadingMethod::Gouraud: return "Gouraud";
        case ShadingMethod::Phong: return "Phong";
    }
    return "?";
}

int run_compare(const RenderFlags& flags) {
    const ImageFormat format = check_output_path(flags.output);
    const std::vector<std::string> backends =
        flags.backends_given ? parse_backends(flags.backends) : std::vector<std::string>{};
    Scene scene = load_scene(flags.input);
    apply_flags(scene, flags);
    print_warnings(scene, flags);
    const int w = scene.output.width, h = scene.output.height;
    const int count = backends.empty() ? 3 : int(backends.size());
    if (double(w) * count > 16384)
        throw InputError("--size: " + std::to_string(count) + " panels of width " + std::to_string(w) + " are too wide");
    std::vector<Panel> panels;
    if (backends.empty()) {
        // The surface rendering methods: flat | Gouraud | Phong.
        for (ShadingMethod method : {ShadingMethod::Flat, ShadingMethod::Gouraud, ShadingMethod::Phong}) {
            scene.shading.method = method;
            Rasterizer rasterizer(scene);
            RenderOutput frame;
            render_frame(rasterizer, flags, false, method_name(method), frame);
            panels.push_back({displayed(frame.color, scene, format), method_name(method)});
        }
    } else {
        // The backends: raster with the scene's method, trace with the trace flags.
        for (const std::string& backend : backends) {
            RenderOutput frame;
            std::string label;
            if (backend == "raster") {
                Rasterizer rasterizer(scene);
                render_frame(rasterizer, flags, false, "raster", frame);
                label = std::string("raster, ") + method_name(scene.shading.method);
            } else {
                trace::PathTracer tracer(scene, trace_settings(flags));
                render_frame(tracer, flags, false, "trace", frame, double(w) * h * flags.spp);
                label = "trace, " + std::to_string(flags.spp) + " spp";
            }
            panels.push_back({displayed(frame.color, scene, format), label});
        }
    }
    write_image(flags.output, side_by_side(panels, w, h), scene.output.encoding);
    return 0;
}

struct MergeFlags {
    std::vector<std::string> parts;
    std::string output;
};

// `senca merge`: the sample-count-weighted mean of parts rendered with --sample-range.
int run_merge(const MergeFlags& flags) {
    if (check_output_path(flags.output) != ImageFormat::Exr)
        throw InputError(flags.output, 0, "senca merge writes an .exr file (the parts' linear mean)");
    struct Part {
        std::string path;
        Image image;
        int samples = 0, spp = 0, seed = 0, max_depth = 0;
        std::vector<SampleRange> ranges;
    };
    std::vector<Part> parts;
    for (const std::string& path : flags.parts) {
        if (image_format_for(path) != ImageFormat::Exr)
            throw InputError(path, 0, "not a senca sample part (not an .exr file)");
        ImageMetadata metadata;
        Part part;
        part.path = path;
        part.image = read_image(path, OutputEncoding::Linear, &metadata);
        const auto int_of = [&](const char* key) {
            auto it = metadata.ints.find(key);
            if (it == metadata.ints.end())
                throw InputError(path, 0,
                                 std::string("not a senca sample part (no ") + key +
                                     " attribute; render parts with --sample-range)");
            return it->second;
        };
        part.samples = int_of(kSamplesKey);
        part.spp = int_of(kSppKey);
        part.seed = int_of(kSeedKey);
        part.max_depth = int_of(kMaxDepthKey);
        auto text = metadata.strings.find(kSampleRangeKey);
        if (text == metadata.strings.end())
            throw InputError(path, 0, std::string("not a senca sample part (no ") + kSampleRangeKey + " attribute)");
        std::optional<std::vector<SampleRange>> ranges = parse_sample_ranges(text->second);
        int count = 0;
        if (ranges)
            for (const SampleRange& r : *ranges) count += r.end <= part.spp ? r.count() : -(1 << 30);
        if (!ranges || count != part.samples)
            throw InputError(path, 0,
                             std::string("not a senca sample part (") + kSampleRangeKey + " '" + text->second +
                                 "' does not match " + kSamplesKey + " " + std::to_string(part.samples) + " and " +
                                 kSppKey + " " + std::to_string(part.spp) + ")");
        part.ranges = *ranges;
        if (!parts.empty()) {
            const Part& first = parts.front();
            const auto mismatch = [&](const std::string& what, const std::string& mine, const std::string& theirs) {
                throw InputError(path, 0, what + " " + mine + " differs from " + theirs + " in " + first.path);
            };
            if (part.image.width != first.image.width || part.image.height != first.image.height)
                mismatch("size", std::to_string(part.image.width) + "x" + std::to_string(part.image.height),
                         std::to_string(first.image.width) + "x" + std::to_string(first.image.height));
            if (part.spp != first.spp) mismatch("spp", std::to_string(part.spp), std::to_string(first.spp));
            if (part.seed != first.seed)
                mismatch("seed", std::to_string(uint32_t(part.seed)), std::to_string(uint32_t(first.seed)));
            if (part.max_depth != first.max_depth)
                mismatch("max-depth", std::to_string(part.max_depth), std::to_string(first.max_depth));
        }
        parts.push_back(std::move(part));
    }

    // No sample twice: every range against its neighbour in order of their starts.
    struct Owned {
        SampleRange range;
        size_t part;
    };
    std::vector<Owned> all;
    for (size_t i = 0; i < parts.size(); ++i)
        for (const SampleRange& r : parts[i].ranges) all.push_back({r, i});
    std::sort(all.begin(), all.end(), [](const Owned& a, const Owned& b) { return a.range.begin < b.range.begin; });
    for (size_t k = 1; k < all.size(); ++k)
        if (all[k].range.begin < all[k - 1].range.end) {
            const Owned& a = all[k - 1];
            const Owned& b = all[k];
            const Owned& later = a.part > b.part ? a : b;  // name the file listed later
            const Owned& earlier = a.part > b.part ? b : a;
            throw InputError(parts[later.part].path, 0,
                             "samples " + format_sample_ranges({later.range}) + " overlap samples " +
                                 format_sample_ranges({earlier.range}) + " of " + parts[earlier.part].path);
        }

    // The weighted mean in double, the parts in order of their first sample, so any order of
    // the files on the command line gives the same bytes.
    std::sort(parts.begin(), parts.end(),
              [](const Part& a, const Part& b) { return a.ranges.front().begin < b.ranges.front().begin; });
    const Part& first = parts.front();
    const int w = first.image.width, h = first.image.height;
    std::vector<double> sum(size_t(w) * size_t(h) * 3, 0.0);
    long long total = 0;
    for (const Part& part : parts) {
        total += part.samples;
        for (size_t i = 0; i < part.image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) sum[3 * i + c] += double(part.image.pixels[i][c]) * part.samples;
    }
    Image merged(w, h);
    for (size_t i = 0; i < merged.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) merged.pixels[i][c] = float(sum[3 * i + c] / double(total));

    // The union of the ranges, adjacent ones joined: "A:B" when contiguous.
    std::vector<SampleRange> joined;
    for (const Owned& o : all) {
        if (!joined.empty() && joined.back().end == o.range.begin)
            joined.back().end = o.range.end;
        else
            joined.push_back(o.range);
    }
    ImageMetadata metadata;
    metadata.ints[kSamplesKey] = int(total);
    metadata.strings[kSampleRangeKey] = format_sample_ranges(joined);
    metadata.ints[kSppKey] = first.spp;
    metadata.ints[kSeedKey] = first.seed;
    metadata.ints[kMaxDepthKey] = first.max_depth;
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
    add_trace_flags(*render, render_flags);
    render->add_option("--sample-range", render_flags.sample_range,
                       "trace: render only samples A..B-1 of every pixel (A:B), an .exr part for senca merge");
    render->add_option("--time", render_flags.time_budget,
                       "trace: render passes of samples for SECONDS (instead of --spp), report the spp reached")
        ->check(CLI::Range(1e-3, 1e7));

    RenderFlags compare_flags;
    CLI::App* compare = app.add_subcommand(
        "compare", "flat | Gouraud | Phong side by side, labelled; or the backends (--backends raster,trace)");
    add_common_flags(*compare, compare_flags, false);
    compare->add_option("--backends", compare_flags.backends,
                        "the same scene by each backend side by side: raster (the scene's method), trace (the trace flags)");
    add_trace_flags(*compare, compare_flags);

    std::string info_input;
    CLI::App* info = app.add_subcommand("info", "triangles, vertices, materials, lights and bounds of a scene");
    info->add_option("input", info_input, "scene file (.toml), mesh (.obj) or glTF model (.gltf, .glb)")->required();

    MergeFlags merge_flags;
    CLI::App* merge = app.add_subcommand("merge", "the sample-count-weighted mean of --sample-range parts (.exr)");
    merge->add_option("parts", merge_flags.parts, "parts rendered with --sample-range (.exr)")->required();
    merge->add_option("-o,--output", merge_flags.output, "output image: .exr")->required();

    TextureCommandFlags texture_flags;
    CLI::App* texture = add_texture_command(app, texture_flags);

    if (argc > 1 && argv[1][0] != '-') {
        std::string command = argv[1];
        if (command != "render" && command != "compare" && command != "info" && command != "merge" && command != "texture") {
            std::fprintf(stderr, "senca: unknown command '%s' (use render, compare, info or merge; see senca --help)\n",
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
    render_flags.spp_given = render->get_option("--spp")->count() > 0;
    compare_flags.backends_given = compare->get_option("--backends")->count() > 0;
    if (*render) return run_render(render_flags);
    if (*compare) return run_compare(compare_flags);
    if (*merge) return run_merge(merge_flags);
    if (*texture) return run_texture_command(texture_flags);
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
