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

void RunFileCap::begin(double created, double instance_row_bytes) {
  created_ = created;
  instance_row_bytes_ = instance_row_bytes;
  seen_.written = created;
  std::lock_guard lock(measure_mutex_);
  measure_.written = created;
}

// The fixed columns and each extra column (8 bytes).
double RunFileCap::raw_row_bytes(const IterationRecord& record) {
  return kFixedRowBytes + 8.0 * static_cast<double>(record.columns.size());
}

double RunFileCap::raw_candidate_bytes(std::size_t candidates) { return 8.0 * static_cast<double>(candidates) + 8.0; }

void RunFileCap::flushed(double file_bytes, const ByKind& raw_in_file, const ByKind& stored) {
  Measure m;
  m.written = file_bytes;
  m.raw = raw_in_file;
  double all_stored = 0.0, all_raw = 0.0;
  for (std::size_t k = 0; k < kKinds; ++k) all_stored += stored[k], all_raw += raw_in_file[k];
  const double growth = std::max(0.0, file_bytes - created_);
  // A kind whose datasets report nothing stored (never seen: they are written by this flush)
  // takes the whole file's ratio rather than none.
  const double whole = all_raw > 0.0 ? growth / all_raw : 1.0;
  for (std::size_t k = 0; k < kKinds; ++k) {
    const double r = stored[k] > 0.0 && raw_in_file[k] > 0.0 ? growth * stored[k] / all_stored / raw_in_file[k] : whole;
    m.ratio[k] = std::clamp(r, 0.01, 1.0);
  }
  std::lock_guard lock(measure_mutex_);
  measure_ = m;
}

// Its growth at the writer's last flush (compressed tables, the chunks each flush rewrote, what
// the disk holds), plus what is queued since, each kind at the ratio that flush measured for it
// or, before one found that kind in the file, as estimated.
double RunFileCap::projected() const {
  double p = seen_.written;
  for (std::size_t k = 0; k < kKinds; ++k)
    p += seen_.raw[k] > 0.0 ? seen_.ratio[k] * (raw_queued_[k] - seen_.raw[k]) : estimated_queued_[k];
  return p;
}

// Everything of `kind` admitted, in file bytes: at its measured ratio, or as estimated.
double RunFileCap::kind_bytes(Kind kind) const {
  return seen_.raw[kind] > 0.0 ? seen_.ratio[kind] * raw_queued_[kind] : estimated_queued_[kind];
}

double RunFileCap::cost(Kind kind, double raw, double estimate) const {
  return seen_.raw[kind] > 0.0 ? seen_.ratio[kind] * raw : estimate;
}

void RunFileCap::admit(Kind kind, double raw, double estimate) {
  raw_queued_[kind] += raw;
  estimated_queued_[kind] += estimate;
}

// Every iteration's row while the file is within mb_per_min over the run's wall time; beyond
// it, only rows that carry the descent (an accept, a stage's or the run's first row), which are
// kept whatever the cap (a run that accepts at a very high rate can pass it through them): the
// z_reference curve stays whole, since z_reference changes only at an accept, and
// /iterations/iteration names the rows kept.
bool RunFileCap::keep_row(const IterationRecord& record) {
  {
    std::lock_guard lock(measure_mutex_);
    seen_ = measure_;
  }
  const bool carries = record.accepted || record.iteration == 0 || record.stage != last_stage_;
  last_stage_ = record.stage;
  const double raw = raw_row_bytes(record);
  const double estimate = raw - (1.0 - prior_) * kFixedRowBytes;  // extra columns (doubles) uncompressed
  if (!carries && !within_run_file_cap(projected() + cost(kRows, raw, estimate) + closing_bytes(record.instances),
                                       track_.mb_per_min, record.wall_s))
    return false;
  admit(kRows, raw, estimate);
  return true;
}

// Every candidates_every-th iteration's row, while the table has grown by less than
// candidates_mb_per_min and the whole file by less than mb_per_min over the run's wall time. This
// table yields first: the rows of every iteration and the snapshots come before it.
bool RunFileCap::keep_candidates(const IterationRecord& record) {
  if (record.z_candidates.empty() || record.iteration % track_.candidates_every != 0) return false;
  const double in_file = raw_candidate_bytes(std::max<std::size_t>(record.z_candidates.size(), candidates_));
  // The table's own cap counts its values uncompressed (8 bytes each, as candidates_mb_per_min
  // says), whatever a flush measured: so it is the same at any pace of the writer.
  const double row = 8.0 * static_cast<double>(std::max<std::size_t>(record.z_candidates.size(), candidates_));
  if (!within_run_file_cap(candidate_bytes_ + row, track_.candidates_mb_per_min, record.wall_s)) return false;
  // From the run's first snapshot on, the room of their quarter they have not filled is theirs:
  // candidate rows, asked for at every iteration, filled the six tenths, and a snapshot, asked
  // for only at an accept, found none. Not before: a run without accepts would leave a quarter
  // of its file unused (a first accept comes early; if late, the snapshots take all the six
  // tenths' growth until they have their share).
  const double allowed = 1e6 * (1.0 + track_.mb_per_min * std::max(0.0, record.wall_s) / 60.0);
  const double reserved = snapshots_asked_ ? std::max(0.0, kSnapshotShare * allowed - kind_bytes(kSnapshots)) : 0.0;
  if (!within_run_file_cap(projected() + cost(kCandidates, in_file, in_file) + reserved, track_.mb_per_min,
                           record.wall_s, kOptionalShare))
    return false;
  candidate_bytes_ += row;
  admit(kCandidates, in_file, in_file);
  return true;
}

// A snapshot (thousands of instances, 64 bytes each, and its image) while the snapshots and the
// file are within their shares: a run of many instances and frequent accepts once wrote 600 MB a
// minute of them.
bool RunFileCap::keep_snapshot(const IterationRecord& record, double bytes) {
  snapshots_asked_ = true;
  const double priced = cost(kSnapshots, bytes, bytes);
  if (!within_run_file_cap(kind_bytes(kSnapshots) + priced, track_.mb_per_min, record.wall_s, kSnapshotShare) ||
      !within_run_file_cap(projected() + priced, track_.mb_per_min, record.wall_s, kOptionalShare))
    return false;
  admit(kSnapshots, bytes, bytes);
  return true;
}

// A 60 s run once ended 50 KB past its cap, for want of the attributes' room; one of 100,000
// instances with ids 0.3 to 0.4 MB past it, its pattern counted at 64 bytes an instance, unrounded
// (tests/run_file_cap_end_test.cpp).
double RunFileCap::closing_bytes(std::int32_t instances) const {
  const std::int64_t chunks = (std::max<std::int64_t>(0, instances) + kFinalChunkRows - 1) / kFinalChunkRows;
  return static_cast<double>(chunks * kFinalChunkRows) * instance_row_bytes_ + 131072.0;
}

double RunFileCap::snapshot_bytes(const Snapshot& snapshot) const {
  auto new_chunks = [](std::int64_t before, std::int64_t added, std::int64_t chunk) {
    return static_cast<double>((before + added + chunk - 1) / chunk - (before + chunk - 1) / chunk);
  };
  const double instances = new_chunks(reference_rows_, std::max<std::int64_t>(0, snapshot.rows), kReferenceChunkRows);
  const double indices = new_chunks(snapshots_kept_, 1, kReferenceIndexRows);
  return instances * static_cast<double>(kReferenceChunkRows) * snapshot.row_bytes +
         indices * 3.0 * 8.0 * static_cast<double>(kReferenceIndexRows) + snapshot.image_bytes;
}

bool RunFileCap::keep_snapshot(const IterationRecord& record, const Snapshot& snapshot) {
  if (!keep_snapshot(record, snapshot_bytes(snapshot))) return false;
  reference_rows_ += snapshot.rows;
  ++snapshots_kept_;
  return true;
}

}  // namespace lp
