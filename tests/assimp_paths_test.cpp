// What an assimp shape may read besides itself: its .mtl and other files named in it, from its
// own folder and below only, regular files only; textures never. And the CLI's promise on every
// bad shape: one line naming the file and the reason, exit 2, nothing written.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "framework/core/error.h"
#include "framework/shape/assimp_loader.h"
#include "tests/support/hostile.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// A shape folder `in/` beside a folder `outside/` holding an .mtl and a FIFO the shape must
// never open (opening a FIFO without a writer would hang the test).
struct Folders {
  TempDir dir;
  fs::path in = dir / "in", outside = dir / "outside";
  Folders() {
    fs::create_directories(in / "sub");
    fs::create_directories(outside);
    test::write_text(outside / "evil.mtl", "newmtl m\nKd 1 0 0\n");
    ::mkfifo((outside / "fifo.png").c_str(), 0600);
    ::mkfifo((in / "fifo.mtl").c_str(), 0600);
    fs::create_symlink(outside / "evil.mtl", in / "link.mtl");
    test::write_text(in / "sub" / "good.mtl", "newmtl m\nKd 0 1 0\n");
  }
  fs::path obj(const std::string& name, const std::string& head) const {
    test::write_text(in / name, head + kTriangle);
    return in / name;
  }
};

std::string refusal(const fs::path& p) {
  return test::message_of<InputError>([&] { load_assimp(p); });
}

TEST(AssimpPaths, MtlOutsideTheFolderRefused) {
  Folders f;
  const struct {
    const char* name;
    std::string mtllib;
    const char* why;
  } cases[] = {
      {"dotdot.obj", "../outside/evil.mtl", "a \"..\" segment"},
      {"backslash.obj", "..\\outside\\evil.mtl", "a \"..\" segment"},
      {"absolute.obj", (f.outside / "evil.mtl").string(), "an absolute path"},
      {"drive.obj", "C:\\evil.mtl", "an absolute path"},
      {"link.obj", "link.mtl", "resolves outside the shape's folder"},
      {"fifo.obj", "fifo.mtl", "is not a regular file"},
      {"folder.obj", "sub", "is not a regular file"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path p = f.obj(c.name, "mtllib " + c.mtllib + "\n");
    const std::string m = refusal(p);
    EXPECT_EQ(m.rfind(p.string() + ": refers to ", 0), 0u) << m;
    EXPECT_NE(m.find(c.why), std::string::npos) << m;
  }
}

TEST(AssimpPaths, MtlInTheFolderOrBelowRead) {
  Folders f;
  const AssimpMesh a = load_assimp(f.obj("good.obj", "mtllib sub/good.mtl\nusemtl m\n"));
  EXPECT_EQ(a.mesh.triangles.size(), 1u);
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings[0].find("materials ignored (1)"), std::string::npos) << a.warnings[0];
  // A missing .mtl is the exporter's business: the geometry loads.
  EXPECT_EQ(load_assimp(f.obj("missing.obj", "mtllib nowhere.mtl\n")).mesh.triangles.size(), 1u);
}

// Textures are never opened (the FIFO would block); one leaving the folder is named in the warning.
TEST(AssimpPaths, TextureOutsideTheFolderNeverOpened) {
  Folders f;
  test::write_text(f.in / "tex.mtl", "newmtl m\nmap_Kd ../outside/fifo.png\n");
  const AssimpMesh a = load_assimp(f.obj("tex.obj", "mtllib tex.mtl\nusemtl m\n"));
  EXPECT_EQ(a.mesh.triangles.size(), 1u);
  bool named = false;
  for (const auto& w : a.warnings)
    named |= w.find("textures ignored (1; texture \"../outside/fifo.png\": a \"..\" segment") != std::string::npos;
  EXPECT_TRUE(named);
}

// Through the CLI: the error line, exit 2, and no output at all (not even the output folder's files).
TEST(AssimpPaths, CliRefusesWithOneLineAndWritesNothing) {
  Folders f;
  const fs::path out = f.dir / "out";
  fs::create_directories(out);
  test::write_text(f.in / "empty.fbx", "");
  test::write_text(f.in / "note.fbx", "not an FBX\n");
  test::write_text(f.in / "huge.ply", "ply\nformat ascii 1.0\nelement face 2000000000\nend_header\n");
  f.obj("dotdot.obj", "mtllib ../outside/evil.mtl\n");
  f.obj("nan.obj", "v nan 0 0\n");
  const std::string guide = (test::source_dir() / "experiments/assets/strokes.png").string();
  for (const char* name : {"empty.fbx", "note.fbx", "huge.ply", "dotdot.obj", "nan.obj"}) {
    SCOPED_TRACE(name);
    const std::string shape = (f.in / name).string();
    const auto before = test::snapshot(f.dir.path());
    const auto r = test::run_cli({"optimize", "--guide", guide, "--shapes", shape, "--size", "32x24",
                                  "--max-iterations", "1", "-o", (out / "run.h5").string()});
    test::expect_error(r, 2, "--shapes: /shapes/0: " + shape + ": ", "");
    EXPECT_EQ(r.out, "");  // assimp's own logger stays silent
    EXPECT_TRUE(test::changes(before, test::snapshot(f.dir.path())).empty());
  }
}

TEST(AssimpPaths, CliLoadsWithOneWarningPerKind) {
  TempDir dir;
  const std::string shape = (test::source_dir() / "tests/data/shapes/assimp/Collada/box_nested_animation.dae").string();
  const auto r =
      test::run_cli({"optimize", "--guide", (test::source_dir() / "experiments/assets/strokes.png").string(),
                     "--shapes", shape, "--size", "32x24", "--max-iterations", "1", "-o", (dir / "run.h5").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* kind :
       {"materials ignored", "skins (meshes with bones) ignored", "animations and morph targets ignored"})
    EXPECT_NE(r.err.find("lightplan: warning: " + shape + ": " + kind), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir / "run.h5"));
}

}  // namespace
}  // namespace lp
