#pragma once
// The run file's size cap (TrackOptions: mb_per_min for the whole file, candidates_mb_per_min
// for z_candidates): which rows and snapshots the recorder queues. The optimizer asks before
// queuing, so it never waits on the disk; the file's size it judges by is what the writer
// measured at its last flush, plus what was queued since, at the ratio of file bytes to
// uncompressed bytes that flush measured.
//
// Before the first flush nothing is measured, and a loaded machine can hold that flush back
// long enough for a fast run's rows to pass the 1 MB of slack: counted uncompressed, rows the
// file would have held were dropped (186,855 of 197,474 kept at load 10). So until then the rows
// of every iteration count at a prior ratio (table_prior: their integer z sums, counters and
// flags shuffle and deflate well), and candidate rows and snapshots uncompressed, as doubles
// that hardly compress are (a prior for them too let a file's candidate rows in at a quarter of
// their cost).
#include <atomic>
#include <cstdint>

#include "framework/optimize/config.h"
#include "framework/optimize/observer.h"

namespace lp {

class RunFileCap {
 public:
  // `z_sums`: the z columns are integer sums (RunMetadata::z_divisor > 0), not float64.
  RunFileCap(const TrackOptions& track, int candidates, bool z_sums);
  // This run's objects before their first row (the file's growth so far, which the measured
  // ratio leaves out), once they are made.
  void begin(double created);

  // This iteration's row of every /iterations table but z_candidates, uncompressed.
  static double raw_row_bytes(const IterationRecord& record);
  // File bytes per uncompressed byte of those rows' fixed columns, assumed until a flush.
  static double table_prior(bool z_sums);

  // Optimizer thread. Each counts what it admits as queued. keep_row before the others: it
  // also follows the stage, and an iteration's other parts come only with its row.
  bool keep_row(const IterationRecord& record);
  bool keep_candidates(const IterationRecord& record);
  bool keep_snapshot(const IterationRecord& record, double bytes);

  // Writer thread, after each flush: the run's bytes in the file, and the uncompressed bytes of
  // everything queued that the file now holds.
  void flushed(double file_bytes, double raw_in_file);

 private:
  bool measured() const;  // a flush has measured the ratio
  double ratio() const;   // file bytes per uncompressed byte, at the last flush
  double projected() const;
  // What `raw` bytes (`estimate` before a flush) add to the file.
  double cost(double raw, double estimate) const;

  TrackOptions track_;
  int candidates_ = 0;
  double created_ = 0.0;
  double candidate_bytes_ = 0.0;   // of the kept z_candidates rows
  double snapshot_bytes_ = 0.0;    // of the kept /references snapshots
  double prior_ = 1.0;             // table_prior
  double raw_queued_ = 0.0;        // everything admitted, uncompressed
  double estimated_queued_ = 0.0;  // and at the prior (rows) or uncompressed (the rest)
  std::int32_t last_stage_ = 0;    // the stage of the previous iteration
  std::atomic<double> written_{0.0};
  std::atomic<double> raw_written_{0.0};
};

}  // namespace lp
