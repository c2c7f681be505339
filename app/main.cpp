// lightplan: fills an artist's grey lighting plan with instances of elemental shapes, animates
// them, and writes frames and video. See `lightplan --help`.
#include <cstdio>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "app/cli/commands.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/track/hdf5_util.h"
#include "lightplan/build_info.h"

namespace {

void print_help() {
  std::printf(
      "usage: lightplan COMMAND [options]\n\n"
      "Fills an artist's grey lighting plan with many instances of a few elemental shapes, placed by\n"
      "stochastic optimization (Ji, Gooch, Gammon, Wyvill: Rendering Artistic Light Patterns), then\n"
      "animates, colours and writes them as frames, video or light masks.\n\ncommands:\n");
  for (const auto& c : lp::cli::commands()) std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf(
      "\n'lightplan COMMAND --help' describes a command's options.\n"
      "Exit codes: 0 success, 1 an output could not be written or internal failure, 2 bad input.\n");
}

// Exit code 1 without running the exit handlers. HDF5 1.10.8 keeps a file whose last flush failed
// (a full disk, a size limit) open inside the library, and its own exit handler then crashes
// closing it; on a failing path there is nothing left for the handlers to save.
int failed_exit() {
  std::fflush(nullptr);
  std::_Exit(1);
}

}  // namespace

// Leaks that are not ours, for the sanitizer tree's LeakSanitizer; harmless otherwise. HDF5 1.10
// leaks an internal block when a damaged file's link walk fails partway (H5Lvisit on a flipped
// byte, tests/run_file_readers_test.cpp); its frames are all inside the library, which LSan's
// fast unwinder cannot leave, so the library is named. (OpenImageIO's PNG message leak as in
// tests/support/sanitizer_suppressions.cpp.)
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libhdf5_serial.so\nleak:OpenImageIO_v2_4::ImageInput::geterror\n";
}
// A suppressed leak is not ours to report: no "Suppressions used" table after the one-line error.
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_options() {
  return "print_suppressions=0";
}

int main(int argc, char** argv) {
  if (argc >= 3 && !std::strcmp(argv[1], "help")) {  // "lightplan help CMD" is "lightplan CMD --help"
    for (const auto& c : lp::cli::commands())
      if (!std::strcmp(argv[2], c.name)) {
        char help_flag[] = "--help";
        char* help_argv[] = {argv[0], argv[2], help_flag, nullptr};
        return c.run(3, help_argv, 2);
      }
    std::fprintf(stderr, "lightplan: error: help: unknown command '%s' (see 'lightplan --help')\n",
                 lp::printable(argv[2]).c_str());
    return 2;
  }
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_help();
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("lightplan %s (%s, %s)\n", lp::build::version, lp::build::git_commit, lp::build::build_type);
    return 0;
  }
  lp::h5::silence_errors();  // this thread's; the run file's writer thread silences its own
  // A file-size limit (ulimit -f) is an output error like a full disk: ignored, SIGXFSZ no longer
  // kills the process mid-write, the write fails with EFBIG and the writer reports it.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    for (const auto& c : lp::cli::commands()) {
      if (std::string(argv[1]) == c.name) return c.run(argc, argv, 2);
    }
    throw lp::InputError(std::string("unknown command '") + argv[1] + "' (see 'lightplan --help')");
  } catch (const lp::InputError& e) {
    std::fprintf(stderr, "lightplan: error: %s\n", lp::printable(e.what()).c_str());
    return 2;
  } catch (const lp::OutputError& e) {
    std::fprintf(stderr, "lightplan: error: %s\n", lp::printable(e.what()).c_str());
    return failed_exit();
  } catch (const std::bad_alloc&) {
    // Unwinding freed what the failed allocation's owners held, so this line can be written.
    std::fprintf(stderr, "lightplan: error: out of memory while %s (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)\n",
                 lp::Activity::failed().c_str());
    return failed_exit();
  } catch (const std::filesystem::filesystem_error& e) {
    // The library's own words ("filesystem error: cannot create directories: Permission denied
    // [out]") for a file operation nothing above caught: a path and the system's reason.
    std::fprintf(stderr, "lightplan: error: %s: %s\n", lp::printable(e.path1().string()).c_str(),
                 e.code().message().c_str());
    return failed_exit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lightplan: internal error: %s\n", lp::printable(e.what()).c_str());
    return failed_exit();
  }
}
