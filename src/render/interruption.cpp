#include "render/interruption.h"

#include <atomic>
#include <csignal>

namespace senca {

namespace {

// A lock-free atomic is async-signal-safe to store from a handler (C++17 [support.signal]).
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction g_previous_int, g_previous_term;

extern "C" void note_signal(int signal) { g_signal.store(signal); }

}  // namespace

StopOnSignals::StopOnSignals() {
    struct sigaction action {};
    action.sa_handler = note_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // blocking calls in flight go on; the render polls the flag
    sigaction(SIGINT, &action, &g_previous_int);
    sigaction(SIGTERM, &action, &g_previous_term);
}

StopOnSignals::~StopOnSignals() {
    sigaction(SIGINT, &g_previous_int, nullptr);
    sigaction(SIGTERM, &g_previous_term, nullptr);
}

bool StopOnSignals::requested() { return g_signal.load() != 0; }
int StopOnSignals::signal_number() { return g_signal.load(); }

const char* StopOnSignals::signal_name() {
    switch (g_signal.load()) {
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        case 0: return "no signal";
    }
    return "a signal";
}

void StopOnSignals::request_for_test(int signal) { g_signal.store(signal); }

}  // namespace senca
