#include "cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace senca {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled && isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
    if (shown_) std::fputs("\n", stderr);
}

void ProgressBar::update(float fraction) {
    if (!enabled_) return;
    double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 1.0) return;
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is drawing; skip
    if (elapsed - last_draw_s_ < 0.1 && fraction < 1.0f) return;
    last_draw_s_ = elapsed;
    constexpr int kWidth = 40;
    int filled = int(fraction * kWidth + 0.5f);
    std::string bar(size_t(filled), '#');
    bar.append(size_t(kWidth - filled), '.');
    double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r%s [%s] %3d%% %.1fs left ", label_.c_str(), bar.c_str(), int(fraction * 100 + 0.5f), left);
    std::fflush(stderr);
    shown_ = true;
}

}  // namespace senca
