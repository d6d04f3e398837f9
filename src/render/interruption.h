// Stopping a long render cleanly on SIGINT or SIGTERM (Ctrl-C, `scancel`, a preempting
// scheduler): while a StopOnSignals lives, those signals only raise a flag that the render polls
// between its sample passes, so it can write the samples it finished (an hour of samples is not
// thrown away) and exit with the shell's status for the signal, 128 + its number (130, 143).
#pragma once

namespace senca {

class StopOnSignals {
public:
    StopOnSignals();   // catches SIGINT and SIGTERM
    ~StopOnSignals();  // restores the handlers that were there before
    StopOnSignals(const StopOnSignals&) = delete;
    StopOnSignals& operator=(const StopOnSignals&) = delete;

    // Whether a signal came (async-signal-safe flag, readable from any thread).
    static bool requested();
    // The signal that came (0: none).
    static int signal_number();
    // The exit status a shell gives a process that a signal ended: 128 + the signal's number.
    static int exit_status() { return 128 + signal_number(); }
    // "SIGINT", "SIGTERM".
    static const char* signal_name();
    // For tests: as if the signal had come (0 clears it).
    static void request_for_test(int signal);
};

}  // namespace senca
