#pragma once
// The run file's size cap (TrackOptions: mb_per_min for the whole file, candidates_mb_per_min
// for z_candidates): which rows and snapshots the recorder queues. The optimizer asks before
// queuing, so it never waits on the disk; the file's size it judges by is what the writer
// measured at its last flush, plus what was queued since, each kind of bytes (the rows of every
// iteration, candidate rows, snapshots) at the ratio of file bytes to uncompressed bytes that
// flush measured for that kind. One ratio for all three priced the rows, which deflate to a
// quarter, by snapshots that hardly compress: rows were dropped for room the file still had,
// and snapshots queued since a flush counted at less than they take.
//
// Before the first flush nothing is measured, and a loaded machine can hold that flush back
// long enough for a fast run's rows to pass the 1 MB of slack: counted uncompressed, rows the
// file would have held were dropped (186,855 of 197,474 kept at load 10). So until then the rows
// of every iteration count at a prior ratio (table_prior: their integer z sums, counters and
// flags shuffle and deflate well), and candidate rows and snapshots uncompressed, as doubles
// that hardly compress are (a prior for them too let a file's candidate rows in at a quarter of
// their cost); likewise a kind no flush has found in the file yet.
#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include "framework/optimize/config.h"
#include "framework/optimize/observer.h"

namespace lp {

class RunFileCap {
 public:
  // The kinds of bytes a ByKind holds, each measured on its own.
  enum Kind : std::size_t { kRows, kCandidates, kSnapshots, kKinds };
  using ByKind = std::array<double, kKinds>;

  // `z_sums`: the z columns are integer sums (RunMetadata::z_divisor > 0), not float64.
  RunFileCap(const TrackOptions& track, int candidates, bool z_sums);
  // This run's objects before their first row (the file's growth so far, which the measured
  // ratios leave out), once they are made, and the bytes of an instance's row as the file
  // stores it (64; 72 with ids).
  void begin(double created, double instance_row_bytes = 64.0);

  // This iteration's row of every /iterations table but z_candidates, uncompressed.
  static double raw_row_bytes(const IterationRecord& record);
  // A kept z_candidates row of `candidates` values and its candidate_iteration, uncompressed.
  static double raw_candidate_bytes(std::size_t candidates);
  // File bytes per uncompressed byte of those rows' fixed columns, assumed until a flush.
  static double table_prior(bool z_sums);

  // Optimizer thread. Each counts what it admits as queued. keep_row before the others: it
  // also follows the stage, takes the writer's last measure, and an iteration's other parts
  // come only with its row.
  bool keep_row(const IterationRecord& record);
  bool keep_candidates(const IterationRecord& record);
  bool keep_snapshot(const IterationRecord& record, double bytes);

  // A snapshot as /references stores it (hdf5_recorder_create.cpp makes it so): its instances
  // in uncompressed chunks of kReferenceChunkRows rows, its iteration, first and count in chunks
  // of kReferenceIndexRows, its image in a chunk of its own. A chunk is allocated whole when its
  // first row is written: priced at its rows, the first snapshot of 40 instances counted 11 KB
  // and took 277 KB (in chunks of 4,096 rows then), which the 128 KB kept for the end did not
  // cover before a flush measured it. Chunks of 1,024 rows (64 KB) let a first snapshot, priced
  // whole, into the quarter of the 1 MB of slack a run starts with.
  static constexpr std::int64_t kReferenceChunkRows = 1024, kReferenceIndexRows = 256;
  // /pattern/final, written at the end, is chunked the same way: its chunks are allocated whole.
  static constexpr std::int64_t kFinalChunkRows = 1024;
  // The room kept for what the end writes: the final pattern of `instances` instances, rounded
  // up to its chunks, and the last partial chunks and the summary attributes.
  double closing_bytes(std::int32_t instances) const;
  struct Snapshot {
    std::int64_t rows = 0;    // instances
    double row_bytes = 64.0;  // of each instance's row
    double image_bytes = 0.0;
  };
  // What the next snapshot adds to the file, uncompressed: the chunks it is the first to reach.
  double snapshot_bytes(const Snapshot& snapshot) const;
  // keep_snapshot at snapshot_bytes; counts the snapshot's rows if kept.
  bool keep_snapshot(const IterationRecord& record, const Snapshot& snapshot);

  // Writer thread, after each flush: the run's bytes in the file, and of each kind the
  // uncompressed bytes of everything queued that the file now holds and the bytes its datasets
  // store. The file's growth beyond what the datasets store (metadata, the copies a rewritten
  // chunk leaves) is shared among the kinds in proportion to what they store.
  void flushed(double file_bytes, const ByKind& raw_in_file, const ByKind& stored);

 private:
  struct Measure {
    double written = 0.0;  // the run's bytes in the file
    ByKind raw{};          // uncompressed bytes in the file, by kind (0: none yet, unmeasured)
    ByKind ratio{};        // file bytes per uncompressed byte, by kind
  };
  double projected() const;
  double kind_bytes(Kind kind) const;  // all of one kind, in file bytes (the snapshots' share)
  // What `raw` bytes of `kind` (`estimate` before a flush measured that kind) add to the file.
  double cost(Kind kind, double raw, double estimate) const;
  void admit(Kind kind, double raw, double estimate);

  TrackOptions track_;
  int candidates_ = 0;
  double created_ = 0.0;
  double candidate_bytes_ = 0.0;      // of the kept z_candidates rows, uncompressed (their own cap)
  double prior_ = 1.0;                // table_prior
  double instance_row_bytes_ = 64.0;  // begin()
  ByKind raw_queued_{};               // everything admitted, uncompressed
  ByKind estimated_queued_{};         // and at the prior (rows) or uncompressed (the rest)
  std::int32_t last_stage_ = 0;       // the stage of the previous iteration
  std::int64_t reference_rows_ = 0;   // instances of the snapshots kept
  std::int64_t snapshots_kept_ = 0;
  bool snapshots_asked_ = false;  // from then on candidate rows leave the snapshots their share
  Measure seen_;                  // the optimizer's copy of the last measure, taken by keep_row
  std::mutex measure_mutex_;      // guards measure_, written by the writer thread
  Measure measure_;
};

}  // namespace lp
