#include "framework/track/hdf5_recorder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_metadata.h"
#include "lightplan/build_info.h"

namespace lp {

namespace {

using h5::check;
using h5::check_status;
using h5::Handle;
using Clock = std::chrono::steady_clock;

// SWMR needs the 1.10 file format at least.
Handle swmr_access_props() {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "request the SWMR file format");
  return fapl;
}

Handle group(hid_t file, const char* name) {
  return Handle(check(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Gclose);
}

h5::InstanceRow to_row(const Instance& in) {
  h5::InstanceRow r{};
  r.x = in.x;
  r.y = in.y;
  r.scale = in.scale;
  for (int k = 0; k < 3; ++k) r.rotation[k] = in.rotation[k], r.color[k] = in.color[k];
  r.shape = in.shape;
  return r;
}

// Names a strategy may give its extra columns and logs: they become dataset names.
void check_name(const std::string& name, const char* what) {
  static const char* const taken[] = {"z_candidates", "z_min", "z_max", "z_reference", "wall_s", "accepted",
                                      "instances", "evaluations", "stage"};
  bool ok = !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
  for (const char* t : taken) ok = ok && name != t;
  if (!ok) throw std::logic_error(std::string("run file: bad ") + what + " name '" + name + "'");
}

std::string stage_group(std::size_t k) { return "/stages/" + std::to_string(k); }

}  // namespace

void write_run_start_attributes(std::int64_t object, const RunMetadata& meta, int schema_version) {
  const hid_t f = static_cast<hid_t>(object);
  h5::set_string_attribute(f, "schema", kRunSchema);
  h5::set_int_attribute(f, "schema_version", schema_version);
  h5::set_string_attribute(f, "run_id", meta.run_id);
  h5::set_uint_attribute(f, "seed", meta.seed);
  h5::set_string_attribute(f, "config", meta.config_json);
  h5::set_string_attribute(f, "git_commit", build::git_commit);
  h5::set_int_attribute(f, "git_dirty", build::git_dirty);
  h5::set_string_attribute(f, "lightplan_version", build::version);
  h5::set_string_attribute(f, "library_versions", library_versions());
  h5::set_string_attribute(f, "host", meta.host);
  h5::set_int_attribute(f, "threads", meta.threads);
  h5::set_string_attribute(f, "start_time", meta.start_time);
  h5::set_string_attribute(f, "end_time", "");
  h5::set_string_attribute(f, "status", "running");
  h5::set_string_attribute(f, "stop_reason", "");
}

Hdf5Recorder::Hdf5Recorder(const std::filesystem::path& path, const RunMetadata& meta, const TrackOptions& track,
                           const ShapeSet* shapes, const std::string& group_path)
    : path_(path), prefix_(group_path), track_(track), candidates_(meta.candidates), layout_(meta.layout), shapes_(shapes) {
  if (shapes_ && track.reference_images > 0 && track.pattern_every > 0 && meta.width > 0 && meta.height > 0) {
    image_factor_ = std::min(1.0, static_cast<double>(track.reference_images) / std::max(meta.width, meta.height));
    image_width_ = std::max(1, static_cast<int>(std::lround(meta.width * image_factor_)));
    image_height_ = std::max(1, static_cast<int>(std::lround(meta.height * image_factor_)));
  }
  if (layout_.stages.empty()) layout_.stages.push_back({meta.strategy, "", {}});
  for (const auto& c : layout_.columns) check_name(c, "column");
  for (const auto& st : layout_.stages)
    for (const auto& lg : st.logs) {
      check_name(lg.name, "log");
      for (const auto& c : lg.columns) check_name(c, "log column");
    }
  // A file that cannot be created or grown (a full disk, a read-only folder, a size limit) is
  // an output error naming the run file, not an internal one. Whatever was at `path` before
  // (a dangling symbolic link the exclusive create refused) is not ours to remove.
  std::error_code ec;
  const bool was_there = std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found;
  try {
    file_ = create_file(meta);
  } catch (const std::runtime_error& e) {
    if (prefix_.empty() && !was_there) std::filesystem::remove(path, ec);  // a run file that never began holds nothing
    fail_output(path.string(), e.what());
  }
  // The writer thread owns the file from here on; it closes it when the run ends.
  writer_ = std::thread([this] { writer_loop(); });
}

std::int64_t Hdf5Recorder::create_file(const RunMetadata& meta) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle fapl = swmr_access_props();
  Handle file = prefix_.empty()
                    ? Handle(check(H5Fcreate(path_.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl), "create the run file"), H5Fclose)
                    : Handle(check(H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl), "open the layered run file"), H5Fclose);
  // SWMR forbids creating objects once it is on, so a layer's whole tree is made here, after the
  // previous layer's writer closed the file and before this one switches it to SWMR again.
  Handle base;
  if (!prefix_.empty()) {
    const std::string parent = prefix_.substr(0, prefix_.rfind('/'));
    if (!parent.empty() && H5Lexists(file, parent.c_str(), H5P_DEFAULT) <= 0) base = group(file, parent.c_str());
    base = group(file, prefix_.c_str());
  }
  const hid_t f = prefix_.empty() ? static_cast<hid_t>(file) : static_cast<hid_t>(base);
  write_run_start_attributes(f, meta, kFlatRunSchemaVersion);
  if (!meta.layer_name.empty()) h5::set_string_attribute(f, "name", meta.layer_name);
  h5::set_string_attribute(f, "strategy", meta.strategy);
  h5::set_int_attribute(f, "candidates", meta.candidates);
  h5::set_string_attribute(f, "guide_path", meta.guide_path);
  h5::set_string_attribute(f, "guide_sha1", meta.guide_sha1);

  const int K = std::max(1, meta.candidates);
  {
    Handle it = group(f, "iterations");
    h5::create_table(it, "z_candidates", H5T_IEEE_F64LE, K, std::max(1, 16384 / K));
    for (const char* name : {"z_min", "z_max", "z_reference", "wall_s"}) h5::create_table(it, name, H5T_IEEE_F64LE, 0, 1024);
    h5::create_table(it, "accepted", H5T_STD_U8LE, 0, 1024);
    h5::create_table(it, "instances", H5T_STD_I32LE, 0, 1024);
    h5::create_table(it, "evaluations", H5T_STD_I64LE, 0, 1024);
    h5::create_table(it, "stage", H5T_STD_I32LE, 0, 1024);
    for (const auto& c : layout_.columns) h5::create_table(it, c.c_str(), H5T_IEEE_F64LE, 0, 1024);
  }
  {
    Handle sg = group(f, "stages");
    h5::set_int_attribute(sg, "count", static_cast<std::int64_t>(layout_.stages.size()));
    h5::create_table(sg, "first_iteration", H5T_STD_I64LE, 0, 64);
    for (std::size_t k = 0; k < layout_.stages.size(); ++k) {
      const StageSpec& st = layout_.stages[k];
      Handle one = group(f, stage_group(k).c_str() + 1);  // relative to the run group
      h5::set_string_attribute(one, "type", st.type);
      h5::set_string_attribute(one, "options", st.options_json);
      for (const auto& lg : st.logs) {
        Handle lgroup = group(one, lg.name.c_str());
        for (const auto& c : lg.columns) h5::create_table(lgroup, c.c_str(), H5T_IEEE_F64LE, 0, 256);
      }
    }
  }
  Handle rows = h5::instance_row_type();
  Handle packed(check(H5Tcopy(rows), "copy the instance type"), H5Tclose);
  check_status(H5Tpack(packed), "pack the instance type");
  {
    Handle pg = group(f, "pattern");
    h5::set_int_attribute(pg, "width", meta.width);
    h5::set_int_attribute(pg, "height", meta.height);
    h5::set_string_attribute(pg, "shapes", Json(meta.shapes).dump());
    h5::create_table(pg, "final", packed, 0, 1024);
  }
  {
    Handle rg = group(f, "references");
    h5::create_table(rg, "instances", packed, 0, 4096);
    for (const char* name : {"iteration", "first", "count"}) h5::create_table(rg, name, H5T_STD_I64LE, 0, 256);
    if (image_width_ > 0) {
      const hsize_t dims[3] = {0, hsize_t(image_height_), hsize_t(image_width_)};
      const hsize_t max[3] = {H5S_UNLIMITED, dims[1], dims[2]}, chunk[3] = {1, dims[1], dims[2]};
      Handle space(check(H5Screate_simple(3, dims, max), "images space"), H5Sclose);
      Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "images properties"), H5Pclose);
      check_status(H5Pset_chunk(dcpl, 3, chunk), "chunk the images");
      Handle d(check(H5Dcreate2(rg, "images", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "images"), H5Dclose);
    }
  }
  base = Handle();
  check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the new run file");
  check_status(H5Fstart_swmr_write(file), "switch the run file to SWMR writing");
  return file.release();
}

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
  Message m;
  m.kind = Message::Row;
  m.record = record;
  m.z.assign(record.z_candidates.begin(), record.z_candidates.end());
  m.record.z_candidates = {};
  m.columns.assign(record.columns.begin(), record.columns.end());
  m.record.columns = {};
  push(std::move(m));
  if (record.accepted && track_.pattern_every > 0 &&
      (last_snapshot_ < 0 || record.iteration - last_snapshot_ >= track_.pattern_every)) {
    last_snapshot_ = record.iteration;
    Message s;
    s.kind = Message::Snapshot;
    s.iteration = record.iteration;
    s.instances = reference.instances;
    push(std::move(s));
  }
  return Action::Continue;
}

void Hdf5Recorder::writer_loop() {
  h5::silence_errors();
  try {
    Handle file(file_, H5Fclose);
    const auto flush_every = std::chrono::duration<double>(0.5 * track_.flush_every_s);
    auto last_flush = Clock::now();
    bool dirty = false;
    std::uint64_t end = 0, growth = 0;  // the file's allocated end, and its growth over the last batch
    while (true) {
      std::deque<Message> batch;
      bool closing;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, std::chrono::milliseconds(200), [&] { return closing_ || queue_.size() >= 4096; });
        batch.swap(queue_);
        closing = closing_;
      }
      if (!batch.empty()) {
        // Room for this batch and its flush first, with a margin for a batch four times the last.
        const std::uint64_t now = h5::reserve_room(file, path_.string(), std::max<std::uint64_t>(std::uint64_t{1} << 20, 4 * growth));
        growth = end ? now - end : 0;
        end = now;
        write_batch(batch);
        dirty = true;
      }
      if (dirty && (closing || Clock::now() - last_flush >= flush_every)) {
        check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the run file");
        last_flush = Clock::now();
        dirty = false;
      }
      if (closing) break;
    }
  } catch (...) {
    writer_error_ = std::current_exception();
    writer_failed_ = true;
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
}

void Hdf5Recorder::write_batch(std::deque<Message>& batch) {
  const hid_t f = static_cast<hid_t>(file_);
  auto open = [&](const char* name) {
    const std::string full = prefix_ + name;
    return Handle(check(H5Dopen2(f, full.c_str(), H5P_DEFAULT), name), H5Dclose);
  };
  std::vector<double> zc, zmin, zmax, zref, wall;
  std::vector<std::uint8_t> accepted;
  std::vector<std::int32_t> instances;
  std::vector<std::int64_t> evaluations;
  std::vector<std::int32_t> stages;
  const std::size_t ncol = layout_.columns.size();
  std::vector<std::vector<double>> extra(ncol);
  for (const auto& m : batch) {
    if (m.kind != Message::Row) continue;
    stages.push_back(m.record.stage);
    for (std::size_t c = 0; c < ncol; ++c) extra[c].push_back(c < m.columns.size() ? m.columns[c] : h5::kNaN);
    zc.insert(zc.end(), m.z.begin(), m.z.end());
    zc.resize(zc.size() + (candidates_ - std::min<std::size_t>(m.z.size(), candidates_)), 0.0);
    zmin.push_back(m.record.z_min);
    zmax.push_back(m.record.z_max);
    zref.push_back(m.record.z_reference);
    wall.push_back(m.record.wall_s);
    accepted.push_back(m.record.accepted ? 1 : 0);
    instances.push_back(m.record.instances);
    evaluations.push_back(m.record.evaluations);
  }
  const auto n = static_cast<std::int64_t>(zmin.size());
  if (n > 0) {
    h5::append_rows(open("/iterations/z_candidates"), H5T_NATIVE_DOUBLE, zc.data(), n, candidates_);
    h5::append_rows(open("/iterations/z_min"), H5T_NATIVE_DOUBLE, zmin.data(), n, 0);
    h5::append_rows(open("/iterations/z_max"), H5T_NATIVE_DOUBLE, zmax.data(), n, 0);
    h5::append_rows(open("/iterations/z_reference"), H5T_NATIVE_DOUBLE, zref.data(), n, 0);
    h5::append_rows(open("/iterations/accepted"), H5T_NATIVE_UINT8, accepted.data(), n, 0);
    h5::append_rows(open("/iterations/instances"), H5T_NATIVE_INT32, instances.data(), n, 0);
    h5::append_rows(open("/iterations/evaluations"), H5T_NATIVE_INT64, evaluations.data(), n, 0);
    h5::append_rows(open("/iterations/wall_s"), H5T_NATIVE_DOUBLE, wall.data(), n, 0);
    h5::append_rows(open("/iterations/stage"), H5T_NATIVE_INT32, stages.data(), n, 0);
    for (std::size_t c = 0; c < ncol; ++c)
      h5::append_rows(open(("/iterations/" + layout_.columns[c]).c_str()), H5T_NATIVE_DOUBLE, extra[c].data(), n, 0);
  }
  Handle row_type = h5::instance_row_type();
  for (const auto& m : batch) {
    if (m.kind == Message::Row) continue;
    if (m.kind == Message::Stage) {
      h5::append_rows(open("/stages/first_iteration"), H5T_NATIVE_INT64, &m.iteration, 1, 0);
      continue;
    }
    if (m.kind == Message::Log) {
      const LogSpec& lg = layout_.stages[m.stage].logs[m.log];
      const std::size_t cols = lg.columns.size(), rows = m.columns.size() / cols;
      std::vector<double> column(rows);
      for (std::size_t c = 0; c < cols; ++c) {
        for (std::size_t r = 0; r < rows; ++r) column[r] = m.columns[r * cols + c];
        const std::string name = stage_group(m.stage) + "/" + lg.name + "/" + lg.columns[c];
        h5::append_rows(open(name.c_str()), H5T_NATIVE_DOUBLE, column.data(), static_cast<std::int64_t>(rows), 0);
      }
      continue;
    }
    std::vector<h5::InstanceRow> rows;
    rows.reserve(m.instances.size());
    for (const auto& in : m.instances) rows.push_back(to_row(in));
    const auto count = static_cast<std::int64_t>(rows.size());
    if (m.kind == Message::Final) {
      h5::append_rows(open("/pattern/final"), row_type, rows.data(), count, 0);
      continue;
    }
    h5::append_rows(open("/references/instances"), row_type, rows.data(), count, 0);
    h5::append_rows(open("/references/iteration"), H5T_NATIVE_INT64, &m.iteration, 1, 0);
    h5::append_rows(open("/references/first"), H5T_NATIVE_INT64, &snapshot_rows_, 1, 0);
    h5::append_rows(open("/references/count"), H5T_NATIVE_INT64, &count, 1, 0);
    snapshot_rows_ += count;
    if (image_width_ > 0) append_image(f, m.instances);
  }
}

void Hdf5Recorder::append_image(std::int64_t file, const std::vector<Instance>& instances) {
  Pattern small;
  small.width = image_width_;
  small.height = image_height_;
  small.instances = instances;
  for (auto& in : small.instances) in.x *= image_factor_, in.y *= image_factor_, in.scale *= image_factor_;
  Image coverage;
  renderer_.coverage(small, *shapes_, 2, coverage);
  std::vector<std::uint8_t> px(coverage.data.size());
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(coverage.data[i], 0.0f, 1.0f)));
  Handle d(check(H5Dopen2(file, (prefix_ + "/references/images").c_str(), H5P_DEFAULT), "images"), H5Dclose);
  hsize_t dims[3] = {0, 0, 0};
  {
    Handle old_space(check(H5Dget_space(d), "images size"), H5Sclose);
    H5Sget_simple_extent_dims(old_space, dims, nullptr);
  }
  const hsize_t start[3] = {dims[0], 0, 0}, count[3] = {1, dims[1], dims[2]};
  const hsize_t grown[3] = {dims[0] + 1, dims[1], dims[2]};
  check_status(H5Dset_extent(d, grown), "extend the images");
  Handle space(check(H5Dget_space(d), "images size"), H5Sclose);
  check_status(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr), "select an image");
  Handle mem(check(H5Screate_simple(3, count, nullptr), "image space"), H5Sclose);
  check_status(H5Dwrite(d, H5T_NATIVE_UINT8, mem, space, H5P_DEFAULT, px.data()), "append an image");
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
  Handle fapl = swmr_access_props();
  // Reopened a few times before giving up: a run once failed here, rarely and not reproducibly
  // (about one run in a hundred of a busy sweep); the message now carries HDF5's own reason.
  hid_t reopened = H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl);
  for (int attempt = 0; reopened < 0 && attempt < 20; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reopened = H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl);
  }
  Handle file(check(reopened, "reopen the run file to close it"), H5Fclose);
  {
    Handle base(check(H5Gopen2(file, prefix_.empty() ? "/" : prefix_.c_str(), H5P_DEFAULT), "open the run group"), H5Gclose);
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
