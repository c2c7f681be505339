#pragma once
// The artist's stop: SIGINT or SIGTERM sets a flag the optimizer reads once per iteration, so
// the run finishes its iteration, writes the best pattern and closes its run file properly.
// The handler restores the default action, so a second Ctrl-C ends the program at once.
#include <atomic>

namespace lp {

std::atomic<bool>& stop_flag();
void install_stop_signals();

}  // namespace lp
