// A stand-in for lightplan-import (tests/assimp_isolate_test.cpp): the same main, limits and
// answers (assimp_helper_main), with an import that misbehaves as the file's stem says: crash,
// abort, hang (waits), spin (computes), hog (allocates without end), badindex and nan (a mesh
// that is not one), fds (refuses if it was handed any descriptor but 0-4, or started with
// SIGALRM blocked or SIGHUP not ignored); any other name gives one triangle and one warning.
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <vector>

#include "framework/core/error.h"
#include "framework/shape/assimp_helper.h"

namespace {

lp::AssimpMesh one_triangle(const std::string& name) {
  lp::AssimpMesh a;
  a.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.mesh.triangles = {{0, 1, 2}};
  a.warnings = {name + ": materials ignored (1)"};
  return a;
}

// Descriptors above the answer's, and SIGALRM blocked: what the spawn must not hand over.
std::string inherited_problem() {
  std::string found;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    const int fd = std::atoi(e.path().filename().c_str());
    if (fd > 4 && std::filesystem::read_symlink(e.path()).string().rfind("/proc/", 0) != 0)
      found.append(" ").append(std::to_string(fd));
  }
  sigset_t mask;
  sigprocmask(SIG_BLOCK, nullptr, &mask);
  if (sigismember(&mask, SIGALRM)) found += " SIGALRM blocked";
  struct sigaction hup {};
  sigaction(SIGHUP, nullptr, &hup);
  if (hup.sa_handler != SIG_IGN) found += " SIGHUP not ignored";  // the test ignores it, as nohup does
  return found;
}

lp::AssimpMesh misbehave(std::string_view, const std::string& name, const std::filesystem::path&,
                         const lp::AssimpLimits&) {
  const std::string stem = std::filesystem::path(name).stem().string();
  if (stem == "crash") std::raise(SIGSEGV);
  if (stem == "abort") std::abort();
  if (stem == "hang")
    for (;;) ::pause();
  if (stem == "spin")
    for (;;) __asm__ volatile("");  // a loop the compiler must keep
  if (stem == "hog") {
    std::vector<char*> held;  // untouched: the data limit counts what is mapped, not what is used
    for (;;) held.push_back(new char[64u << 20]);
  }
  lp::AssimpMesh a = one_triangle(name);
  if (stem == "badindex") a.mesh.triangles[0][2] = 3;
  if (stem == "nan") a.mesh.positions[1].y() = std::numeric_limits<double>::quiet_NaN();
  if (stem == "fds")
    if (const std::string p = inherited_problem(); !p.empty()) lp::fail_input(name, "inherited:" + p);
  return a;
}

}  // namespace

int main(int argc, char** argv) { return lp::assimp_detail::assimp_helper_main(argc, argv, misbehave); }
