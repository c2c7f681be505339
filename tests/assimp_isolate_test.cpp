// The importer's process (framework/shape/assimp_helper.h, assimp_isolate.cpp): what it sends
// back is checked as untrusted input, and a helper that crashes, hangs, spins, runs out of memory
// or sends a mesh that is not one is one InputError naming the file. tests/fake_import_main.cpp
// is a helper whose import misbehaves as the file's name says; LIGHTPLAN_IMPORT_HELPER points
// the loader at it.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "framework/core/error.h"
#include "framework/shape/assimp_internal.h"
#include "framework/shape/assimp_protocol.h"
#include "tests/support/hostile.h"
#include "tests/support/sanitizers.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using namespace assimp_detail;

// An answer file written by hand.
class HandAnswer {
 public:
  HandAnswer() : fd_(::memfd_create("test-answer", MFD_CLOEXEC)) {}
  ~HandAnswer() { ::close(fd_); }
  int fd() const { return fd_; }
  template <class T>
  HandAnswer& put(const T& v) {
    EXPECT_EQ(::write(fd_, &v, sizeof v), static_cast<ssize_t>(sizeof v));
    return *this;
  }
  HandAnswer& head(char kind, std::uint32_t version = kImportVersion) {
    return put(kImportMagic).put(version).put(kind);
  }
  HandAnswer& counts(std::uint64_t nv, std::uint64_t nt, std::uint64_t nw) { return put(nv).put(nt).put(nw); }
  HandAnswer& text(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    EXPECT_EQ(::write(fd_, s.data(), s.size()), static_cast<ssize_t>(s.size()));
    return *this;
  }

 private:
  int fd_;
};

AssimpMesh triangle_mesh() {
  AssimpMesh a;
  a.mesh.positions = {{0, 0, 0}, {1.5, -2, 0.25}, {0, 1, 1e-300}};
  a.mesh.triangles = {{0, 1, 2}, {2, 1, 0}};
  a.warnings = {"leaf.fbx: materials ignored (2)"};
  return a;
}

std::string refused(const HandAnswer& f, const AssimpLimits& limits = {}) {
  const std::string m = test::message_of<InputError>([&] { read_answer(f.fd(), "leaf.fbx", limits); });
  EXPECT_EQ(m.rfind("leaf.fbx: ", 0), 0u) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  return m;
}

TEST(AssimpIsolate, AMeshAnswerReadsBackExactly) {
  HandAnswer f;
  const AssimpMesh a = triangle_mesh();
  write_mesh_answer(f.fd(), a);
  const AssimpMesh b = read_answer(f.fd(), "leaf.fbx", {});
  EXPECT_EQ(b.mesh.positions, a.mesh.positions);
  EXPECT_EQ(b.mesh.triangles, a.mesh.triangles);
  EXPECT_EQ(b.warnings, a.warnings);
}

TEST(AssimpIsolate, MalformedAnswersAreRefused) {
  const char* sent = "the importer's process sent ";
  {
    HandAnswer f;
    f.put(kImportMagic);
    EXPECT_NE(refused(f).find(std::string(sent) + "a short answer"), std::string::npos);
  }
  {
    HandAnswer f;
    f.put(std::uint64_t{42}).put(kImportVersion).put(kAnswerMesh);
    EXPECT_NE(refused(f).find("an answer of another program"), std::string::npos);
  }
  {
    HandAnswer f;
    f.head('Z').text("?");
    EXPECT_NE(refused(f).find("an answer of an unknown kind"), std::string::npos);
  }
  AssimpLimits small;
  small.max_triangles = 10;
  for (const auto& [nv, nt] : {std::pair<std::uint64_t, std::uint64_t>{3, 11}, {33, 1}, {3, 0}, {1ull << 62, 1}}) {
    HandAnswer f;
    f.head(kAnswerMesh).counts(nv, nt, 0);
    EXPECT_NE(refused(f, small).find("counts outside the limits"), std::string::npos) << nv << " " << nt;
  }
  {
    HandAnswer f;
    f.head(kAnswerMesh).counts(3, 1, 0).put(0.0);
    EXPECT_NE(refused(f).find("a short answer"), std::string::npos);
  }
  {
    HandAnswer f;
    f.head(kAnswerMesh).counts(3, 1, 17);
    EXPECT_NE(refused(f).find("counts outside the limits"), std::string::npos);
  }
  {
    HandAnswer f;
    write_mesh_answer(f.fd(), triangle_mesh());
    f.put('x');
    EXPECT_NE(refused(f).find("more than a mesh"), std::string::npos);
  }
  {
    HandAnswer f;
    ASSERT_EQ(::ftruncate(f.fd(), static_cast<off_t>(max_answer_bytes(small) + 1)), 0);
    EXPECT_NE(refused(f, small).find("more than a mesh within the limits"), std::string::npos);
  }
}

TEST(AssimpIsolate, AMeshThatIsNotOneIsRefused) {
  AssimpMesh a = triangle_mesh();
  a.mesh.triangles[1][0] = 3;
  HandAnswer bad_index;
  write_mesh_answer(bad_index.fd(), a);
  EXPECT_NE(refused(bad_index).find("a triangle index out of range"), std::string::npos);
  a = triangle_mesh();
  a.mesh.positions[2].z() = std::numeric_limits<double>::infinity();
  HandAnswer infinite;
  write_mesh_answer(infinite.fd(), a);
  EXPECT_NE(refused(infinite).find("a vertex that is not finite (2)"), std::string::npos);
}

TEST(AssimpIsolate, MessagesAreOneLineNamingTheFile) {
  HandAnswer own;
  write_message_answer(own.fd(), kAnswerInputError, "leaf.fbx: cannot be read as fbx: no");
  EXPECT_EQ(refused(own), "leaf.fbx: cannot be read as fbx: no");
  HandAnswer other;
  write_message_answer(other.fd(), kAnswerInputError, "first\nsecond\x1b[2J");
  EXPECT_EQ(refused(other), "leaf.fbx: first\\x0asecond\\x1b[2J");
  HandAnswer memory;
  write_message_answer(memory.fd(), kAnswerOutOfMemory, "");
  EXPECT_NE(refused(memory).find("leaf.fbx: reading it needs more than the memory budget of "), std::string::npos);
  HandAnswer failure;
  write_message_answer(failure.fd(), kAnswerFailure, "vector::_M_range_check");
  EXPECT_EQ(refused(failure), "leaf.fbx: the importer failed: vector::_M_range_check");
}

TEST(AssimpIsolate, AnAnswerOfAnotherVersionIsNotTheFilesFault) {
  HandAnswer f;
  f.head(kAnswerMesh, kImportVersion + 1);
  try {
    read_answer(f.fd(), "leaf.fbx", {});
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    ADD_FAILURE() << "an InputError: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lightplan-import is from another build"), std::string::npos) << e.what();
  }
}

// Points the loader at tests/fake_import_main.cpp while it lives.
class FakeHelper {
 public:
  FakeHelper() { ::setenv("LIGHTPLAN_IMPORT_HELPER", path().c_str(), 1); }
  ~FakeHelper() { ::unsetenv("LIGHTPLAN_IMPORT_HELPER"); }
  static std::string path() {
    return (fs::read_symlink("/proc/self/exe").parent_path() / "lightplan_fake_import").string();
  }
};

std::string fake_refusal(const std::string& name, unsigned seconds = 10) {
  SCOPED_TRACE(name);
  const FakeHelper fake;
  test::TempDir dir;
  AssimpLimits limits;
  limits.max_seconds = seconds;
  const std::string m = test::message_of<InputError>([&] { load_assimp_bytes("v 0 0 0\n", name, dir.path(), limits); });
  EXPECT_EQ(m.rfind(name + ": ", 0), 0u) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  return m;
}

TEST(AssimpIsolate, AHelperThatCrashesAbortsHangsOrSpinsIsOneLine) {
  // Under AddressSanitizer its handler reports the SIGSEGV and exits: no signal to name.
  const std::string crash = fake_refusal("crash.obj");
  if (!test::kUnderAddressSanitizer) {
    EXPECT_NE(crash.find("the importer crashed reading it (signal 11, SIGSEGV)"), std::string::npos);
  }
  EXPECT_NE(fake_refusal("abort.obj").find("the importer crashed reading it (signal 6, SIGABRT)"), std::string::npos);
  EXPECT_NE(fake_refusal("hang.obj", 1).find("took more than 1 s to read (the importer was stopped)"),
            std::string::npos);
  EXPECT_NE(fake_refusal("spin.obj", 1).find("took more than 1 s to read"), std::string::npos);
}

TEST(AssimpIsolate, AHelperOutOfMemoryIsOneLine) {
  if (test::kUnderAddressSanitizer)
    GTEST_SKIP() << "no data limit under AddressSanitizer (its shadow memory); the Release tree checks it";
  EXPECT_NE(fake_refusal("hog.obj").find("reading it needs more than the memory budget"), std::string::npos);
}

TEST(AssimpIsolate, AHelperThatSendsAMeshThatIsNotOneIsRefused) {
  EXPECT_NE(fake_refusal("badindex.obj").find("the importer's process sent a triangle index out of range"),
            std::string::npos);
  EXPECT_NE(fake_refusal("nan.obj").find("the importer's process sent a vertex that is not finite (1)"),
            std::string::npos);
}

// The spawn hands over the two memory files and nothing else, no blocked time-limit signal, and
// an ignored SIGHUP stays ignored (under nohup the helper must outlive a hangup as the program does).
TEST(AssimpIsolate, TheHelperInheritsNoDescriptorsAndNoBlockedSignals) {
  const int stray = ::open("/dev/null", O_RDONLY);  // no O_CLOEXEC: fork() would have passed it on
  ASSERT_GE(stray, 0);
  sigset_t alarm, old;
  sigemptyset(&alarm);
  sigaddset(&alarm, SIGALRM);
  pthread_sigmask(SIG_BLOCK, &alarm, &old);
  const auto old_hup = std::signal(SIGHUP, SIG_IGN);
  const FakeHelper fake;
  test::TempDir dir;
  const AssimpMesh a = load_assimp_bytes("v 0 0 0\n", "fds.obj", dir.path());
  std::signal(SIGHUP, old_hup);
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  ::close(stray);
  EXPECT_EQ(a.mesh.triangles.size(), 1u);
  EXPECT_EQ(a.warnings, std::vector<std::string>{"fds.obj: materials ignored (1)"});
}

TEST(AssimpIsolate, TheHelperIsFoundBesideTheProgramNeverOnPath) {
  const std::string found = import_helper_path();
  EXPECT_EQ(found,
            (fs::path(LIGHTPLAN_BINARY).parent_path() / "lightplan-import").string());  // the build tree: one folder up
  ::setenv("LIGHTPLAN_IMPORT_HELPER", "/nonexistent/lightplan-import", 1);
  const std::string m = test::message_of<InputError>([] { import_helper_path(); });
  ::unsetenv("LIGHTPLAN_IMPORT_HELPER");
  EXPECT_EQ(m, "LIGHTPLAN_IMPORT_HELPER: \"/nonexistent/lightplan-import\" is not an executable file");
  const auto by_hand = test::run_program(found, {});
  EXPECT_EQ(by_hand.exit_code, 2);
  EXPECT_NE(by_hand.err.find("it is not meant to be run by hand"), std::string::npos) << by_hand.err;
}

// Through the CLI: a crash inside assimp (a real file) and a helper out of memory are one line,
// exit 2, nothing written.
TEST(AssimpIsolate, CliCrashOrMemoryBlowUpIsOneLineExit2NothingWritten) {
  test::TempDir dir;
  const fs::path found = test::source_dir() / "tests/data/fuzz/assimp";
  test::write_text(dir / "abort.fbx", test::read_text(found / "00210.fbx").substr(1));
  test::write_text(dir / "hog.obj", "v 0 0 0\n");
  const std::string guide = (test::source_dir() / "experiments/assets/strokes.png").string();
  auto run = [&](const char* name, const std::vector<std::string>& env) {
    const auto before = test::snapshot(dir.path());
    const std::string shape = (dir / name).string();
    const auto r = test::run_cli_env({"optimize", "--guide", guide, "--shapes", shape, "--size", "32x24",
                                      "--max-iterations", "1", "-o", (dir / "run.h5").string()},
                                     env);
    EXPECT_TRUE(test::changes(before, test::snapshot(dir.path())).empty());
    return r;
  };
  test::expect_error(run("abort.fbx", {}), 2, "--shapes: /shapes/0: " + (dir / "abort.fbx").string() + ": ",
                     "the importer crashed reading it");
  if (test::kUnderAddressSanitizer) return;  // no data limit there
  test::expect_error(run("hog.obj", {"LIGHTPLAN_IMPORT_HELPER=" + FakeHelper::path(), "LIGHTPLAN_MEMORY_BUDGET=64M"}),
                     2, "--shapes: /shapes/0: " + (dir / "hog.obj").string() + ": ",
                     "reading it needs more than the memory budget of 64 MiB");
}

}  // namespace
}  // namespace lp
