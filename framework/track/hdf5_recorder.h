#pragma once
// The run file (layout: docs/run-file-format.md). One HDF5 file per run, written by one thread:
// the optimizer only queues rows, so it never waits on the disk. The constructor creates every
// group, dataset and attribute, then switches the file to SWMR, so a reader can follow the run
// live and a killed run leaves a file that opens and holds every row older than the last flush
// (flushed at least once a second).
//
// Status: the root attribute "status" is "running" while the SWMR writer has the file (SWMR
// forbids touching attributes). After the last row, the writer closes the file and reopens it
// without SWMR to set "status" to done, stopped or failed, "end_time" and the summary. A file
// whose status is still "running" and that no process is writing was killed.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "framework/optimize/config.h"
#include "framework/optimize/observer.h"
#include "framework/render/frame_renderer.h"
#include "framework/shape/shape.h"
#include "framework/track/run_file_cap.h"

namespace lp {

inline constexpr const char* kRunSchema = "lightplan-run";
// 2: /iterations/stage, extra columns, /stages. 3: layered runs (/layers/<k>, each laid out like
// a version-2 file's root). 4: the z columns as the objective's integer sums (z_*_sum, z =
// sum / z_divisor) where it has them, /iterations compressed, /iterations/committed; flat runs,
// layered roots and their layers are all written as 4. Readers take 1 to 4.
inline constexpr int kRunSchemaVersion = 4;
inline constexpr int kFlatRunSchemaVersion = 4;
// A z_*_sum cell for a NaN z (an iteration without that value).
inline constexpr std::int64_t kNoZSum = std::numeric_limits<std::int64_t>::min();

struct RunMetadata {
  std::string run_id, strategy, config_json, guide_path, guide_sha1, host, start_time;
  std::string layer_name;  // a layer of a layered run: its "name" attribute
  std::uint64_t seed = 0;
  int threads = 0, candidates = 0, width = 0, height = 0;
  // The objective, its proven z_LB (NaN when it has none) and its quality reference (objective.h:
  // z_LB itself, or density's z_ht); a layered root: the means over its layers.
  std::string objective = "mean_abs";
  double z_lower_bound = std::numeric_limits<double>::quiet_NaN();
  QualityReference reference;
  // Seconds spent finding `reference` before the run's clock started (density's z_ht is searched
  // then): with the clock's wall_s, where a run's wall time went. NaN: not measured.
  double reference_seconds = std::numeric_limits<double>::quiet_NaN();
  // Objective::z_divisor(): > 0, the z columns are stored as integer sums over it; 0, as float64.
  double z_divisor = 0.0;
  std::vector<std::string> shapes;
  // The pattern's identities: its rows then carry ids, and its stored motion groups go into
  // /pattern's attribute groups (the pattern file's "groups" object as JSON).
  bool has_ids = false;
  MotionGroups groups;
  RunLayout layout;  // extra columns and stages; no stages means one, named `strategy`
};

// The attributes every run group starts with (schema, provenance, status "running"), on an open
// HDF5 file or group (a hid_t); the recorder adds a run's own, create_layered_run a scene's.
void write_run_start_attributes(std::int64_t object, const RunMetadata& meta, int schema_version);

class Hdf5Recorder final : public Observer {
 public:
  // Creates `path` (failing if it exists: the caller checked --force and removed it). With
  // `shapes`, each reference snapshot also gets a small coverage image in /references/images
  // (rendered on the writer thread), so analysis can show it without a rasterizer of its own.
  // With a `group` ("/layers/1"), the run is recorded in that new group of the existing layered
  // run file `path` (framework/track/layered_run.h) instead, with the same layout and attributes
  // a flat run has at its root.
  Hdf5Recorder(const std::filesystem::path& path, const RunMetadata& meta, const TrackOptions& track,
               const ShapeSet* shapes = nullptr, const std::string& group = {});
  ~Hdf5Recorder() override;  // a recorder never closed marks the run "failed"
  Hdf5Recorder(const Hdf5Recorder&) = delete;
  Hdf5Recorder& operator=(const Hdf5Recorder&) = delete;

  Action on_iteration(const IterationRecord& record, const Pattern& reference) override;
  void end(const RunSummary& summary, const Pattern& best) override;
  void on_stage(std::int32_t stage, std::int64_t first_iteration) override;
  void on_log(std::int32_t stage, int log, std::span<const double> values) override;
  // Closes a run that ended without end() (an exception): status "failed".
  void fail(const std::string& why);

 private:
  struct Message {
    enum Kind { Row, Snapshot, Final, Stage, Log } kind = Row;
    IterationRecord record;  // Row (z_candidates and columns point nowhere: see z, columns)
    std::vector<double> z;   // Row: the candidates' z, if kept (RunFileCap::keep_candidates)
    bool keep_z = false;
    std::vector<double> columns;      // Row: extra columns; Log: the rows
    std::int64_t iteration = 0;       // Snapshot; Stage: first iteration
    std::int32_t stage = 0;           // Stage, Log
    int log = 0;                      // Log
    std::vector<Instance> instances;  // Snapshot, Final
    RunFileCap::ByKind raw_bytes{};   // Row, Snapshot: its rows' bytes uncompressed, by kind (the cap)
  };
  // hdf5_recorder_create.cpp: every object, then SWMR; returns the hid_t.
  std::int64_t create_file(const RunMetadata& meta);
  void create_iteration_tables(std::int64_t run_group, int K);  // hid_t of the run's group
  static std::string stage_group(std::size_t k);                // "/stages/<k>", relative to the run group
  // hdf5_recorder_write.cpp: the writer thread.
  void push(Message m);
  void writer_loop();
  void write_batch(std::deque<Message>& batch);
  void commit_rows();                          // flushes, then records the rows every /iterations table now holds
  RunFileCap::ByKind stored_bytes() const;     // what each kind's datasets store (the cap, after a flush)
  std::string z_name(const char* base) const;  // "z_min" or, with a divisor, "z_min_sum"
  void append_z(const char* base, const double* z, std::int64_t rows, std::int64_t columns);
  void write_held(bool all);  // held_'s whole chunks, or with `all` every row held
  // Rows of /iterations received but not yet in the file (writer thread): written a chunk at a
  // time, and whatever is left at each flush.
  struct HeldRows {
    std::vector<double> zmin, zmax, zref, wall, zc;
    std::vector<std::uint8_t> accepted;
    std::vector<std::int32_t> instances, stages;
    std::vector<std::int64_t> evaluations, iteration, kept;
    std::vector<std::vector<double>> extra;
  };
  HeldRows held_;
  // Rows per chunk of the per-iteration tables (z_candidates: this many values a chunk).
  static constexpr std::int64_t kTableChunkRows = 1024;
  void append_image(std::int64_t file, const std::vector<Instance>& instances);  // hid_t
  void finish(const std::string& status, const std::string& reason, const RunSummary* summary);

  std::filesystem::path path_;
  std::string prefix_;  // "" (the root) or "/layers/<k>"
  TrackOptions track_;
  int candidates_ = 0;
  RunLayout layout_;
  std::int64_t last_snapshot_ = -1;
  RunFileCap cap_;  // what is queued (optimizer thread), told the file's size at each flush
  std::int64_t snapshot_rows_ = 0;
  double z_divisor_ = 0.0;            // meta.z_divisor
  std::int64_t rows_written_ = 0;     // /iterations rows appended (writer thread)
  std::int64_t kept_written_ = 0;     // z_candidates rows appended (writer thread)
  double base_bytes_ = 0.0;           // the file's allocated end before this run's objects
  RunFileCap::ByKind raw_batched_{};  // Message::raw_bytes of the messages written so far (writer thread)
  const ShapeSet* shapes_ = nullptr;
  FrameRenderer renderer_;                  // writer thread only
  int image_width_ = 0, image_height_ = 0;  // of /references/images; 0: none
  double image_factor_ = 1.0;
  bool finished_ = false;
  bool with_ids_ = false;              // rows carry the id member
  double reference_row_bytes_ = 64.0;  // of an instance's row in /references (72 with ids)

  std::int64_t file_ = -1;  // hid_t, owned by the writer thread while it runs
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Message> queue_;
  bool closing_ = false;
  std::exception_ptr writer_error_;
  std::atomic<bool> writer_failed_{false};  // then rows are dropped instead of queued forever
  std::thread writer_;
};

}  // namespace lp
