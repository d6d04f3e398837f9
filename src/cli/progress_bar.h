// A progress bar on stderr, shown only on a terminal and only for renders over a second.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace senca {

class ProgressBar {
public:
    // enabled: false for --quiet; the bar also stays hidden when stderr is not a terminal.
    ProgressBar(std::string label, bool enabled);
    ~ProgressBar();
    // Thread-safe; fraction in [0, 1].
    void update(float fraction);

private:
    std::string label_;
    bool enabled_;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    std::atomic<bool> shown_{false};
    double last_draw_s_ = -1.0;
};

}  // namespace senca
