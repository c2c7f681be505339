// Issue 26 item 5: the run file's z columns are the objective's integer sums (schema 4), from
// which every reader recovers the optimizer's z bit for bit; the old schemas still read.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"
#include "strategies/local_search/local_search.h"
#include "tests/support/lively_motion.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using h5::Handle;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every record the optimizer reports, its z values copied (the spans point into the loop).
struct KeepRecords final : Observer {
  struct Row {
    double z_min, z_max, z_reference;
    std::vector<double> z;
  };
  std::vector<Row> rows;
  Action on_iteration(const IterationRecord& r, const Pattern&) override {
    rows.push_back({r.z_min, r.z_max, r.z_reference, {r.z_candidates.begin(), r.z_candidates.end()}});
    return Action::Continue;
  }
};

Image ramp_with_a_bar(int w, int h) {
  Image g(w, h, 1, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.at(x, y) = (y > h / 3 && y < h / 2) ? 1.0f : static_cast<float>(x) / (w - 1);
  return g;
}

template <class T>
std::vector<T> read_all(hid_t file, const char* name, hid_t mem_type) {
  return h5::read_vector<T>(file, name, mem_type);
}

// A 300-iteration local search recorded under `objective`; every stored z against the record the
// optimizer reported and every reference snapshot against a fresh evaluation, bit for bit.
void expect_exact_run_file(const Objective& objective, const Image& guide) {
  test::TempDir dir;
  const auto path = dir / "run.h5";
  const ShapeSet shapes = test::builtin_shapes();
  LocalSearch::Options o;
  o.candidates = 6;
  LocalSearch strategy(o);
  Pattern p;
  p.width = guide.width;
  p.height = guide.height;
  p.shapes = {"builtin:triangle", "builtin:square", "builtin:circle"};
  RunMetadata meta;
  meta.candidates = 6;
  meta.width = guide.width;
  meta.height = guide.height;
  meta.z_divisor = objective.z_divisor();
  ASSERT_GT(meta.z_divisor, 0.0);
  TrackOptions track;
  track.pattern_every = 1;
  KeepRecords kept;
  RunSummary summary;
  {
    Hdf5Recorder rec(path, meta, track);
    Budget b;
    b.max_iterations = 300;
    summary = strategy.run(Problem{objective, guide, shapes, 11}, p, b, {&rec, &kept});
  }
  ASSERT_EQ(kept.rows.size(), 300u);
  Handle file = h5::open_reader(path);
  EXPECT_EQ(h5::number_attribute<double>(file, "z_divisor", H5T_NATIVE_DOUBLE, 0.0), meta.z_divisor);
  EXPECT_EQ(h5::number_attribute<std::int64_t>(file, "schema_version", H5T_NATIVE_INT64, 0), 4);
  EXPECT_EQ(H5Lexists(file, "/iterations/z_min", H5P_DEFAULT), 0);  // the sums replace the doubles
  const auto zmin = h5::read_iteration_column(file, "", "z_min");
  const auto zmax = h5::read_iteration_column(file, "", "z_max");
  const auto zref = h5::read_iteration_column(file, "", "z_reference");
  ASSERT_EQ(zref.size(), 300u);
  ASSERT_EQ(h5::committed_iterations(file, ""), 300);
  std::vector<std::int64_t> sums(300 * 6);
  {
    Handle d(H5Dopen2(file, "/iterations/z_candidates_sum", H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(d), H5Sclose);
    ASSERT_EQ(H5Sget_simple_extent_npoints(space), 300 * 6);
    ASSERT_GE(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, sums.data()), 0);
  }
  ASSERT_EQ(sums.size(), 300u * 6u);
  for (std::size_t i = 0; i < 300; ++i) {
    EXPECT_TRUE(same_bits(zmin[i], kept.rows[i].z_min)) << i;
    EXPECT_TRUE(same_bits(zmax[i], kept.rows[i].z_max)) << i;
    EXPECT_TRUE(same_bits(zref[i], kept.rows[i].z_reference)) << i;
    for (std::size_t k = 0; k < kept.rows[i].z.size(); ++k)
      EXPECT_TRUE(same_bits(static_cast<double>(sums[i * 6 + k]) / meta.z_divisor, kept.rows[i].z[k])) << i << " " << k;
  }
  EXPECT_TRUE(same_bits(zref.back(), summary.z_final));
  // Each snapshot, evaluated afresh, is its row's z_reference.
  const auto iteration = read_all<std::int64_t>(file, "/references/iteration", H5T_NATIVE_INT64);
  const auto first = read_all<std::int64_t>(file, "/references/first", H5T_NATIVE_INT64);
  const auto count = read_all<std::int64_t>(file, "/references/count", H5T_NATIVE_INT64);
  Handle row_type = h5::instance_row_type();
  const auto rows = read_all<h5::InstanceRow>(file, "/references/instances", row_type);
  // Enough snapshots to check: the size cap prices each by its instances, so density's guide start
  // (about 280 on this guide, relaxed and sized) keeps 10 of its 120 accepted iterations.
  ASSERT_GE(iteration.size(), 8u);
  for (std::size_t s = 0; s < iteration.size(); ++s) {
    Pattern snap = p;
    snap.instances.clear();
    for (std::int64_t r = first[s]; r < first[s] + count[s]; ++r) {
      const h5::InstanceRow& row = rows[static_cast<std::size_t>(r)];
      Instance in;
      in.x = row.x, in.y = row.y, in.scale = row.scale, in.shape = row.shape;
      for (int k = 0; k < 3; ++k) in.rotation[k] = row.rotation[k];
      snap.instances.push_back(in);
    }
    EXPECT_TRUE(same_bits(objective.evaluate(snap), zref[static_cast<std::size_t>(iteration[s])])) << "snapshot " << s;
  }
}

TEST(RunFileExact, MeanAbsZColumnsAreItsIntegerSumsAndReadBackBitForBit) {
  const Image guide = ramp_with_a_bar(64, 48);
  expect_exact_run_file(MeanAbsDifference(guide, test::builtin_shapes()), guide);
}

TEST(RunFileExact, DensityZColumnsAreItsIntegerSumsAndReadBackBitForBit) {
  const Image guide = ramp_with_a_bar(64, 48);
  expect_exact_run_file(DensityObjective(guide, test::builtin_shapes(), 2.0), guide);
}

InMotionObjective run_file_in_motion(std::unique_ptr<Objective> base, const Image& guide, double rest_weight = 0.0) {
  const AnimationOptions o = test::lively_motion(5);
  return InMotionObjective(std::move(base), guide_groups(guide, o), o, 24,
                           in_motion_times(4, 24, InMotionObjective::Sampling::Even, o.seed), rest_weight);
}

// in_motion's z is the T frames' integer sums over T x the base's divisor, so its columns are
// stored as those integers too, and read back bit for bit.
TEST(RunFileExact, InMotionZColumnsAreItsFramesIntegerSumsAndReadBackBitForBit) {
  const Image guide = ramp_with_a_bar(64, 48);
  const InMotionObjective over_mean_abs =
      run_file_in_motion(std::make_unique<MeanAbsDifference>(guide, test::builtin_shapes()), guide);
  EXPECT_EQ(over_mean_abs.z_divisor(), 4.0 * over_mean_abs.base().z_divisor());
  expect_exact_run_file(over_mean_abs, guide);
  expect_exact_run_file(
      run_file_in_motion(std::make_unique<DensityObjective>(guide, test::builtin_shapes(), 2.0), guide), guide);
  // Blended with the pattern at rest, z is no such quotient: float64 columns.
  EXPECT_EQ(
      run_file_in_motion(std::make_unique<MeanAbsDifference>(guide, test::builtin_shapes()), guide, 0.2).z_divisor(),
      0.0);
}

TEST(RunFileExact, AnObjectiveWithoutADivisorKeepsFloat64Columns) {
  test::TempDir dir;
  RunMetadata meta;
  meta.candidates = 2;
  {
    Hdf5Recorder rec(dir / "run.h5", meta, TrackOptions{});
    Pattern p;
    IterationRecord r;
    const std::vector<double> z = {0.25 / 3.0, 0.5};
    r.z_min = z[0], r.z_max = z[1], r.z_reference = z[0], r.z_candidates = z;
    rec.on_iteration(r, p);
    rec.end(RunSummary{}, p);
  }
  Handle file = h5::open_reader(dir / "run.h5");
  EXPECT_EQ(H5Aexists(file, "z_divisor"), 0);
  EXPECT_EQ(h5::read_iteration_column(file, "", "z_min"), std::vector<double>{0.25 / 3.0});
  EXPECT_EQ(h5::committed_iterations(file, ""), 1);
}

TEST(RunFileExact, AZThatIsNoQuotientOfTheDivisorFailsTheRunFileInsteadOfStoringALie) {
  test::TempDir dir;
  RunMetadata meta;
  meta.candidates = 1;
  meta.z_divisor = 65535.0 * 16;
  Hdf5Recorder rec(dir / "run.h5", meta, TrackOptions{});
  Pattern p;
  IterationRecord r;
  // The double after 0.25 = 262140 / D: within 1/D of it, so no integer S / D rounds to it.
  r.z_min = r.z_max = r.z_reference = std::nextafter(0.25, 1.0);
  rec.on_iteration(r, p);
  EXPECT_THROW(rec.end(RunSummary{}, p), std::exception);
}

// Files written by lightplan before schema 4 (tests/data/runs/README.md): the shared reader
// gives their float64 columns as they are, cut to the rows all hold.
TEST(RunFileExact, SchemaTwoAndThreeFilesReadThroughTheSameReader) {
  Handle flat = h5::open_reader(test::source_dir() / "tests/data/runs/flat_schema2.h5");
  EXPECT_EQ(h5::committed_iterations(flat, ""), -1);
  const auto z = h5::read_iteration_column(flat, "", "z_reference");
  ASSERT_EQ(z.size(), 200u);
  EXPECT_EQ(z.back(), h5::number_attribute<double>(flat, "z_final", H5T_NATIVE_DOUBLE, 0.0));
  Handle layered = h5::open_reader(test::source_dir() / "tests/data/runs/layered_schema3.h5");
  for (const char* g : {"/layers/0", "/layers/1"}) {
    const auto zl = h5::read_iteration_column(layered, g, "z_min");
    EXPECT_EQ(zl.size(), 80u) << g;
  }
}

}  // namespace
}  // namespace lp
