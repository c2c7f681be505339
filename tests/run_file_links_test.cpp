// Issue #29, item 1: a run file whose /pattern/final was an HDF5 external link to a file outside
// the workspace answered the studio's /api/runs/pattern.png, /curve and /detail with that file's
// data. No reader follows an external link, a soft link through one, or a virtual dataset (or
// external raw storage) mapping other files: each is refused on one line, or with a 400.
#include <gtest/gtest.h>

#include <hdf5.h>

#include "app/studio/studio.h"
#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/core/error.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using h5::Handle;
using studio::ApiRequest;
using studio::ApiResponse;

fs::path make_run(const fs::path& dir) {
  Image guide(64, 64, 1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) guide.row(y)[x] = (x / 16 + y / 16) % 2 ? 0.9f : 0.1f;
  write_image(dir / "guide.png", guide);
  const fs::path run = dir / "run.h5";
  const test::CliResult r =
      test::run_cli({"optimize", "--guide", (dir / "guide.png").string(), "--shapes", "builtin:circle", "--threads",
                     "1", "--quiet", "--max-iterations", "200", "-o", run.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return run;
}

// A copy of `run` at `path` in which `edit` replaced something with a way out to `outside`.
template <class Edit>
void make_linked(const fs::path& run, const fs::path& path, Edit edit) {
  fs::copy_file(run, path, fs::copy_options::overwrite_existing);
  h5::silence_errors();
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  edit(file.get());
}

struct Linked {
  std::string name;
  std::string why;  // what the refusal says
};

std::vector<Linked> make_all(const fs::path& run, const fs::path& ws, const fs::path& outside) {
  make_linked(run, ws / "external.h5", [&](hid_t f) {
    H5Ldelete(f, "/pattern/final", H5P_DEFAULT);
    ASSERT_GE(H5Lcreate_external(outside.c_str(), "/pattern/final", f, "/pattern/final", H5P_DEFAULT, H5P_DEFAULT), 0);
  });
  make_linked(run, ws / "soft.h5", [&](hid_t f) {
    ASSERT_GE(H5Lcreate_external(outside.c_str(), "/", f, "/elsewhere", H5P_DEFAULT, H5P_DEFAULT), 0);
    H5Ldelete(f, "/pattern/final", H5P_DEFAULT);
    ASSERT_GE(H5Lcreate_soft("/elsewhere/pattern/final", f, "/pattern/final", H5P_DEFAULT, H5P_DEFAULT), 0);
  });
  make_linked(run, ws / "virtual.h5", [&](hid_t f) {
    const char* name = "/iterations/wall_s";
    Handle d(H5Dopen2(f, name, H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(d), H5Sclose);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    d.reset();
    H5Ldelete(f, name, H5P_DEFAULT);
    Handle fixed(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    ASSERT_GE(H5Pset_virtual(dcpl, fixed, outside.c_str(), name, fixed), 0);
    Handle v(H5Dcreate2(f, name, H5T_NATIVE_DOUBLE, fixed, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
    ASSERT_GE(v.get(), 0);
  });
  return {{"external.h5", "/pattern/final is an external link to " + outside.string() + ":/pattern/final"},
          {"soft.h5", "/elsewhere is an external link"},
          {"virtual.h5", "/iterations/wall_s is a virtual dataset"}};
}

TEST(RunFileLinks, NoCommandFollowsALinkOutOfTheRunFile) {
  test::TempDir dir;
  const fs::path run = make_run(dir.path());
  const fs::path outside = dir / "outside.h5";
  fs::copy_file(run, outside);
  for (const Linked& l : make_all(run, dir.path(), outside)) {
    const fs::path p = dir / l.name;
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"replay", p.string(), "-o", (dir / "r.gif").string()},
          std::vector<std::string>{"animate", p.string(), "--frames", "2", "-o", (dir / "frames").string()},
          std::vector<std::string>{"export", p.string(), "-o", (dir / "scene.glb").string()}}) {
      SCOPED_TRACE(args[0] + " " + l.name);
      test::expect_error(test::run_cli(args), 2, p.string() + ": ", l.why);
    }
  }
}

TEST(RunFileLinks, TheStudioRefusesTheRunNamingTheLink) {
  test::TempDir dir;
  const fs::path run = make_run(dir.path());
  const fs::path ws = dir / "ws", outside = dir / "outside.h5";
  fs::create_directories(ws);
  fs::copy_file(run, outside);
  studio::StudioOptions o;
  o.workspace = ws;
  studio::Studio s(o);
  for (const Linked& l : make_all(run, ws, outside)) {
    for (const std::string path : {"/api/runs/pattern.png", "/api/runs/curve", "/api/runs/detail"}) {
      SCOPED_TRACE(path + " " + l.name);
      const ApiResponse r = s.handle(ApiRequest{"GET", path, {{"path", l.name}}, ""});
      // detail answers every file, a run or not, with its status ("unreadable" and the reason).
      EXPECT_EQ(r.status, path == "/api/runs/detail" ? 200 : 400) << r.body;
      if (path == "/api/runs/detail") {
        EXPECT_NE(r.body.find("\"unreadable\""), std::string::npos) << r.body;
      }
      EXPECT_NE(r.body.find(l.why), std::string::npos) << r.body;
    }
  }
}

// A sweep index links its runs by design, relatively, below its folder: those links pass, and a
// link that leaves the folder (absolute, or through "..") is refused like a run file's.
TEST(RunFileLinks, AnIndexMayLinkOnlyBelowItsFolder) {
  test::TempDir dir;
  for (const auto& [target, allowed] : std::vector<std::pair<std::string, bool>>{
           {"runs/run-0.h5", true}, {"run-1.h5", true}, {"../outside.h5", false}, {"/tmp/outside.h5", false}}) {
    SCOPED_TRACE(target);
    const fs::path index = dir / "index.h5";
    {
      Handle f(H5Fcreate(index.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
      ASSERT_GE(H5Lcreate_external(target.c_str(), "/", f, "/linked", H5P_DEFAULT, H5P_DEFAULT), 0);
    }
    if (allowed) {
      EXPECT_NO_THROW(h5::open_reader(index, "", h5::ExternalLinks::BelowItsFolder));
    } else {
      try {
        h5::open_reader(index, "", h5::ExternalLinks::BelowItsFolder);
        ADD_FAILURE() << "accepted";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/linked is an external link to " + target), std::string::npos)
            << e.what();
      }
    }
    EXPECT_THROW(h5::open_reader(index), InputError);  // a run file holds none at all
  }
}

}  // namespace
}  // namespace lp
