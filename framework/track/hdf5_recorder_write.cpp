// The run file's writer thread: batches of queued rows appended to the tables made at creation,
// and the flush at least every flush_every_s, so a killed run leaves a file that opens with every
// row older than the last flush.
#include "framework/track/hdf5_recorder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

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
    bool dirty = false, committed_once = false;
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
        const std::uint64_t now =
            h5::reserve_room(file, path_.string(), std::max<std::uint64_t>(std::uint64_t{1} << 20, 4 * growth));
        growth = end ? now - end : 0;
        end = now;
        write_batch(batch);
        dirty = true;
      }
      // The first batch is committed at once: the cap learns the tables' compression from it.
      if (dirty && (closing || !committed_once || Clock::now() - last_flush >= flush_every)) {
        committed_once = true;
        // And room for the flush itself, past what the batches allocated: compressed tables
        // (deflate) place each rewritten chunk anew, so the file can grow by far more than a
        // batch's rows, and a flush that fails midway leaves a file HDF5 calls truncated.
        h5::reserve_room(file, path_.string(), std::uint64_t{1} << 20);
        commit_rows();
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

// Flushed before the count is written and again after: the count on disk never names a row
// whose bytes are not there, in any table, whatever moment a SIGKILL comes.
void Hdf5Recorder::commit_rows() {
  const hid_t f = static_cast<hid_t>(file_);
  write_held(true);
  check_status(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush the run file");
  const std::int64_t committed[2] = {rows_written_, kept_written_};
  {
    Handle d(check(H5Dopen2(f, (prefix_ + "/iterations/committed").c_str(), H5P_DEFAULT), "committed"), H5Dclose);
    h5::write_counter(d, committed);
  }
  check_status(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush the run file");
  haddr_t eoa = 0;
  check_status(H5Fget_eoa(f, &eoa), "read the run file's size");
  cap_.flushed(static_cast<double>(eoa) - base_bytes_, raw_batched_, stored_bytes());
}

// By the datasets each kind of the cap's bytes goes to: the rows of every iteration deflate to
// a quarter, snapshots (uncompressed instances and images) not at all.
RunFileCap::ByKind Hdf5Recorder::stored_bytes() const {
  const hid_t f = static_cast<hid_t>(file_);
  std::vector<std::string> rows = {"iteration", z_name("z_min"), z_name("z_reference"), "wall_s",
                                   "accepted",  "evaluations",   "instances",           "stage"};
  if (std::max(1, candidates_) > 1) rows.push_back(z_name("z_max"));  // else a second name of z_min's table
  rows.insert(rows.end(), layout_.columns.begin(), layout_.columns.end());
  const std::vector<std::string> candidates = {z_name("z_candidates"), "candidate_iteration"};
  std::vector<std::string> snapshots = {"instances", "iteration", "first", "count"};
  if (image_width_ > 0) snapshots.push_back("images");
  auto stored = [&](const std::string& group, const std::vector<std::string>& names) {
    double bytes = 0.0;
    for (const std::string& name : names) {
      const std::string full = prefix_ + group + name;
      Handle d(check(H5Dopen2(f, full.c_str(), H5P_DEFAULT), name.c_str()), H5Dclose);
      bytes += static_cast<double>(H5Dget_storage_size(d));
    }
    return bytes;
  };
  return {stored("/iterations/", rows), stored("/iterations/", candidates), stored("/references/", snapshots)};
}

std::string Hdf5Recorder::z_name(const char* base) const {
  return z_divisor_ > 0.0 ? std::string(base) + "_sum" : base;
}

namespace {

// The integer S with double(S) / divisor == z exactly (the objective's own quotient), or
// kNoZSum for NaN; a z that is no such quotient is the objective's error, not the file's.
std::int64_t exact_z_sum(double z, double divisor) {
  if (std::isnan(z)) return kNoZSum;
  const auto s = static_cast<std::int64_t>(std::nearbyint(z * divisor));
  for (const std::int64_t c : {s, s - 1, s + 1})
    if (static_cast<double>(c) / divisor == z) return c;
  char text[128];
  std::snprintf(text, sizeof text, "run file: z = %.17g is not an integer sum over z_divisor %.17g", z, divisor);
  throw std::logic_error(text);
}

}  // namespace

void Hdf5Recorder::append_z(const char* base, const double* z, std::int64_t rows, std::int64_t columns) {
  const std::string name = prefix_ + "/iterations/" + z_name(base);
  Handle d(check(H5Dopen2(static_cast<hid_t>(file_), name.c_str(), H5P_DEFAULT), base), H5Dclose);
  if (!(z_divisor_ > 0.0)) {
    h5::append_rows(d, H5T_NATIVE_DOUBLE, z, rows, columns);
    return;
  }
  std::vector<std::int64_t> sums(static_cast<std::size_t>(rows * std::max<std::int64_t>(1, columns)));
  for (std::size_t i = 0; i < sums.size(); ++i) sums[i] = exact_z_sum(z[i], z_divisor_);
  h5::append_rows(d, H5T_NATIVE_INT64, sums.data(), rows, columns);
}

namespace {

// Appends the first `n` rows of `v` (`width` values a row) to the table `name` and drops them.
template <class T>
void append_front(hid_t file, const std::string& name, hid_t type, std::vector<T>& v, std::int64_t n,
                  std::int64_t width = 0) {
  Handle d(check(H5Dopen2(file, name.c_str(), H5P_DEFAULT), name.c_str()), H5Dclose);
  h5::append_rows(d, type, v.data(), n, width);
  v.erase(v.begin(), v.begin() + n * std::max<std::int64_t>(1, width));
}

// Whole chunks only, unless `all`: a compressed chunk written in part is rewritten whole, at a
// new place, each time rows are added to it.
std::int64_t rows_to_write(std::int64_t in_file, std::int64_t held, std::int64_t chunk, bool all) {
  return all ? held : std::max<std::int64_t>(0, (in_file + held) / chunk * chunk - in_file);
}

// Seconds rounded to 2^-20 (about a microsecond): the low bits of a clock's double are noise,
// and as zeros the shuffle filter packs them away (3 bytes a row less).
double microsecond_grid(double s) { return std::ldexp(std::nearbyint(std::ldexp(s, 20)), -20); }

}  // namespace

void Hdf5Recorder::write_held(bool all) {
  const hid_t f = static_cast<hid_t>(file_);
  const std::string it = prefix_ + "/iterations/";
  HeldRows& h = held_;
  const std::int64_t n =
      rows_to_write(rows_written_, static_cast<std::int64_t>(h.iteration.size()), kTableChunkRows, all);
  if (n > 0) {
    append_z("z_min", h.zmin.data(), n, 0);
    // One candidate: z_max is z_min (a hard link to its table, made at creation).
    if (std::max(1, candidates_) != 1) append_z("z_max", h.zmax.data(), n, 0);
    append_z("z_reference", h.zref.data(), n, 0);
    for (auto* v : {&h.zmin, &h.zmax, &h.zref}) v->erase(v->begin(), v->begin() + n);
    append_front(f, it + "accepted", H5T_NATIVE_UINT8, h.accepted, n);
    append_front(f, it + "instances", H5T_NATIVE_INT32, h.instances, n);
    append_front(f, it + "evaluations", H5T_NATIVE_INT64, h.evaluations, n);
    append_front(f, it + "iteration", H5T_NATIVE_INT64, h.iteration, n);
    append_front(f, it + "wall_s", H5T_NATIVE_DOUBLE, h.wall, n);
    append_front(f, it + "stage", H5T_NATIVE_INT32, h.stages, n);
    for (std::size_t c = 0; c < layout_.columns.size(); ++c)
      append_front(f, it + layout_.columns[c], H5T_NATIVE_DOUBLE, h.extra[c], n);
    rows_written_ += n;
  }
  const std::int64_t chunk = std::max<std::int64_t>(1, kTableChunkRows / std::max(1, candidates_));
  const std::int64_t c = rows_to_write(kept_written_, static_cast<std::int64_t>(h.kept.size()), chunk, all);
  if (c > 0) {
    append_z("z_candidates", h.zc.data(), c, candidates_);
    h.zc.erase(h.zc.begin(), h.zc.begin() + c * candidates_);
    append_front(f, it + "candidate_iteration", H5T_NATIVE_INT64, h.kept, c);
    kept_written_ += c;
  }
}

void Hdf5Recorder::write_batch(std::deque<Message>& batch) {
  const hid_t f = static_cast<hid_t>(file_);
  auto open = [&](const char* name) {
    const std::string full = prefix_ + name;
    return Handle(check(H5Dopen2(f, full.c_str(), H5P_DEFAULT), name), H5Dclose);
  };
  HeldRows& h = held_;
  const std::size_t ncol = layout_.columns.size();
  h.extra.resize(ncol);
  for (const auto& m : batch) {
    for (std::size_t k = 0; k < RunFileCap::kKinds; ++k) raw_batched_[k] += m.raw_bytes[k];
    if (m.kind != Message::Row) continue;
    const IterationRecord& r = m.record;
    if (std::max(1, candidates_) == 1 && !(r.z_min == r.z_max || (std::isnan(r.z_min) && std::isnan(r.z_max))))
      throw std::logic_error("run file: an iteration of one candidate has z_min != z_max");
    h.stages.push_back(r.stage);
    for (std::size_t c = 0; c < ncol; ++c) h.extra[c].push_back(c < m.columns.size() ? m.columns[c] : h5::kNaN);
    if (m.keep_z) {
      h.zc.insert(h.zc.end(), m.z.begin(), m.z.end());
      h.zc.resize(h.zc.size() + (candidates_ - std::min<std::size_t>(m.z.size(), candidates_)), 0.0);
      h.kept.push_back(r.iteration);
    }
    h.zmin.push_back(r.z_min);
    h.zmax.push_back(r.z_max);
    h.zref.push_back(r.z_reference);
    h.wall.push_back(microsecond_grid(r.wall_s));
    h.accepted.push_back(r.accepted ? 1 : 0);
    h.instances.push_back(r.instances);
    h.evaluations.push_back(r.evaluations);
    h.iteration.push_back(r.iteration);
  }
  write_held(false);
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
