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

}  // namespace

RunFileCap::RunFileCap(const TrackOptions& track, int candidates)
    : track_(track), candidates_(std::max(1, candidates)) {}

void RunFileCap::begin(double created) {
  created_ = created;
  written_.store(created, std::memory_order_relaxed);
}

// iteration, z_min, z_max, z_reference, wall_s, evaluations (8 bytes each), accepted (1),
// instances and stage (4 each), each column (8).
double RunFileCap::raw_row_bytes(const IterationRecord& record) {
  return 57.0 + 8.0 * static_cast<double>(record.columns.size());
}

void RunFileCap::flushed(double file_bytes, double raw_in_file) {
  written_.store(file_bytes, std::memory_order_relaxed);
  raw_written_.store(raw_in_file, std::memory_order_relaxed);
}

double RunFileCap::ratio() const {
  const double raw = raw_written_.load(std::memory_order_relaxed);
  const double written = written_.load(std::memory_order_relaxed);
  return raw > 0.0 ? std::clamp((written - created_) / raw, 0.01, 1.0) : 1.0;
}

// Its growth at the writer's last flush (compressed tables, the chunks each flush rewrote, what
// the disk holds), plus what is queued since at the ratio that flush measured.
double RunFileCap::projected() const {
  return written_.load(std::memory_order_relaxed) +
         ratio() * (raw_queued_ - raw_written_.load(std::memory_order_relaxed));
}

// Every iteration's row while the file is within mb_per_min over the run's wall time; beyond
// it, only rows that carry the descent (an accept, a stage's or the run's first row), which are
// kept whatever the cap (a run that accepts at a very high rate can pass it through them): the
// z_reference curve stays whole, since z_reference changes only at an accept, and
// /iterations/iteration names the rows kept.
bool RunFileCap::keep_row(const IterationRecord& record) {
  const bool carries = record.accepted || record.iteration == 0 || record.stage != last_stage_;
  last_stage_ = record.stage;
  const double raw = raw_row_bytes(record);
  // Room kept for what the end writes: the final pattern (64 bytes an instance), the last
  // partial chunks and the summary attributes (a 60 s run once ended 50 KB past its cap).
  const double closing = 64.0 * std::max(0, record.instances) + 131072.0;
  if (!carries && !within_run_file_cap(projected() + ratio() * raw + closing, track_.mb_per_min, record.wall_s))
    return false;
  raw_queued_ += raw;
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
  if (!within_run_file_cap(projected() + ratio() * in_file, track_.mb_per_min, record.wall_s, kOptionalShare))
    return false;
  candidate_bytes_ += row;
  raw_queued_ += in_file;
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
  return true;
}

}  // namespace lp
