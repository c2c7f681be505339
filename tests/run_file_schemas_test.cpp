// Issue 26 item 5: every C++ reader of run files (the studio's curve and detail, replay, the
// sweep's summary) reads schema 4 (integer z sums, compressed, committed rows) and the files
// earlier lightplan versions wrote (tests/data/runs: schema 2 flat, schema 3 layered) alike.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>

#include "app/studio/studio.h"
#include "app/sweep/run_file.h"
#include "framework/core/json_document.h"
#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using studio::ApiRequest;

double z_final_of(const fs::path& run, const std::string& group) {
  h5::Handle file = h5::open_reader(run);
  h5::Handle g(H5Oopen(file, group.empty() ? "/" : group.c_str(), H5P_DEFAULT), H5Oclose);
  return h5::number_attribute<double>(g, "z_final", H5T_NATIVE_DOUBLE, NAN);
}

struct Runs {
  test::TempDir dir;
  fs::path ws = dir / "ws";
  Runs() {
    fs::create_directories(ws / "runs");
    for (const char* name : {"flat_schema2.h5", "layered_schema3.h5"})
      fs::copy_file(test::source_dir() / "tests/data/runs" / name, ws / "runs" / name);
    Image guide(48, 36, 1);
    for (int y = 0; y < 36; ++y)
      for (int x = 0; x < 48; ++x) guide.row(y)[x] = static_cast<float>(x) / 47.0f;
    write_image(dir / "guide.png", guide);
    const auto r =
        test::run_cli({"optimize", "--guide", (dir / "guide.png").string(), "--threads", "1", "--quiet",
                       "--max-iterations", "150", "--set", "track.preview=false", "-o", (ws / "runs/new.h5").string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
};

TEST(RunFileSchemas, TheStudioShowsEverySchemasCurveEndingAtItsFinalZ) {
  Runs runs;
  studio::StudioOptions o;
  o.workspace = runs.ws;
  studio::Studio s(o);
  struct Case {
    const char* file;
    int layer;
    const char* group;
    std::size_t rows;
  };
  for (const Case& c : {Case{"new.h5", 0, "", 150}, Case{"flat_schema2.h5", 0, "", 200},
                        Case{"layered_schema3.h5", 1, "/layers/1", 80}}) {
    SCOPED_TRACE(c.file);
    const auto r = s.handle(ApiRequest{
        "GET", "/api/runs/curve", {{"path", std::string("runs/") + c.file}, {"layer", std::to_string(c.layer)}}, ""});
    ASSERT_EQ(r.status, 200) << r.body;
    const Json curve = Json::parse(r.body);
    EXPECT_EQ(curve["rows"].get<std::size_t>(), c.rows);
    EXPECT_EQ(curve["z_reference"].back().get<double>(), z_final_of(runs.ws / "runs" / c.file, c.group));
    EXPECT_LE(curve["z_min"].back().get<double>(), curve["z_max"].back().get<double>());
    const auto d = s.handle(ApiRequest{"GET", "/api/runs/detail", {{"path", std::string("runs/") + c.file}}, ""});
    EXPECT_EQ(d.status, 200) << d.body;
  }
}

TEST(RunFileSchemas, ReplayAndTheSweepReadEverySchema) {
  Runs runs;
  for (const char* name : {"new.h5", "flat_schema2.h5", "layered_schema3.h5"}) {
    SCOPED_TRACE(name);
    const fs::path run = runs.ws / "runs" / name;
    const auto r = test::run_cli({"replay", run.string(), "-o", (runs.dir / (std::string(name) + ".gif")).string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(fs::file_size(runs.dir / (std::string(name) + ".gif")), 100u);
  }
  for (const char* name : {"new.h5", "flat_schema2.h5"}) {
    SCOPED_TRACE(name);
    const fs::path run = runs.ws / "runs" / name;
    const RunFileInfo info = read_run_file(run, 0.5);
    EXPECT_EQ(info.status, "done");
    EXPECT_EQ(info.z_final, z_final_of(run, ""));
    EXPECT_GT(info.evaluations_to_target, 0);  // z_reference read from its sums or its doubles
  }
}

}  // namespace
}  // namespace lp
