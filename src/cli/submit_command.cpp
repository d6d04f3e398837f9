#include "cli/submit_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>

#include <sys/wait.h>
#include <toml++/toml.h>

#include "cli/option_checks.h"
#include "core/error.h"
#include "core/image_file.h"
#include "render/frame_pattern.h"
#include "render/sample_parts.h"
#include "scene/scene_loader.h"

namespace senca {

namespace {

namespace fs = std::filesystem;

// What was submitted, as DIR/submission.toml records it for --resume.
struct Submission {
    std::string scene, output, dir, senca, sbatch;
    int parts = 0;
    std::optional<FrameRange> frames;
    std::string backend, size, filter;
    int spp = 64, max_depth = 8;
    uint32_t seed = 0;
    std::string partition, time_limit;
    int cpus_per_task = 0;
    std::vector<std::string> sbatch_args;
};

// One array task of a resumed submission: a frame (or the one image), and its missing samples.
struct Task {
    std::optional<int> frame;
    std::optional<SampleRange> samples;
};

// A word for bash, in single quotes ('\'' for a quote inside).
std::string shell_quote(const std::string& s) {
    const bool plain = !s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                                                         "_./:=%+-,@") == std::string::npos;
    if (plain) return s;
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}
std::string shell_words(const std::vector<std::string>& words) {
    std::string line;
    for (const std::string& w : words) line += (line.empty() ? "" : " ") + shell_quote(w);
    return line;
}

std::string frame_label(int frame) {
    char label[32];
    std::snprintf(label, sizeof label, "f%04d-", frame);
    return label;
}
// Where a part of a frame goes: DIR/parts/[fNNNN-]part-LABEL.exr (LABEL: the task's part number
// or its sample range A-B); merge.sh takes every such file of the frame.
std::string part_prefix(const Submission& s, std::optional<int> frame) {
    return (fs::path(s.dir) / "parts" / ((frame ? frame_label(*frame) : std::string()) + "part-")).string();
}
std::string frame_output(const Submission& s, std::optional<int> frame) {
    return frame ? frame_path(s.output, *frame) : s.output;
}
std::vector<std::optional<int>> frames_of(const Submission& s) {
    std::vector<std::optional<int>> frames;
    if (!s.frames) return {std::nullopt};
    for (int f = s.frames->first; f <= s.frames->last; ++f) frames.push_back(f);
    return frames;
}

// The render flags every task passes (the threads: the CPUs Slurm gave the task, else all).
std::string render_flags(const Submission& s) {
    std::vector<std::string> flags = {"--backend", s.backend};
    if (s.backend == "trace")
        for (const std::string& f : {std::string("--spp"), std::to_string(s.spp), std::string("--seed"),
                                     std::to_string(s.seed), std::string("--max-depth"), std::to_string(s.max_depth)})
            flags.push_back(f);
    if (!s.filter.empty()) flags.insert(flags.end(), {"--filter", s.filter});
    if (!s.size.empty()) flags.insert(flags.end(), {"--size", s.size});
    flags.push_back("--quiet");
    return shell_words(flags) + " --threads \"${SLURM_CPUS_PER_TASK:-0}\"";
}

std::string script_head(const std::string& what) {
    return "#!/bin/bash\n# Written by senca submit: " + what +
           "\n# exec: senca is the task's process, so the scheduler's SIGTERM reaches it and a stopped\n"
           "# render keeps its finished samples (exit 143).\nset -eu\n";
}

// The array's script of a first submission: task T's frame and part by arithmetic.
std::string first_render_script(const Submission& s, int tasks) {
    const int k = std::max(1, s.parts);
    std::string text = script_head("task SLURM_ARRAY_TASK_ID (0.." + std::to_string(tasks - 1) + ") of the render array.");
    text += "task=${SLURM_ARRAY_TASK_ID:?\"runs as a task of a job array (sbatch --array)\"}\n";
    std::string command = "exec " + shell_quote(s.senca) + " render " + shell_quote(s.scene);
    if (s.frames) {
        text += "frame=$((" + std::to_string(s.frames->first) + (s.parts ? " + task / " + std::to_string(k) : " + task") + "))\n";
        command += " --frame \"$frame\"";
    }
    if (s.parts) {
        text += "part=$((task % " + std::to_string(k) + "))\n";
        const std::string dir = shell_quote((fs::path(s.dir) / "parts").string() + "/");
        command += " --part \"$part/" + std::to_string(k) + "\" -o " + dir + (s.frames ? "\"f$(printf %04d \"$frame\")-part-$part.exr\"" : "\"part-$part.exr\"");
    } else {
        command += " -o " + shell_quote(s.output);  // senca puts the frame's number in the pattern
    }
    return text + command + " " + render_flags(s) + "\n";
}

// The array's script of a resumed submission: one case per missing piece.
std::string resume_render_script(const Submission& s, const std::vector<Task>& tasks) {
    std::string text = script_head("the missing pieces of " + s.dir + ", task SLURM_ARRAY_TASK_ID (0.." +
                                   std::to_string(tasks.size() - 1) + ") each.");
    text += "task=${SLURM_ARRAY_TASK_ID:?\"runs as a task of a job array (sbatch --array)\"}\ncase \"$task\" in\n";
    for (size_t i = 0; i < tasks.size(); ++i) {
        const Task& t = tasks[i];
        std::string command = "exec " + shell_quote(s.senca) + " render " + shell_quote(s.scene);
        if (t.frame) command += " --frame " + std::to_string(*t.frame);
        if (t.samples) {
            command += " --sample-range " + format_sample_ranges({*t.samples}) + " -o " +
                       shell_quote(part_prefix(s, t.frame) + std::to_string(t.samples->begin) + "-" +
                                   std::to_string(t.samples->end) + ".exr");
        } else {
            command += " -o " + shell_quote(frame_output(s, t.frame));
        }
        text += "    " + std::to_string(i) + ") " + command + " " + render_flags(s) + " ;;\n";
    }
    return text + "    *) echo \"no task $task\" >&2; exit 2 ;;\nesac\n";
}

// The merge job's script: each frame's parts, which must hold every sample, into its output.
std::string merge_script(const Submission& s) {
    std::string text = "#!/bin/bash\n# Written by senca submit: merges each frame's parts once every render task has "
                       "succeeded;\n# --complete fails, writing nothing, if a frame's parts miss samples.\nset -eu\n";
    for (const std::optional<int>& frame : frames_of(s))
        text += shell_quote(s.senca) + " merge --complete " + shell_quote(part_prefix(s, frame)) + "*.exr -o " +
                shell_quote(frame_output(s, frame)) + "\n";
    return text;
}

std::vector<std::string> sbatch_options(const Submission& s, bool cpus) {
    std::vector<std::string> options;
    if (!s.partition.empty()) options.push_back("--partition=" + s.partition);
    if (!s.time_limit.empty()) options.push_back("--time=" + s.time_limit);
    if (cpus && s.cpus_per_task > 0) options.push_back("--cpus-per-task=" + std::to_string(s.cpus_per_task));
    options.insert(options.end(), s.sbatch_args.begin(), s.sbatch_args.end());
    return options;
}

// Runs sbatch; its --parsable output is "ID" or "ID;CLUSTER".
std::string sbatch(const Submission& s, const std::vector<std::string>& args) {
    const std::string command = shell_quote(s.sbatch) + " " + shell_words(args);
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw RenderError("senca submit: cannot run " + s.sbatch);
    std::string out;
    char buffer[256];
    while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
    const int status = pclose(pipe);
    const std::string id = out.substr(0, out.find_first_of(";\n"));
    if (status != 0 || id.empty() || id.find_first_not_of("0123456789_") != std::string::npos)
        throw RenderError("senca submit: " + s.sbatch + " failed (exit status " +
                          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : status) + ")" +
                          (out.empty() ? "" : ": " + out.substr(0, out.find('\n'))));
    return id;
}

void write_text(const fs::path& path, const std::string& text, bool executable) {
    const fs::path temporary = path.string() + ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary);
        out << text;
        if (!out) throw RenderError(path.string() + ": cannot write file");
    }
    if (executable) fs::permissions(temporary, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                                   fs::perms::others_read | fs::perms::others_exec);
    fs::rename(temporary, path);
}

std::string toml_string(const std::string& s) {
    std::ostringstream out;
    out << toml::value<std::string>(s);
    return out.str();
}

std::string record(const Submission& s) {
    std::string text = "# Written by senca submit: what was submitted; senca submit --resume reads it.\n";
    const auto line = [&](const char* key, const std::string& value) { text += std::string(key) + " = " + value + "\n"; };
    line("scene", toml_string(s.scene));
    line("output", toml_string(s.output));
    line("senca", toml_string(s.senca));
    line("sbatch", toml_string(s.sbatch));
    line("parts", std::to_string(s.parts));
    if (s.frames) line("frames", toml_string(std::to_string(s.frames->first) + ":" + std::to_string(s.frames->last)));
    line("backend", toml_string(s.backend));
    line("spp", std::to_string(s.spp));
    line("seed", std::to_string(s.seed));
    line("max_depth", std::to_string(s.max_depth));
    line("size", toml_string(s.size));
    line("filter", toml_string(s.filter));
    line("partition", toml_string(s.partition));
    line("time_limit", toml_string(s.time_limit));
    line("cpus_per_task", std::to_string(s.cpus_per_task));
    std::string args = "[";
    for (const std::string& a : s.sbatch_args) args += (args.size() > 1 ? ", " : "") + toml_string(a);
    line("sbatch_args", args + "]");
    return text;
}

Submission read_record(const std::string& dir) {
    const fs::path path = fs::path(dir) / "submission.toml";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        throw InputError(dir, 0, "--resume: not a senca submit folder (no submission.toml)");
    toml::table t;
    try {
        t = toml::parse_file(path.string());
    } catch (const toml::parse_error& e) {
        throw InputError(path.string(), int(e.source().begin.line), "TOML syntax error: " + std::string(e.description()));
    }
    Submission s;
    s.dir = fs::absolute(dir).lexically_normal().string();
    const auto text = [&](const char* key) { return t[key].value_or(std::string()); };
    s.scene = text("scene");
    s.output = text("output");
    s.senca = text("senca");
    s.sbatch = text("sbatch");
    s.parts = t["parts"].value_or(0);
    if (const std::string frames = text("frames"); !frames.empty()) s.frames = parse_frame_range(frames);
    s.backend = text("backend");
    s.spp = t["spp"].value_or(64);
    s.seed = uint32_t(t["seed"].value_or(int64_t(0)));
    s.max_depth = t["max_depth"].value_or(8);
    s.size = text("size");
    s.filter = text("filter");
    s.partition = text("partition");
    s.time_limit = text("time_limit");
    s.cpus_per_task = t["cpus_per_task"].value_or(0);
    if (const toml::array* args = t["sbatch_args"].as_array())
        for (const toml::node& a : *args) s.sbatch_args.push_back(a.value_or(std::string()));
    if (s.scene.empty() || s.output.empty() || s.senca.empty())
        throw InputError(path.string(), 0, "--resume: the record misses 'scene', 'output' or 'senca'");
    return s;
}

// The samples of `frame` that its parts in the folder hold (from their headers).
std::vector<SampleRange> held_samples(const Submission& s, std::optional<int> frame) {
    const fs::path prefix = part_prefix(s, frame);
    std::vector<SampleRange> held;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(prefix.parent_path(), ec)) {
        const std::string name = e.path().filename().string();
        const std::string want = prefix.filename().string();
        if (name.rfind(want, 0) != 0 || e.path().extension() != ".exr") continue;
        ImageMetadata header;
        read_image(e.path().string(), OutputEncoding::Linear, &header);
        const auto ranges = parse_sample_ranges(header.strings[kSampleRangeKey]);
        if (!ranges) throw InputError(e.path().string(), 0, "not a senca sample part (no senca.sampleRange)");
        held.insert(held.end(), ranges->begin(), ranges->end());
    }
    return held;
}

// Whether a frame's output is there and whole: an image file; an .exr of a stopped render
// holds fewer samples than its spp.
bool output_done(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return false;
    if (image_format_for(path) != ImageFormat::Exr) return true;
    ImageMetadata header;
    read_image(path, OutputEncoding::Linear, &header);
    const auto samples = header.ints.find(kSamplesKey), spp = header.ints.find(kSppKey);
    return samples == header.ints.end() || spp == header.ints.end() || samples->second >= spp->second;
}

void print_or_write(const Submission& s, bool dry_run, const std::string& name, const std::string& text) {
    const fs::path path = fs::path(s.dir) / name;
    if (dry_run)
        std::cout << "# " << path.string() << "\n" << text << "\n";
    else
        write_text(path, text, true);
}

// Submits the array of `tasks` tasks (script `render_name`, none if 0) and, with parts, the merge
// job after it; prints the ids (with --dry-run, the sbatch commands instead).
void submit(const Submission& s, bool dry_run, const std::string& render_name, int tasks, bool merge) {
    const std::string logs = (fs::path(s.dir) / "logs").string();
    std::string render_id;
    if (tasks > 0) {
        std::vector<std::string> args = {"--parsable", "--array=0-" + std::to_string(tasks - 1), "--job-name=senca-render",
                                         "--output=" + logs + "/render-%A_%a.log"};
        for (const std::string& o : sbatch_options(s, true)) args.push_back(o);
        args.push_back((fs::path(s.dir) / render_name).string());
        if (dry_run) {
            std::cout << "RENDER_JOB=$(" << shell_quote(s.sbatch) << " " << shell_words(args) << " | cut -d';' -f1)\n";
            render_id = "$RENDER_JOB";
        } else {
            render_id = sbatch(s, args);
            std::cout << "render job " << render_id << ": " << tasks << " task" << (tasks == 1 ? "" : "s")
                      << " (array 0-" << tasks - 1 << ")\n";
        }
    }
    if (merge) {
        std::vector<std::string> args = {"--parsable", "--job-name=senca-merge", "--output=" + logs + "/merge-%j.log"};
        if (!render_id.empty()) args.insert(args.end(), {"--dependency=afterok:" + render_id, "--kill-on-invalid-dep=yes"});
        for (const std::string& o : sbatch_options(s, false)) args.push_back(o);
        args.push_back((fs::path(s.dir) / "merge.sh").string());
        if (dry_run) {
            std::string line = shell_quote(s.sbatch) + " " + shell_words(args);
            if (!render_id.empty()) {  // the dependency names the render job as the shell expands it
                const std::string quoted = shell_quote("--dependency=afterok:$RENDER_JOB");
                line.replace(line.find(quoted), quoted.size(), "--dependency=afterok:$RENDER_JOB");
            }
            std::cout << line << "\n";
        } else {
            const std::string id = sbatch(s, args);
            std::cout << "merge job " << id << ": "
                      << (render_id.empty() ? "merges the parts" : "after every task of " + render_id + " succeeds") << "\n";
        }
    }
    std::cout.flush();
}

int run_first(const SubmitCommandFlags& f) {
    Submission s;
    if (f.input.empty() || f.output.empty()) throw InputError("senca submit: give SCENE and -o OUT (or --resume DIR)");
    if (f.parts == 0 && f.frames.empty()) throw InputError("senca submit: nothing to split: give --parts K and/or --frames A:B");
    s.scene = fs::absolute(f.input).lexically_normal().string();
    s.output = fs::absolute(f.output).lexically_normal().string();
    s.parts = f.parts;
    s.backend = f.backend;
    s.spp = f.spp;
    s.seed = f.seed;
    s.max_depth = f.max_depth;
    s.size = f.size;
    s.filter = f.filter;
    s.partition = f.partition;
    s.time_limit = f.time_limit;
    s.cpus_per_task = f.cpus_per_task;
    s.sbatch_args = f.sbatch_args;
    s.sbatch = f.sbatch;
    std::error_code ec;
    s.senca = !f.senca.empty() ? fs::absolute(f.senca).string() : fs::read_symlink("/proc/self/exe", ec).string();
    const ImageFormat format = check_output_path(frame_path(s.output, 0));
    if (s.parts) {
        if (s.backend != "trace") throw InputError("--parts: splits the samples of --backend trace only");
        if (s.parts > s.spp) throw InputError("--parts " + std::to_string(s.parts) + " splits --spp " + std::to_string(s.spp) + " into more parts than samples");
        if (format != ImageFormat::Exr) throw InputError(f.output, 0, "--parts: the merge of the parts writes an .exr file");
    }
    if (!f.frames.empty()) {
        s.frames = parse_frame_range(f.frames);
        if (s.frames->count() > 1 && !has_frame_pattern(s.output))
            throw InputError(f.output, 0, "--frames " + f.frames + " renders " + std::to_string(s.frames->count()) +
                                              " frames: the output name needs a frame-number pattern, e.g. out-%04d.png");
        check_frames_in_animation(s.scene, *s.frames);
    } else if (has_frame_pattern(s.output)) {
        throw InputError(f.output, 0, "the output name has a frame-number pattern: give --frames A:B");
    }
    // The scene loads (its first frame), so a bad file fails here and not in every task.
    LoadOptions load;
    if (s.frames) load.frame = s.frames->first;
    (void)load_scene(s.scene, load);
    // The default folder: the output's name without its frame pattern and extension, + "-job".
    const std::string base = std::regex_replace(fs::path(s.output).replace_extension().string(), std::regex("[-_.]?%(0[1-9])?d"), "");
    s.dir = fs::absolute(f.dir.empty() ? base + "-job" : f.dir).lexically_normal().string();
    if (fs::exists(fs::path(s.dir) / "submission.toml", ec))
        throw InputError(s.dir, 0, "a submission is there already: use --resume " + s.dir + ", or another --dir");
    const int tasks = (s.frames ? s.frames->count() : 1) * std::max(1, s.parts);
    if (!f.dry_run) {
        fs::create_directories(fs::path(s.dir) / "parts");
        fs::create_directories(fs::path(s.dir) / "logs");
    }
    print_or_write(s, f.dry_run, "render.sh", first_render_script(s, tasks));
    if (s.parts) print_or_write(s, f.dry_run, "merge.sh", merge_script(s));
    if (!f.dry_run) write_text(fs::path(s.dir) / "submission.toml", record(s), false);
    if (!f.dry_run) std::cout << "senca submit: " << s.dir << "\n";
    submit(s, f.dry_run, "render.sh", tasks, s.parts > 0);
    return 0;
}

int run_resume(const SubmitCommandFlags& f, CLI::App& command) {
    Submission s = read_record(f.resume);
    // Slurm settings given again replace the recorded ones.
    if (command.count("--partition")) s.partition = f.partition;
    if (command.count("--time-limit")) s.time_limit = f.time_limit;
    if (command.count("--cpus-per-task")) s.cpus_per_task = f.cpus_per_task;
    if (command.count("--sbatch-arg")) s.sbatch_args = f.sbatch_args;
    if (command.count("--sbatch")) s.sbatch = f.sbatch;
    std::vector<Task> tasks;
    bool merge = false;
    for (const std::optional<int>& frame : frames_of(s)) {
        if (s.parts) {
            const std::vector<SampleRange> missing = missing_samples(held_samples(s, frame), s.spp);
            for (const SampleRange& r : missing) tasks.push_back({frame, r});
            if (!output_done(frame_output(s, frame))) merge = true;
        } else if (!output_done(frame_output(s, frame))) {
            tasks.push_back({frame, std::nullopt});
        }
    }
    if (tasks.empty() && !merge) {
        std::cout << "senca submit --resume: " << s.dir << " is complete, nothing to submit\n";
        return 0;
    }
    std::string name;
    if (!tasks.empty()) {
        for (int n = 1;; ++n)
            if (name = "render-resume-" + std::to_string(n) + ".sh"; !fs::exists(fs::path(s.dir) / name)) break;
        print_or_write(s, f.dry_run, name, resume_render_script(s, tasks));
    }
    if (!f.dry_run) std::cout << "senca submit --resume: " << s.dir << ": " << tasks.size() << " missing piece"
                              << (tasks.size() == 1 ? "" : "s") << "\n";
    submit(s, f.dry_run, name, int(tasks.size()), merge);
    return 0;
}

}  // namespace

CLI::App* add_submit_command(CLI::App& app, SubmitCommandFlags& f) {
    CLI::App* c = app.add_subcommand("submit", "render on a Slurm cluster: a job array of parts or frames, then their merge");
    c->add_option("input", f.input, "scene file (.toml), mesh (.obj) or glTF model (.gltf, .glb)");
    c->add_option("-o,--output", f.output, "the merged image (.exr with --parts), a %04d pattern for --frames");
    c->add_option("--parts", f.parts, "split every frame's samples into K array tasks (--backend trace)")->check(CLI::Range(1, 100000));
    c->add_option("--frames", f.frames, "frames A:B of an animated scene, an array task each (each frame and part with --parts)");
    c->add_option("--resume", f.resume, "submit only what the submission in DIR is missing, and its merge");
    c->add_option("--dir", f.dir, "the submission folder: scripts, record, parts, logs (default: OUT without extension + -job)");
    c->add_flag("--dry-run", f.dry_run, "print the scripts and the sbatch commands; write and submit nothing");
    c->add_option("--backend", f.backend, "raster, gl or trace (default raster; --parts needs trace)")
        ->check(CLI::IsMember({"raster", "gl", "trace"}));
    c->add_option("--spp", f.spp, "trace: samples per pixel (default 64)")->check(CLI::Range(1, 1 << 20));
    c->add_option("--seed", f.seed, "trace: seed of the random numbers (default 0)");
    c->add_option("--max-depth", f.max_depth, "trace: most bounces of a path (default 8)")->check(CLI::Range(0, 1024));
    c->add_option("--filter", f.filter, "trace: pixel filter, box or gaussian")->check(CLI::IsMember({"box", "gaussian"}));
    c->add_option("--size", f.size, "image size WxH");
    c->add_option("--partition", f.partition, "sbatch --partition");
    c->add_option("--time-limit", f.time_limit, "sbatch --time of each task, e.g. 2:00:00");
    c->add_option("--cpus-per-task", f.cpus_per_task, "sbatch --cpus-per-task; each task renders on that many threads")
        ->check(CLI::Range(1, 4096));
    c->add_option("--sbatch-arg", f.sbatch_args, "an extra sbatch argument, e.g. --sbatch-arg=--mem=8G (repeatable)")
        ->allow_extra_args(false);
    c->add_option("--sbatch", f.sbatch, "the sbatch program (default: sbatch on the PATH)");
    c->add_option("--senca", f.senca, "the senca the tasks run (default: this one; it must be on the nodes' file system)");
    return c;
}

int run_submit_command(const SubmitCommandFlags& f, CLI::App& command) {
    if (!f.resume.empty()) {
        if (!f.input.empty() || !f.output.empty() || f.parts || !f.frames.empty())
            throw InputError("--resume DIR takes the scene, output, parts and frames from DIR/submission.toml");
        return run_resume(f, command);
    }
    // The tasks would be refused it: refuse it before anything is submitted.
    refuse_ignored_options(command, {f.backend}, "this submission is --backend " + f.backend);
    return run_first(f);
}

}  // namespace senca
