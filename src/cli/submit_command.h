// `senca submit SCENE -o OUT --parts K and/or --frames A:B`: a render on a Slurm cluster. It
// writes a submission folder (the batch scripts, a record of the submission, the parts and the
// logs), submits a job array of the render tasks (`sbatch --array`) and a merge job that runs
// once every task has succeeded (`--dependency=afterok`), and prints the job ids. The work of a
// task is only senca commands (`senca render --part I/K` or `--sample-range A:B`, `--frame N`;
// `senca merge --complete`), so the same split runs on any scheduler with job arrays.
//
// A task stopped by the scheduler (scancel, a time limit, preemption: SIGTERM) keeps the sample
// passes it finished as a part; its array then fails and the merge job is dropped
// (--kill-on-invalid-dep). `senca submit --resume DIR` reads the parts and outputs in the folder
// and submits only the missing samples or frames, and a new merge job after them.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace senca {

struct SubmitCommandFlags {
    std::string input, output;
    int parts = 0;       // --parts K: split each frame's samples into K array tasks (0: no split)
    std::string frames;  // --frames A:B: an array task per frame (per frame and part with --parts)
    std::string resume;  // --resume DIR: submit what the submission in DIR is missing
    std::string dir;     // the submission folder (default: OUT without its extension, + "-job")
    bool dry_run = false;
    // The render: passed to every task.
    std::string backend = "raster", size, filter;
    int spp = 64, max_depth = 8;
    uint32_t seed = 0;
    // Slurm: passed to sbatch.
    std::string partition, time_limit;
    int cpus_per_task = 0;
    std::vector<std::string> sbatch_args;
    std::string sbatch = "sbatch";  // the program that submits
    std::string senca;              // the senca the tasks run (default: this one)
};

// Adds the `submit` subcommand to the app, filling flags when it is parsed.
CLI::App* add_submit_command(CLI::App& app, SubmitCommandFlags& flags);

// Submits (or with --dry-run prints) the jobs; InputError on bad input, before anything is
// written or submitted; RenderError when sbatch fails.
int run_submit_command(const SubmitCommandFlags& flags, CLI::App& command);

}  // namespace senca
