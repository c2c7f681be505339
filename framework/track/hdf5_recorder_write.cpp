// The run file's writer thread: batches of queued rows appended to the tables made at creation,
// and the flush at least every flush_every_s, so a killed run leaves a file that opens with every
// row older than the last flush.
#include "framework/track/hdf5_recorder.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "framework/track/hdf5_util.h"

namespace lp {

namespace {

using h5::check;
using h5::check_status;
using h5::Handle;
using Clock = std::chrono::steady_clock;

h5::InstanceRow to_row(const Instance& in) {
  h5::InstanceRow r{};
  r.x = in.x;
  r.y = in.y;
  r.scale = in.scale;
  for (int k = 0; k < 3; ++k) r.rotation[k] = in.rotation[k], r.color[k] = in.color[k];
  r.shape = in.shape;
  r.id = in.id;
  return r;
}

}  // namespace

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
        // And room for the flush itself, past what the batches allocated: compressed tables
        // (deflate) place each rewritten chunk anew, so the file can grow by far more than a
        // batch's rows, and a flush that fails midway leaves a file HDF5 calls truncated.
        h5::reserve_room(file, path_.string(), std::uint64_t{1} << 20);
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
  std::vector<std::int64_t> kept;  // iterations whose candidates are kept
  const std::size_t ncol = layout_.columns.size();
  std::vector<std::vector<double>> extra(ncol);
  for (const auto& m : batch) {
    if (m.kind != Message::Row) continue;
    stages.push_back(m.record.stage);
    for (std::size_t c = 0; c < ncol; ++c) extra[c].push_back(c < m.columns.size() ? m.columns[c] : h5::kNaN);
    if (m.keep_z) {
      zc.insert(zc.end(), m.z.begin(), m.z.end());
      zc.resize(zc.size() + (candidates_ - std::min<std::size_t>(m.z.size(), candidates_)), 0.0);
      kept.push_back(m.record.iteration);
    }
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
    if (!kept.empty()) {
      const auto rows = static_cast<std::int64_t>(kept.size());
      h5::append_rows(open("/iterations/z_candidates"), H5T_NATIVE_DOUBLE, zc.data(), rows, candidates_);
      h5::append_rows(open("/iterations/candidate_iteration"), H5T_NATIVE_INT64, kept.data(), rows, 0);
    }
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
  Handle row_type = h5::instance_row_type(with_ids_);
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

}  // namespace lp
