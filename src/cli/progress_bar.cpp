#include "cli/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace senca {

ProgressBar::ProgressBar(std::string label, bool enabled, double total_paths)
    : label_(std::move(label)),
      enabled_(enabled && isatty(STDERR_FILENO)),
      total_paths_(total_paths),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
    if (shown_) std::fputs("\n", stderr);
}

std::string ProgressBar::line(const std::string& label, float fraction, double paths_per_second, double seconds_left) {
    fraction = std::clamp(fraction, 0.0f, 1.0f);
    constexpr int kWidth = 40;
    const int filled = int(fraction * kWidth + 0.5f);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(kWidth - filled), '.');
    char rate[48] = "";
    if (paths_per_second >= 0) {
        if (paths_per_second >= 1e6)
            std::snprintf(rate, sizeof rate, " %.2f Mpaths/s", paths_per_second * 1e-6);
        else
            std::snprintf(rate, sizeof rate, " %.1f kpaths/s", paths_per_second * 1e-3);
    }
    char text[256];
    std::snprintf(text, sizeof text, "%s [%s] %3d%%%s %.1fs left", label.c_str(), bar.c_str(), int(fraction * 100 + 0.5f),
                  rate, seconds_left);
    return text;
}

void ProgressBar::update(float fraction) { update(fraction, total_paths_ > 0 ? fraction * total_paths_ : -1.0); }

void ProgressBar::update(float fraction, double paths_done) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 1.0) return;
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is drawing; skip
    if (elapsed - last_draw_s_ < 0.1 && fraction < 1.0f) return;
    last_draw_s_ = elapsed;
    // The time left at the rate so far: elapsed x (1 - f) / f.
    const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    const double rate = paths_done >= 0 ? paths_done / elapsed : -1.0;
    // Trailing spaces wipe what a longer previous line left.
    std::fprintf(stderr, "\r%s  ", line(label_, fraction, rate, left).c_str());
    std::fflush(stderr);
    shown_ = true;
}

}  // namespace senca
