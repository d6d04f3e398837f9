#include "core/memory_budget.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace senca {

namespace {

// SENCA_MEMORY_BUDGET_MIB as a positive number of MiB, or nothing.
std::optional<int64_t> budget_from_environment() {
    const char* text = std::getenv("SENCA_MEMORY_BUDGET_MIB");
    if (!text || !*text) return std::nullopt;
    int64_t mib = 0;
    const char* end = text + std::strlen(text);
    auto [stop, ec] = std::from_chars(text, end, mib);
    if (ec != std::errc() || stop != end || mib <= 0 || mib > (int64_t(1) << 40)) return std::nullopt;
    return mib << 20;
}

}  // namespace

int64_t memory_budget() {
    if (auto b = budget_from_environment()) return *b;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0) return int64_t(4) << 30;  // unknown: assume an 8 GiB machine
    return int64_t(pages) * int64_t(page) / 2;
}

std::string bytes_text(int64_t bytes) {
    static const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = double(bytes);
    int u = 0;
    while (v >= 1024 && u < 6) v /= 1024, ++u;
    if (u == 0) return std::to_string(bytes) + " bytes";
    // One decimal below 10 (rounded up, so a figure is never under what is needed), else whole.
    char buffer[32];
    if (v < 10) std::snprintf(buffer, sizeof buffer, "%.1f %s", std::ceil(v * 10) / 10, units[u]);
    else std::snprintf(buffer, sizeof buffer, "%.0f %s", std::ceil(v), units[u]);
    return buffer;
}

std::optional<std::string> over_memory_budget(int64_t bytes, const std::string& what, const std::string& lower) {
    const int64_t budget = memory_budget();
    if (bytes >= 0 && bytes <= budget) return std::nullopt;
    const std::string whose = budget_from_environment() ? "SENCA_MEMORY_BUDGET_MIB" : "half of this machine's memory";
    return what + " would take " + bytes_text(bytes) + " of memory, over the budget of " + bytes_text(budget) + " (" +
           whose + "); " + lower;
}

}  // namespace senca
