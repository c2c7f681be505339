// lightplan-import's side of the import (assimp_helper.h): read the request from its memory
// file, limit this process, import, write the answer, end without running destructors (the
// import may have corrupted the heap; the answer is all that counts).
#include "framework/shape/assimp_helper.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>

#include "framework/core/error.h"
#include "framework/shape/assimp_protocol.h"

#if defined(__SANITIZE_ADDRESS__)
#define LP_HELPER_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LP_HELPER_SANITIZED 1
#endif
#endif

namespace lp::assimp_detail {

namespace {

#ifndef LP_HELPER_SANITIZED
// This process's data segment now (VmData): its data limit adds the budget to it.
std::uint64_t helper_data_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmData:", 0) == 0) return std::stoull(line.substr(7)) * 1024;
  return 0;
}
#endif

void limit_helper(const ImportRequest& r) {
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  // An answer over what a mesh within the limits can take fails its write (SIGXFSZ ignored)
  // instead of filling memory: the parent finds no answer.
  const rlim_t answer = max_answer_bytes(r.limits);
  const rlimit fsize{answer, answer};
  ::setrlimit(RLIMIT_FSIZE, &fsize);
#ifndef LP_HELPER_SANITIZED
  // (A sanitizer's shadow memory is terabytes of address space: there the parent asks the
  // sanitizer for an RSS limit instead, assimp_isolate.cpp.)
  const rlim_t data = helper_data_bytes() + r.memory_budget;
  const rlimit mem{data, data};
  ::setrlimit(RLIMIT_DATA, &mem);
#endif
  if (r.limits.max_seconds > 0) {
    // CPU time (SIGXCPU) for a loop, wall time (SIGALRM) for anything that waits.
    const rlimit cpu{r.limits.max_seconds, r.limits.max_seconds + 1u};
    ::setrlimit(RLIMIT_CPU, &cpu);
    ::alarm(r.limits.max_seconds);
  }
}

// An answer written in part (a write refused at the size limit) is replaced, never appended to.
void restart_answer() {
  if (::ftruncate(kAnswerFd, 0) != 0 || ::lseek(kAnswerFd, 0, SEEK_SET) != 0) ::_exit(4);
}

void import_and_answer(const ShapeImport& import, const ImportRequest& r, std::string_view bytes) {
  try {
    const AssimpMesh mesh = import(bytes, r.name, r.base_dir, r.limits);
    write_mesh_answer(kAnswerFd, mesh);
    ::_exit(0);  // the mesh's and the scene's memory go with the process
  } catch (const InputError& e) {
    restart_answer();
    write_message_answer(kAnswerFd, kAnswerInputError, e.what());
  } catch (const std::bad_alloc&) {
    restart_answer();
    write_message_answer(kAnswerFd, kAnswerOutOfMemory, "");
  } catch (const std::exception& e) {
    restart_answer();
    write_message_answer(kAnswerFd, kAnswerFailure, e.what());
  }
}

}  // namespace

int assimp_helper_main(int argc, char** argv, const ShapeImport& import) {
  if (argc != 2 || std::strcmp(argv[1], kHelperArgument) != 0) {
    std::fprintf(
        stderr,
        "lightplan-import: reads FBX, OBJ, COLLADA, PLY, STL and 3DS shapes for lightplan, one file per process "
        "(docs/shapes.md); lightplan starts it, it is not meant to be run by hand\n");
    return 2;
  }
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // nobody would read the answer
  ::signal(SIGXFSZ, SIG_IGN);
  struct stat st {};
  if (::fstat(kRequestFd, &st) != 0 || st.st_size <= 0) return 3;
  const auto size = static_cast<std::size_t>(st.st_size);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, kRequestFd, 0);
  if (map == MAP_FAILED) return 3;
  try {
    ImportRequest r;
    std::string_view bytes;
    if (!parse_request(std::string_view(static_cast<const char*>(map), size), r, bytes)) {
      write_message_answer(
          kAnswerFd, kAnswerBadRequest,
          "a request of another version or malformed; this helper speaks version " + std::to_string(kImportVersion));
      ::_exit(3);
    }
    if (::getppid() != r.parent) ::_exit(3);  // the parent ended before PR_SET_PDEATHSIG was set
    limit_helper(r);
    import_and_answer(import, r, bytes);
  } catch (...) {  // an answer that could not be written: the parent finds none
    ::_exit(4);
  }
  ::_exit(0);
}

}  // namespace lp::assimp_detail
