#pragma once
// The temporaries OutputFile is filling (output_file.h), so that a terminating signal removes
// them: SIGTERM or Ctrl-C would otherwise kill a command before any destructor runs and leave
// "<name>.tmp-<pid>" beside its outputs (export's scene and buffer, a frame, an index).
namespace lp {

// Remembers a temporary's path, which must stay valid until forget_temporary(slot); returns the
// slot, or -1 when every slot is taken (that temporary is then left behind by a signal).
int remember_temporary(const char* path);
void forget_temporary(int slot);

// Remembers a child process that writes into a temporary (ffmpeg filling a video): a signal
// kills it before the temporary is removed, or it would go on writing the file after we are gone.
// Returns the slot, or -1 when every slot is taken.
int remember_child(int pid);
void forget_child(int slot);

// SIGINT, SIGTERM and SIGHUP remove every remembered temporary, then end the process as their
// default action does (the exit status still names the signal); one the process was started
// ignoring stays ignored. For commands that have no graceful stop; those that do
// (install_stop_signals) call die_of_signal() on a second signal.
void clean_temporaries_on_signals();

// From a signal handler: removes the temporaries and ends the process by `sig`'s default action.
// Async-signal-safe.
void die_of_signal(int sig);

// Kills (and reaps) every remembered child, then removes every remembered temporary: for a
// process about to end without unwinding (_Exit). Async-signal-safe.
void remove_temporaries();

}  // namespace lp
