#include "framework/track/run_file_cap.h"

#include <algorithm>

namespace lp {

namespace {

// Whether `bytes` fit in `share` of what a cap of mb_per_min allows after wall_s seconds (1 MB
// of slack for a run's first seconds, shared in the same proportion).
bool within_run_file_cap(double bytes, double mb_per_min, double wall_s, double share = 1.0) {
  return !(mb_per_min > 0.0) || bytes <= share * 1e6 * (1.0 + mb_per_min * std::max(0.0, wall_s) / 60.0);
}

// Shares of the cap, slack included: the snapshots' own, and the file's that a snapshot or a
// candidate row may fill; the rest stays for the rows of every iteration, which come first.
constexpr double kSnapshotShare = 0.25, kOptionalShare = 0.6;

// A row's fixed columns: iteration, z_min, z_max, z_reference, wall_s, evaluations (8 bytes
// each), accepted (1), instances and stage (4 each).
constexpr double kFixedRowBytes = 57.0;

}  // namespace

RunFileCap::RunFileCap(const TrackOptions& track, int candidates, bool z_sums)
    : track_(track), candidates_(std::max(1, candidates)), prior_(table_prior(z_sums)) {}

// Above what 20 s default runs of strokes.png measured (each table's storage over its rows x 57
// bytes): 0.26 for local_search's integer sums, 0.36 for in_motion's float64 z. An estimate
// above the truth only drops rows a flush sooner; below it, it could carry the file past its cap.
double RunFileCap::table_prior(bool z_sums) { return z_sums ? 0.3 : 0.45; }

void RunFileCap::begin(double created) {
  created_ = created;
  written_.store(created, std::memory_order_relaxed);
}

// The fixed columns and each extra column (8 bytes).
double RunFileCap::raw_row_bytes(const IterationRecord& record) {
  return kFixedRowBytes + 8.0 * static_cast<double>(record.columns.size());
}

void RunFileCap::flushed(double file_bytes, double raw_in_file) {
  written_.store(file_bytes, std::memory_order_relaxed);
  raw_written_.store(raw_in_file, std::memory_order_relaxed);
}

bool RunFileCap::measured() const { return raw_written_.load(std::memory_order_relaxed) > 0.0; }

double RunFileCap::ratio() const {
  const double raw = raw_written_.load(std::memory_order_relaxed);
  const double written = written_.load(std::memory_order_relaxed);
  return raw > 0.0 ? std::clamp((written - created_) / raw, 0.01, 1.0) : 1.0;
}

// Its growth at the writer's last flush (compressed tables, the chunks each flush rewrote, what
// the disk holds), plus what is queued since at the ratio that flush measured, or before one,
// as estimated.
double RunFileCap::projected() const {
  const double written = written_.load(std::memory_order_relaxed);
  if (!measured()) return written + estimated_queued_;
  return written + ratio() * (raw_queued_ - raw_written_.load(std::memory_order_relaxed));
}

double RunFileCap::cost(double raw, double estimate) const { return measured() ? ratio() * raw : estimate; }

// Every iteration's row while the file is within mb_per_min over the run's wall time; beyond
// it, only rows that carry the descent (an accept, a stage's or the run's first row), which are
// kept whatever the cap (a run that accepts at a very high rate can pass it through them): the
// z_reference curve stays whole, since z_reference changes only at an accept, and
// /iterations/iteration names the rows kept.
bool RunFileCap::keep_row(const IterationRecord& record) {
  const bool carries = record.accepted || record.iteration == 0 || record.stage != last_stage_;
  last_stage_ = record.stage;
  const double raw = raw_row_bytes(record);
  const double estimate = raw - (1.0 - prior_) * kFixedRowBytes;  // extra columns (doubles) uncompressed
  // Room kept for what the end writes: the final pattern (64 bytes an instance), the last
  // partial chunks and the summary attributes (a 60 s run once ended 50 KB past its cap).
  const double closing = 64.0 * std::max(0, record.instances) + 131072.0;
  if (!carries && !within_run_file_cap(projected() + cost(raw, estimate) + closing, track_.mb_per_min, record.wall_s))
    return false;
  raw_queued_ += raw;
  estimated_queued_ += estimate;
  return true;
}

// Every candidates_every-th iteration's row, while the table has grown by less than
// candidates_mb_per_min and the whole file by less than mb_per_min over the run's wall time. This
// table yields first: the rows of every iteration and the snapshots come before it.
bool RunFileCap::keep_candidates(const IterationRecord& record) {
  if (record.z_candidates.empty() || record.iteration % track_.candidates_every != 0) return false;
  const double row = 8.0 * static_cast<double>(std::max<std::size_t>(record.z_candidates.size(), candidates_));
  const double in_file = row + 8.0;  // and its candidate_iteration
  if (!within_run_file_cap(candidate_bytes_ + row, track_.candidates_mb_per_min, record.wall_s)) return false;
  if (!within_run_file_cap(projected() + cost(in_file, in_file), track_.mb_per_min, record.wall_s, kOptionalShare))
    return false;
  candidate_bytes_ += row;
  raw_queued_ += in_file;
  estimated_queued_ += in_file;
  return true;
}

// A snapshot (thousands of instances, 64 bytes each, and its image) while the snapshots and the
// file are within their shares: a run of many instances and frequent accepts once wrote 600 MB a
// minute of them.
bool RunFileCap::keep_snapshot(const IterationRecord& record, double bytes) {
  if (!within_run_file_cap(snapshot_bytes_ + bytes, track_.mb_per_min, record.wall_s, kSnapshotShare) ||
      !within_run_file_cap(projected() + bytes, track_.mb_per_min, record.wall_s, kOptionalShare))
    return false;
  snapshot_bytes_ += bytes;
  raw_queued_ += bytes;
  estimated_queued_ += bytes;
  return true;
}

}  // namespace lp
