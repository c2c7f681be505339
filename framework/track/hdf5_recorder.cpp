// The run file's observer side: what a run reports is queued for the writer thread
// (hdf5_recorder_write.cpp); at the end the file is reopened without SWMR for its status.
#include "framework/track/hdf5_recorder.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "framework/core/error.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_metadata.h"

namespace lp {

using h5::check;
using h5::check_status;
using h5::Handle;

Hdf5Recorder::~Hdf5Recorder() {
  if (!finished_) {
    try {
      fail("the run ended without a summary");
    } catch (...) {
    }
  }
}

void Hdf5Recorder::push(Message m) {
  if (writer_failed_.load(std::memory_order_relaxed)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  queue_.push_back(std::move(m));
  if (queue_.size() >= 4096) wake_.notify_one();
}

Action Hdf5Recorder::on_iteration(const IterationRecord& record, const Pattern& reference) {
  // A run whose file can no longer be written stops here, at the next iteration after the
  // writer met the failure (it writes at least every 0.2 s): finish() reports it.
  if (writer_failed_.load(std::memory_order_relaxed)) finish("failed", "", nullptr);
  if (cap_.keep_row(record)) {
    Message m;
    m.kind = Message::Row;
    m.record = record;
    if (cap_.keep_candidates(record)) m.z.assign(record.z_candidates.begin(), record.z_candidates.end());
    m.keep_z = !m.z.empty();
    // And its candidates' row with its candidate_iteration.
    m.raw_bytes[RunFileCap::kRows] = RunFileCap::raw_row_bytes(record);
    if (m.keep_z)
      m.raw_bytes[RunFileCap::kCandidates] =
          RunFileCap::raw_candidate_bytes(std::max<std::size_t>(m.z.size(), candidates_));
    m.record.z_candidates = {};
    m.columns.assign(record.columns.begin(), record.columns.end());
    m.record.columns = {};
    push(std::move(m));
  }
  // Its rows of /references, priced by the chunks they are the first to reach.
  const RunFileCap::Snapshot shape{static_cast<std::int64_t>(reference.instances.size()), reference_row_bytes_,
                                   static_cast<double>(image_width_) * image_height_};
  const double snapshot = cap_.snapshot_bytes(shape);
  if (record.accepted && track_.pattern_every > 0 &&
      (last_snapshot_ < 0 || record.iteration - last_snapshot_ >= track_.pattern_every) &&
      cap_.keep_snapshot(record, shape)) {
    last_snapshot_ = record.iteration;
    Message s;
    s.raw_bytes[RunFileCap::kSnapshots] = snapshot;
    s.kind = Message::Snapshot;
    s.iteration = record.iteration;
    s.instances = reference.instances;
    push(std::move(s));
  }
  return Action::Continue;
}

void Hdf5Recorder::end(const RunSummary& summary, const Pattern& best) {
  Message m;
  m.kind = Message::Final;
  m.instances = best.instances;
  push(std::move(m));
  finish(stop_reason_is_done(summary.reason) ? "done" : "stopped", stop_reason_name(summary.reason), &summary);
}

void Hdf5Recorder::on_stage(std::int32_t stage, std::int64_t first_iteration) {
  if (stage < 0 || static_cast<std::size_t>(stage) >= layout_.stages.size())
    throw std::logic_error("run file: stage " + std::to_string(stage) + " was not declared");
  Message m;
  m.kind = Message::Stage;
  m.stage = stage;
  m.iteration = first_iteration;
  push(std::move(m));
}

void Hdf5Recorder::on_log(std::int32_t stage, int log, std::span<const double> values) {
  if (stage < 0 || static_cast<std::size_t>(stage) >= layout_.stages.size() || log < 0 ||
      static_cast<std::size_t>(log) >= layout_.stages[stage].logs.size() ||
      values.size() % std::max<std::size_t>(1, layout_.stages[stage].logs[log].columns.size()) != 0)
    throw std::logic_error("run file: log " + std::to_string(log) + " of stage " + std::to_string(stage) +
                           " was not declared or has a partial row");
  if (values.empty() || layout_.stages[stage].logs[log].columns.empty()) return;
  Message m;
  m.kind = Message::Log;
  m.stage = stage;
  m.log = log;
  m.columns.assign(values.begin(), values.end());
  push(std::move(m));
}

void Hdf5Recorder::fail(const std::string& why) { finish("failed", why, nullptr); }

void Hdf5Recorder::finish(const std::string& status, const std::string& reason, const RunSummary* summary) {
  if (finished_) return;
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  writer_.join();
  if (writer_error_) {
    std::string error;
    try {
      std::rethrow_exception(writer_error_);
    } catch (const std::exception& e) {
      error = e.what();
    }
    // At once, without reopening: on a full disk or past a size limit nothing more can be
    // written, so the status stays "running", like a killed run's, over every row up to the
    // last good flush.
    fail_output(path_.string(), error);
  }
  Handle fapl = h5::latest_format_access();
  // Reopened a few times before giving up: a run once failed here, rarely and not reproducibly
  // (about one run in a hundred of a busy sweep); the message now carries HDF5's own reason.
  hid_t reopened = H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl);
  for (int attempt = 0; reopened < 0 && attempt < 20; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reopened = H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl);
  }
  Handle file(check(reopened, "reopen the run file to close it"), H5Fclose);
  {
    Handle base(check(H5Gopen2(file, prefix_.empty() ? "/" : prefix_.c_str(), H5P_DEFAULT), "open the run group"),
                H5Gclose);
    h5::set_string_attribute(base, "status", status);
    h5::set_string_attribute(base, "stop_reason", reason);
    h5::set_string_attribute(base, "end_time", utc_now_iso8601());
    if (summary) {
      h5::set_int_attribute(base, "iterations", summary->iterations);
      h5::set_int_attribute(base, "evaluations", summary->evaluations);
      h5::set_int_attribute(base, "accepted", summary->accepted);
      h5::set_double_attribute(base, "z_initial", summary->z_initial);
      h5::set_double_attribute(base, "z_final", summary->z_final);
      h5::set_double_attribute(base, "wall_s", summary->wall_s);
    }
  }
  check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the run file");
}

}  // namespace lp
