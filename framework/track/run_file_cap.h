#pragma once
// The run file's size cap (TrackOptions: mb_per_min for the whole file, candidates_mb_per_min
// for z_candidates): which rows and snapshots the recorder queues. The optimizer asks before
// queuing, so it never waits on the disk; the file's size it judges by is what the writer
// measured at its last flush, plus what was queued since, at the ratio of file bytes to
// uncompressed bytes that flush measured.
#include <atomic>
#include <cstdint>

#include "framework/optimize/config.h"
#include "framework/optimize/observer.h"

namespace lp {

class RunFileCap {
 public:
  RunFileCap(const TrackOptions& track, int candidates);
  // This run's objects before their first row (the file's growth so far, which the measured
  // ratio leaves out), once they are made.
  void begin(double created);

  // This iteration's row of every /iterations table but z_candidates, uncompressed.
  static double raw_row_bytes(const IterationRecord& record);

  // Optimizer thread. Each counts what it admits as queued. keep_row before the others: it
  // also follows the stage, and an iteration's other parts come only with its row.
  bool keep_row(const IterationRecord& record);
  bool keep_candidates(const IterationRecord& record);
  bool keep_snapshot(const IterationRecord& record, double bytes);

  // Writer thread, after each flush: the run's bytes in the file, and the uncompressed bytes of
  // everything queued that the file now holds.
  void flushed(double file_bytes, double raw_in_file);

 private:
  double ratio() const;  // file bytes per uncompressed byte, at the last flush
  double projected() const;

  TrackOptions track_;
  int candidates_ = 0;
  double created_ = 0.0;
  double candidate_bytes_ = 0.0;  // of the kept z_candidates rows
  double snapshot_bytes_ = 0.0;   // of the kept /references snapshots
  double raw_queued_ = 0.0;       // everything admitted, uncompressed
  std::int32_t last_stage_ = 0;   // the stage of the previous iteration
  std::atomic<double> written_{0.0};
  std::atomic<double> raw_written_{0.0};
};

}  // namespace lp
