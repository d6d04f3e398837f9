// A progress bar on stderr, shown only on a terminal and only for renders over a second.
// For path tracing it also shows the paths (camera samples) traced per second.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace senca {

class ProgressBar {
public:
    // enabled: false for --quiet; the bar also stays hidden when stderr is not a terminal.
    // total_paths > 0 (pixels x samples per pixel of the whole job) adds the rate in paths/s.
    ProgressBar(std::string label, bool enabled, double total_paths = 0);
    ~ProgressBar();
    // Thread-safe; fraction in [0, 1]. The paths done are fraction x total_paths.
    void update(float fraction);
    // Thread-safe; for jobs whose paths are not proportional to the fraction (a time budget).
    void update(float fraction, double paths_done);

    // The bar's text for a state, e.g. "trace [####....]  50% 1.2 Mpaths/s 3.0s left";
    // paths_per_second < 0 leaves the rate out.
    static std::string line(const std::string& label, float fraction, double paths_per_second, double seconds_left);

private:
    std::string label_;
    bool enabled_;
    double total_paths_;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    std::atomic<bool> shown_{false};
    double last_draw_s_ = -1.0;
};

}  // namespace senca
