// The run file's public layout (docs/run-file-format.md), written by a real optimization in process.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "framework/objective/mean_abs_difference.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"
#include "strategies/cell_heuristic/cell_heuristic.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using h5::Handle;

std::vector<hsize_t> dims_of(hid_t file, const char* name) {
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) return {};
  Handle space(H5Dget_space(ds), H5Sclose);
  std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return d;
}

template <class T>
std::vector<T> read_all(hid_t file, const char* name, hid_t mem_type) {
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(ds), H5Sclose);
  std::vector<T> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!v.empty()) H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  return v;
}

TEST(RunFile, EveryDocumentedDatasetAndAttributeIsThere) {
  test::TempDir dir;
  const auto path = dir / "run.h5";
  Image guide(96, 64, 1, 0.0f);
  for (int y = 16; y < 48; ++y)
    for (int x = 20; x < 70; ++x) guide.at(x, y) = 0.8f;
  const ShapeSet shapes = test::builtin_shapes();
  MeanAbsDifference objective(guide, shapes);
  CellHeuristic::Options o;
  o.candidates = 5;
  o.cell_size = 16;
  o.scale_min = 4;
  o.scale_max = 12;
  CellHeuristic strategy(o);
  Pattern p;
  p.width = 96;
  p.height = 64;
  p.shapes = {"builtin:triangle", "builtin:square", "builtin:circle"};
  RunMetadata meta;
  meta.run_id = "test";
  meta.strategy = strategy.name();
  meta.config_json = "{}";
  meta.seed = 3;
  meta.candidates = 5;
  meta.width = 96;
  meta.height = 64;
  meta.shapes = p.shapes;
  TrackOptions track;
  track.pattern_every = 1;
  RunSummary summary;
  {
    Hdf5Recorder rec(path, meta, track);
    Budget b;
    b.max_iterations = 40;
    summary = strategy.run(Problem{objective, guide, shapes, 3}, p, b, {&rec});
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  EXPECT_EQ(h5::get_string_attribute(file, "schema"), kRunSchema);
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "done");
  EXPECT_EQ(h5::get_string_attribute(file, "strategy"), "cell_heuristic");
  for (const char* a : {"schema_version", "run_id", "seed", "config", "git_commit", "git_dirty", "lightplan_version",
                        "library_versions", "host", "threads", "candidates", "guide_path", "guide_sha1", "start_time",
                        "end_time", "stop_reason", "iterations", "evaluations", "z_final"})
    EXPECT_GT(H5Aexists(file, a), 0) << a;
  EXPECT_NE(h5::get_string_attribute(file, "end_time"), "");

  EXPECT_EQ(dims_of(file, "/iterations/z_candidates"), (std::vector<hsize_t>{40, 5}));
  for (const char* d : {"/iterations/z_min", "/iterations/z_max", "/iterations/z_reference", "/iterations/accepted",
                        "/iterations/instances", "/iterations/evaluations", "/iterations/wall_s"})
    EXPECT_EQ(dims_of(file, d), (std::vector<hsize_t>{40})) << d;
  EXPECT_EQ(dims_of(file, "/pattern/final"), (std::vector<hsize_t>{p.instances.size()}));

  const auto zc = read_all<double>(file, "/iterations/z_candidates", H5T_NATIVE_DOUBLE);
  const auto zmin = read_all<double>(file, "/iterations/z_min", H5T_NATIVE_DOUBLE);
  const auto zref = read_all<double>(file, "/iterations/z_reference", H5T_NATIVE_DOUBLE);
  const auto evals = read_all<std::int64_t>(file, "/iterations/evaluations", H5T_NATIVE_INT64);
  for (int i = 0; i < 40; ++i) {
    double lo = zc[i * 5];
    for (int k = 1; k < 5; ++k) lo = std::min(lo, zc[i * 5 + k]);
    EXPECT_EQ(lo, zmin[i]);
    EXPECT_EQ(evals[i], 1 + 5 * (i + 1));
  }
  EXPECT_EQ(zref.back(), summary.z_final);

  Handle rows = h5::instance_row_type();
  const auto fin = read_all<h5::InstanceRow>(file, "/pattern/final", rows);
  ASSERT_EQ(fin.size(), p.instances.size());
  for (std::size_t i = 0; i < fin.size(); ++i) {
    EXPECT_EQ(fin[i].x, p.instances[i].x);
    EXPECT_EQ(fin[i].scale, p.instances[i].scale);
    EXPECT_EQ(fin[i].rotation[2], p.instances[i].rotation[2]);
    EXPECT_EQ(fin[i].shape, p.instances[i].shape);
  }
  // Reference snapshots: one per accepted iteration here (pattern_every = 1), rows indexed by first/count.
  const auto acc = read_all<std::uint8_t>(file, "/iterations/accepted", H5T_NATIVE_UINT8);
  std::size_t accepted = 0;
  for (auto a : acc) accepted += a;
  EXPECT_EQ(dims_of(file, "/references/iteration"), (std::vector<hsize_t>{accepted}));
  const auto first = read_all<std::int64_t>(file, "/references/first", H5T_NATIVE_INT64);
  const auto count = read_all<std::int64_t>(file, "/references/count", H5T_NATIVE_INT64);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(static_cast<hsize_t>(first.back() + count.back()), dims_of(file, "/references/instances")[0]);
}

TEST(RunFile, ReferenceSnapshotsCarrySmallCoverageImages) {
  test::TempDir dir;
  const auto path = dir / "run.h5";
  Image guide(120, 60, 1, 0.0f);
  for (int y = 10; y < 50; ++y)
    for (int x = 10; x < 110; ++x) guide.at(x, y) = 1.0f;
  const ShapeSet shapes = test::builtin_shapes();
  MeanAbsDifference objective(guide, shapes);
  CellHeuristic::Options o;
  o.candidates = 4;
  o.cell_size = 16;
  CellHeuristic strategy(o);
  Pattern p;
  p.width = 120;
  p.height = 60;
  p.shapes = {"builtin:triangle", "builtin:square", "builtin:circle"};
  RunMetadata meta;
  meta.candidates = 4;
  meta.width = 120;
  meta.height = 60;
  meta.shapes = p.shapes;
  TrackOptions track;
  track.pattern_every = 1;
  track.reference_images = 40;  // long side: 120x60 -> 40x20
  {
    Hdf5Recorder rec(path, meta, track, &shapes);
    Budget b;
    b.max_iterations = 20;
    strategy.run(Problem{objective, guide, shapes, 5}, p, b, {&rec});
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const auto snapshots = dims_of(file, "/references/iteration");
  ASSERT_EQ(snapshots.size(), 1u);
  ASSERT_GT(snapshots[0], 0u);
  EXPECT_EQ(dims_of(file, "/references/images"), (std::vector<hsize_t>{snapshots[0], 20, 40}));
  const auto px = read_all<std::uint8_t>(file, "/references/images", H5T_NATIVE_UINT8);
  std::size_t lit = 0;
  for (auto v : px) lit += v > 0 ? 1 : 0;
  EXPECT_GT(lit, 0u);         // the instances show
  EXPECT_LT(lit, px.size());  // on a black background
  {                           // without shapes (or with reference_images 0) there is no such dataset
    Hdf5Recorder rec(dir / "plain.h5", meta, track);
    Budget b;
    b.max_iterations = 2;
    Pattern q = p;
    q.instances.clear();
    strategy.run(Problem{objective, guide, shapes, 5}, q, b, {&rec});
  }
  Handle plain(H5Fopen((dir / "plain.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  EXPECT_LE(H5Lexists(plain, "/references/images", H5P_DEFAULT), 0);
}

// Feeds `iterations` synthetic rows of K candidates, wall_s = i x seconds_each, to a recorder with
// `track`; returns /iterations/candidate_iteration, after checking the other columns kept every row.
std::vector<std::int64_t> kept_candidate_rows(const TrackOptions& track, int K, int iterations,
                                              double seconds_each = 1.0, std::filesystem::path path = {}) {
  test::TempDir dir;
  if (path.empty()) path = dir / "run.h5";
  RunMetadata meta;
  meta.candidates = K;
  std::vector<double> z(static_cast<std::size_t>(K));
  {
    Hdf5Recorder rec(path, meta, track);
    Pattern p;
    rec.begin(RunInfo{}, p);
    for (int i = 0; i < iterations; ++i) {
      for (int k = 0; k < K; ++k) z[static_cast<std::size_t>(k)] = 0.5 - 1e-6 * i + 1e-7 * k;
      IterationRecord r;
      r.iteration = i;
      r.evaluations = 1 + static_cast<std::int64_t>(K) * (i + 1);
      r.z_min = z[0];
      r.z_max = z.back();
      r.z_reference = z[0];
      r.wall_s = i * seconds_each;
      r.z_candidates = z;
      rec.on_iteration(r, p);
    }
    rec.end(RunSummary{}, p);
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  EXPECT_EQ(dims_of(file, "/iterations/z_min"), (std::vector<hsize_t>{static_cast<hsize_t>(iterations)}));
  const auto kept = read_all<std::int64_t>(file, "/iterations/candidate_iteration", H5T_NATIVE_INT64);
  const auto zc = read_all<double>(file, "/iterations/z_candidates", H5T_NATIVE_DOUBLE);
  EXPECT_EQ(zc.size(), kept.size() * static_cast<std::size_t>(K));
  for (std::size_t j = 0; j < kept.size() && j * K < zc.size(); ++j)  // row j holds kept[j]'s candidates
    EXPECT_EQ(zc[j * K + 1], 0.5 - 1e-6 * static_cast<double>(kept[j]) + 1e-7) << j;
  return kept;
}

TEST(RunFile, CandidatesEveryKeepsEveryNthIterationsRowAndNamesIt) {
  TrackOptions t;
  t.candidates_every = 3;
  t.candidates_mb_per_min = 0;
  const auto kept = kept_candidate_rows(t, 4, 1000);
  ASSERT_EQ(kept.size(), 334u);  // 0, 3, ..., 999
  for (std::size_t j = 0; j < kept.size(); ++j) EXPECT_EQ(kept[j], static_cast<std::int64_t>(3 * j));
}

TEST(RunFile, TheCandidateTableGrowsNoFasterThanItsCap) {
  // Rows of 1000 candidates (8,000 bytes), one iteration per second, a cap of 0.06 MB/min
  // (1,000 bytes/s) plus 1 MB of slack: every row while 8,000 (i + 1) <= 1e6 + 1,000 i, i <= 141;
  // then row c + 1 waits for 8,000 (c + 1) <= 1e6 + 1,000 i (row 143 at i = 144); by iteration 999
  // the allowance is 1,999,000 bytes, 249 rows (checked by hand).
  TrackOptions t;
  t.candidates_mb_per_min = 0.06;
  const auto kept = kept_candidate_rows(t, 1000, 1000);
  ASSERT_EQ(kept.size(), 249u);
  for (std::int64_t j = 0; j < 142; ++j) EXPECT_EQ(kept[static_cast<std::size_t>(j)], j);
  EXPECT_EQ(kept[142], 144);
}

TEST(RunFile, TheWholeFileGrowsNoFasterThanItsCapByDroppingCandidateRowsOnly) {
  // Rows of 125 candidates (1,008 bytes with candidate_iteration) at 1,000 iterations/s for 20 s:
  // 20 MB of them against a file cap of 6 MB/min plus 1 MB, 3 MB in all. The cap counts the file
  // as written (compressed) plus what is queued, so which rows go depends on the writer's pace;
  // what must hold is the size, every iteration's row, and candidate rows kept while room lasts.
  TrackOptions t;
  t.candidates_mb_per_min = 0;
  t.mb_per_min = 6;
  test::TempDir dir;
  const auto kept = kept_candidate_rows(t, 125, 20000, 1e-3, dir / "run.h5");
  EXPECT_LE(static_cast<double>(std::filesystem::file_size(dir / "run.h5")), 1e6 + 6e6 * 20.0 / 60.0);
  EXPECT_GT(kept.size(), 400u);   // the slack and the rate's room were used
  EXPECT_LT(kept.size(), 2980u);  // and not exceeded: 2,976 rows fill 3 MB uncompressed
  for (std::size_t j = 0; j < 400; ++j) EXPECT_EQ(kept[j], static_cast<std::int64_t>(j));  // the first second's
}

TEST(RunFile, ByDefaultEveryIterationsCandidatesAreKeptAtThePapersRates) {
  EXPECT_EQ(kept_candidate_rows(TrackOptions{}, 12, 2000).size(), 2000u);
}

TEST(RunFile, ARecorderThatNeverSawTheEndMarksTheRunFailed) {
  test::TempDir dir;
  const auto path = dir / "run.h5";
  RunMetadata meta;
  meta.candidates = 3;
  { Hdf5Recorder rec(path, meta, TrackOptions{}); }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "failed");
  EXPECT_EQ(dims_of(file, "/iterations/z_candidates"), (std::vector<hsize_t>{0, 3}));
}

}  // namespace
}  // namespace lp
