// `senca submit` without a cluster: the scripts and sbatch commands it makes (--dry-run and a
// stand-in sbatch that records its arguments), the task scripts run by hand as Slurm would run
// them (their parts merge to the one-machine render), --resume finding the missing samples and
// frames, and one-line errors. tests/slurm/ runs the same against a real one-node Slurm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "core/image_file.h"
#include "render/sample_parts.h"
#include "test_support.h"

using namespace senca;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }
std::string scene(const std::string& name) { return quote(test::source_dir() + "/scenes/" + name); }
const std::string kCornell = " --backend trace --spp 64 --seed 2 --max-depth 4 --size 16x16";

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }
bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A stand-in for sbatch: appends its arguments to DIR/sbatch.log, prints "ID;cluster" with ids
// from 100 up.
std::string fake_sbatch(const std::string& dir) {
    const std::string log = dir + "/sbatch.log";
    const std::string path = test::write_file(dir, "sbatch", "#!/bin/bash\nn=$(( $(cat '" + log +
                                                                 "' 2>/dev/null | wc -l) + 100 ))\necho \"$*\" >> '" + log +
                                                                 "'\necho \"$n;cluster\"\n");
    test::run_command("chmod +x " + quote(path));
    return path;
}

// Runs a task script as a job array runs it.
test::CommandResult run_task(const std::string& script, int task) {
    return test::run_command("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " + quote(script));
}

double worst_relative(const std::string& a_path, const std::string& b_path) {
    const Image a = read_image(a_path, OutputEncoding::Linear), b = read_image(b_path, OutputEncoding::Linear);
    EXPECT_EQ(a.pixels.size(), b.pixels.size());
    double worst = 0;
    for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = a.pixels[i][c], y = b.pixels[i][c], s = std::max(std::abs(x), std::abs(y));
            if (s > 0) worst = std::max(worst, std::abs(x - y) / s);
        }
    return worst;
}

TEST(Submit, DryRunPrintsTheScriptsAndTheSbatchCommandsAndWritesNothing) {
    const std::string dir = test::scratch_dir();
    const test::CommandResult r = test::run_senca(
        "submit " + scene("cornell-box.toml") + kCornell + " --parts 4 -o " + quote(dir + "/c.exr") +
        " --dry-run --partition render --time-limit 1:00:00 --cpus-per-task 2 --sbatch-arg=--mem=1G");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const std::string& part :
         {"# " + dir + "/c-job/render.sh", "# " + dir + "/c-job/merge.sh", std::string("part=$((task % 4))"),
          std::string("--part \"$part/4\""), std::string("--threads \"${SLURM_CPUS_PER_TASK:-0}\""),
          std::string("merge --complete"), std::string("--array=0-3 --job-name=senca-render"),
          std::string("--partition=render --time=1:00:00 --cpus-per-task=2 --mem=1G"),
          std::string("--dependency=afterok:$RENDER_JOB --kill-on-invalid-dep=yes --partition=render --time=1:00:00 --mem=1G")})
        EXPECT_TRUE(contains(r.output, part)) << "wanted '" << part << "' in:\n" << r.output;
    EXPECT_EQ(test::files_in(dir), std::vector<std::string>{});
}

TEST(Submit, FramesAndPartsMakeATaskPerFrameAndPart) {
    const std::string dir = test::scratch_dir();
    const test::CommandResult r = test::run_senca("submit " + scene("turntable.toml") +
                                                  " --backend trace --spp 8 --parts 2 --frames 3:5 -o " +
                                                  quote(dir + "/t-%04d.exr") + " --dry-run");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "frame=$((3 + task / 2))")) << r.output;
    EXPECT_TRUE(contains(r.output, "--array=0-5 ")) << r.output;
    EXPECT_TRUE(contains(r.output, "parts/f0004-part-*.exr -o " + dir + "/t-0004.exr")) << r.output;
    EXPECT_TRUE(contains(r.output, "# " + dir + "/t-job/render.sh")) << r.output;  // the pattern left out of the folder's name
}

TEST(Submit, TheTaskScriptsRunByHandMergeToTheOneMachineRenderAndResumeFindsTheRest) {
    const std::string dir = test::scratch_dir();
    const std::string sbatch = fake_sbatch(dir);
    test::CommandResult r =
        test::run_senca("submit " + scene("cornell-box.toml") + kCornell + " --parts 4 -o " + quote(dir + "/c.exr") +
                        " --sbatch " + quote(sbatch));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output, "senca submit: " + dir + "/c-job\nrender job 100: 4 tasks (array 0-3)\n"
                        "merge job 101: after every task of 100 succeeds\n");
    const std::string job = dir + "/c-job";
    EXPECT_EQ(test::files_in(job), (std::vector<std::string>{"logs", "merge.sh", "parts", "render.sh", "submission.toml"}));
    const std::string log = test::read_bytes(dir + "/sbatch.log");
    EXPECT_EQ(lines(log), 2);
    EXPECT_TRUE(contains(log, "--dependency=afterok:100 --kill-on-invalid-dep=yes")) << log;

    // Tasks 0, 1 and 3 run; task 2 (samples 16:32 of 64) never did.
    for (int task : {0, 1, 3}) ASSERT_EQ(run_task(job + "/render.sh", task).exit_code, 0);
    EXPECT_EQ(test::files_in(job + "/parts"), (std::vector<std::string>{"part-0.exr", "part-1.exr", "part-3.exr"}));
    ImageMetadata header;
    read_image(job + "/parts/part-1.exr", OutputEncoding::Linear, &header);
    EXPECT_EQ(header.strings[kSampleRangeKey], "16:32");
    r = test::run_command("bash " + quote(job + "/merge.sh"));
    EXPECT_NE(r.exit_code, 0);  // --complete: samples 32:48 are missing
    EXPECT_TRUE(contains(r.output, "samples 32:48 of 64 are missing")) << r.output;
    EXPECT_FALSE(test::file_exists(dir + "/c.exr"));

    r = test::run_senca("submit --resume " + quote(job));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output, "senca submit --resume: " + job + ": 1 missing piece\nrender job 102: 1 task (array 0-0)\n"
                        "merge job 103: after every task of 102 succeeds\n");
    const std::string resume = test::read_bytes(job + "/render-resume-1.sh");
    EXPECT_TRUE(contains(resume, "0) exec")) << resume;
    EXPECT_TRUE(contains(resume, "--sample-range 32:48 -o " + job + "/parts/part-32-48.exr")) << resume;
    ASSERT_EQ(run_task(job + "/render-resume-1.sh", 0).exit_code, 0);
    EXPECT_EQ(run_task(job + "/render-resume-1.sh", 1).exit_code, 2);  // no such task
    r = test::run_command("bash " + quote(job + "/merge.sh"));
    ASSERT_EQ(r.exit_code, 0) << r.output;

    const std::string one = dir + "/one.exr";
    ASSERT_EQ(test::run_senca("render " + scene("cornell-box.toml") + kCornell + " -o " + quote(one) + " --quiet").exit_code, 0);
    EXPECT_LE(worst_relative(one, dir + "/c.exr"), 1e-5);
    r = test::run_senca("submit --resume " + quote(job));
    EXPECT_EQ(r.output, "senca submit --resume: " + job + " is complete, nothing to submit\n");
}

TEST(Submit, ResumeOfFramesSubmitsTheMissingFrames) {
    const std::string dir = test::scratch_dir();
    const std::string sbatch = fake_sbatch(dir);
    test::CommandResult r = test::run_senca("submit " + scene("turntable.toml") + " --size 32x24 --frames 0:3 -o " +
                                            quote(dir + "/t-%04d.png") + " --sbatch " + quote(sbatch));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output, "senca submit: " + dir + "/t-job\nrender job 100: 4 tasks (array 0-3)\n");  // no merge job
    for (int task : {0, 2}) ASSERT_EQ(run_task(dir + "/t-job/render.sh", task).exit_code, 0);
    EXPECT_TRUE(test::file_exists(dir + "/t-0002.png"));
    r = test::run_senca("submit --resume " + quote(dir + "/t-job"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "2 missing pieces")) << r.output;
    const std::string resume = test::read_bytes(dir + "/t-job/render-resume-1.sh");
    EXPECT_TRUE(contains(resume, "0) exec")) << resume;
    EXPECT_TRUE(contains(resume, "--frame 1 -o " + dir + "/t-0001.png")) << resume;
    EXPECT_TRUE(contains(resume, "1) exec")) << resume;
    EXPECT_TRUE(contains(resume, "--frame 3 -o " + dir + "/t-0003.png")) << resume;
}

TEST(Submit, BadRequestsAreOneLineErrorsAndSubmitNothing) {
    const std::string dir = test::scratch_dir();
    const std::string sbatch = fake_sbatch(dir);
    const auto expect = [&](const std::string& args, const std::string& line) {
        const test::CommandResult r = test::run_senca("submit " + args + " --sbatch " + quote(sbatch));
        EXPECT_EQ(r.exit_code, 2) << args;
        EXPECT_EQ(r.output, "senca: " + line + "\n") << args;
    };
    const std::string cornell = scene("cornell-box.toml"), out = quote(dir + "/c.exr");
    expect(cornell + " -o " + out, "senca submit: nothing to split: give --parts K and/or --frames A:B");
    expect(cornell + " --parts 4 -o " + out, "--parts: splits the samples of --backend trace only");
    expect(cornell + " --backend trace --spp 2 --parts 4 -o " + out, "--parts 4 splits --spp 2 into more parts than samples");
    expect(cornell + " --backend trace --parts 4 -o " + quote(dir + "/c.png"), dir + "/c.png: --parts: the merge of the parts writes an .exr file");
    expect(scene("turntable.toml") + " --frames 0:3 -o " + quote(dir + "/t.png"),
           dir + "/t.png: --frames 0:3 renders 4 frames: the output name needs a frame-number pattern, e.g. out-%04d.png");
    expect(cornell + " --frames 0:3 -o " + quote(dir + "/t-%d.png"), test::source_dir() + "/scenes/cornell-box.toml: --frames: the scene has no [animation]");
    expect("--resume " + quote(dir), dir + ": --resume: not a senca submit folder (no submission.toml)");
    expect("--resume " + quote(dir) + " " + cornell, "--resume DIR takes the scene, output, parts and frames from DIR/submission.toml");
    EXPECT_FALSE(test::file_exists(dir + "/sbatch.log"));
    // A second submission into the same folder.
    ASSERT_EQ(test::run_senca("submit " + cornell + " --backend trace --parts 2 -o " + out + " --sbatch " + quote(sbatch)).exit_code, 0);
    expect(cornell + " --backend trace --parts 2 -o " + out,
           dir + "/c-job: a submission is there already: use --resume " + dir + "/c-job, or another --dir");
}

TEST(Submit, AFailingSbatchIsAnErrorWithItsMessage) {
    const std::string dir = test::scratch_dir();
    const std::string sbatch = test::write_file(dir, "sbatch", "#!/bin/bash\necho 'sbatch: error: invalid partition' >&2\nexit 1\n");
    test::run_command("chmod +x " + quote(sbatch));
    const test::CommandResult r = test::run_senca("submit " + scene("cornell-box.toml") + " --backend trace --parts 2 -o " +
                                                  quote(dir + "/c.exr") + " --sbatch " + quote(sbatch));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(contains(r.output, "sbatch: error: invalid partition")) << r.output;
    EXPECT_TRUE(contains(r.output, "senca: senca submit: " + sbatch + " failed (exit status 1)")) << r.output;
}

TEST(RenderPart, PartsOfKCoverTheSamplesOnceAndMergeToTheWhole) {
    EXPECT_EQ(format_sample_ranges({part_sample_range(0, 3, 10), part_sample_range(1, 3, 10), part_sample_range(2, 3, 10)}),
              "0:3,3:6,6:10");
    const std::string dir = test::scratch_dir();
    std::string parts;
    for (int i = 0; i < 3; ++i) {
        const std::string out = dir + "/p" + std::to_string(i) + ".exr";
        const test::CommandResult r = test::run_senca("render " + scene("cornell-box.toml") + kCornell + " --part " +
                                                      std::to_string(i) + "/3 -o " + quote(out) + " --quiet");
        ASSERT_EQ(r.exit_code, 0) << r.output;
        parts += " " + quote(out);
    }
    ASSERT_EQ(test::run_senca("merge --complete" + parts + " -o " + quote(dir + "/m.exr")).exit_code, 0);
    ASSERT_EQ(test::run_senca("render " + scene("cornell-box.toml") + kCornell + " -o " + quote(dir + "/one.exr") + " --quiet").exit_code, 0);
    EXPECT_LE(worst_relative(dir + "/one.exr", dir + "/m.exr"), 1e-5);
    for (const std::string bad : {"3/3", "1/0", "a/b", "1/65"}) {
        const test::CommandResult r = test::run_senca("render " + scene("cornell-box.toml") + kCornell + " --part " + bad +
                                                      " -o " + quote(dir + "/x.exr"));
        EXPECT_EQ(r.exit_code, 2) << bad;
        EXPECT_EQ(lines(r.output), 1) << r.output;
        EXPECT_TRUE(contains(r.output, "--part")) << r.output;
    }
}

}  // namespace
