// density's change scoring (density.h): the flips of the binary render a change makes, blurred
// alone and added to the reference's blurred render.
#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "framework/objective/density.h"
#include "framework/objective/density_state.h"

namespace lp {

namespace {

// The change's runs (change_runs.h) into s.runs; `f` set to its footprint.
template <bool Keep>
void collect_runs(const DensityState& st, const ChangeSet& change, const ShapeSet& shapes, int width, int height,
                  DensityScratch& s, Footprint& f) {
  s.runs.clear();
  for_each_run<Keep>(st.cache, change, shapes, width, height, s, f,
                     [&](int y, int x0, int x1, int d) { s.runs.push_back({y, x0, x1, d}); });
}

// Marks in s.flip (the footprint f, row-major) each pixel whose coverage turns on (+1) or off
// (-1) when s.runs add d to `count`; with Update, count takes the change. Returns whether any
// pixel flips.
template <bool Update, class Count>
bool mark_flips(Count* count, int width, const Footprint& f, DensityScratch& s) {
  const int fw = f.x1 - f.x0;
  s.flip.assign(static_cast<std::size_t>(fw) * (f.y1 - f.y0), 0);
  bool any = false;
  for (const DensityScratch::Run& r : s.runs) {
    Count* c = count + static_cast<std::size_t>(r.y) * width;
    std::int8_t* fl = s.flip.data() + static_cast<std::size_t>(r.y - f.y0) * fw - f.x0;
    for (int x = r.x0; x < r.x1; ++x) {
      const bool before = c[x] > 0, after = c[x] + r.d > 0;
      if constexpr (Update) c[x] += r.d;
      if (before == after) continue;
      fl[x] = after ? 1 : -1;
      any = true;
    }
  }
  return any;
}

}  // namespace

void DensityObjective::blur_flips(DensityScratch& s, const Footprint& f, Footprint& grown) const {
  const int r = static_cast<int>(taps_.size() / 2);
  grown = {std::max(0, f.x0 - r), std::max(0, f.y0 - r), std::min(width_, f.x1 + r), std::min(height_, f.y1 + r)};
  const int fw = f.x1 - f.x0, fh = f.y1 - f.y0;
  if (all_crisp(grown)) {
    // Nothing within the blur's reach is blurred: the flips are the change, over f alone.
    grown = f;
    s.flip_blurred.resize(s.flip.size());
    for (std::size_t i = 0; i < s.flip.size(); ++i) s.flip_blurred[i] = s.flip[i] * static_cast<std::int32_t>(kDensityUnit);
    return;
  }
  const int gw = grown.x1 - grown.x0, gh = grown.y1 - grown.y0;
  const std::int32_t* const k = taps_.data() + r;  // k[i], i in [-r, r]
  // Along rows, scattered from each flip: a flip at x lands on [x - r, x + r] within the frame,
  // which is what blur_rows() gathers for every pixel of the frame.
  s.flip_rows.assign(static_cast<std::size_t>(gw) * fh, 0);
  std::vector<std::uint8_t>& row_has = s.flip_row_has;  // rows of the footprint with a flip
  row_has.assign(static_cast<std::size_t>(fh), 0);
  for (int y = 0; y < fh; ++y) {
    const std::int8_t* fl = s.flip.data() + static_cast<std::size_t>(y) * fw;
    std::int32_t* out = s.flip_rows.data() + static_cast<std::size_t>(y) * gw - grown.x0;
    for (int x = 0; x < fw; ++x) {
      if (fl[x] == 0) continue;
      row_has[static_cast<std::size_t>(y)] = 1;
      const int at = f.x0 + x, lo = std::max(grown.x0, at - r), hi = std::min(grown.x1, at + r + 1);
      for (int t = lo; t < hi; ++t) out[t] += fl[x] * k[t - at];
    }
  }
  // Along columns: row y of the footprint lands on rows [y - r, y + r] within the frame.
  s.flip_blurred.assign(static_cast<std::size_t>(gw) * gh, 0);
  for (int y = 0; y < fh; ++y) {
    if (!row_has[static_cast<std::size_t>(y)]) continue;
    const std::int32_t* in = s.flip_rows.data() + static_cast<std::size_t>(y) * gw;
    const int at = f.y0 + y, lo = std::max(grown.y0, at - r), hi = std::min(grown.y1, at + r + 1);
    for (int t = lo; t < hi; ++t) {
      const std::int32_t kt = k[t - at];
      std::int32_t* out = s.flip_blurred.data() + static_cast<std::size_t>(t - grown.y0) * gw;
      for (int x = 0; x < gw; ++x) out[x] += kt * in[x];
    }
  }
  if (crisp_.empty()) return;
  // Crisp pixels see the flip itself, in full units, and nothing of their neighbours' flips.
  for (int y = grown.y0; y < grown.y1; ++y) {
    const std::uint8_t* c = crisp_.data() + static_cast<std::size_t>(y) * width_;
    std::int32_t* out = s.flip_blurred.data() + static_cast<std::size_t>(y - grown.y0) * gw - grown.x0;
    const bool in_f = y >= f.y0 && y < f.y1;
    const std::int8_t* fl = in_f ? s.flip.data() + static_cast<std::size_t>(y - f.y0) * fw - f.x0 : nullptr;
    for (int x = grown.x0; x < grown.x1; ++x) {
      if (!c[x]) continue;
      out[x] = in_f && x >= f.x0 && x < f.x1 ? fl[x] * static_cast<std::int32_t>(kDensityUnit) : 0;
    }
  }
}

double DensityObjective::evaluate_change(const ReferenceState& state, const Pattern& /*reference*/,
                                         const ChangeSet& change, ObjectiveScratch& scratch, Footprint* touched) const {
  const auto& st = static_cast<const DensityState&>(state);
  auto& s = static_cast<DensityScratch&>(scratch);
  Footprint f, grown;
  collect_runs<false>(st, change, shapes_, width_, height_, s, f);
  if (touched) *touched = {};
  if (f.empty()) return st.z;
  if (!mark_flips<false>(st.count.data(), width_, f, s)) return st.z;
  blur_flips(s, f, grown);
  if (touched) *touched = grown;
  const int gw = grown.x1 - grown.x0;
  std::int64_t delta = 0;
  for (int y = grown.y0; y < grown.y1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width_;
    const std::int32_t* db = s.flip_blurred.data() + static_cast<std::size_t>(y - grown.y0) * gw - grown.x0;
    for (int x = grown.x0; x < grown.x1; ++x) {
      if (db[x] == 0) continue;
      const std::int64_t t = target_[row + x], b = st.blurred[row + x];
      delta += std::abs(t - (b + db[x])) - std::abs(t - b);
    }
  }
  return z_of(st.sum + delta);
}

void DensityObjective::apply_change(ReferenceState& state, const Pattern& /*reference*/, const ChangeSet& change,
                                    ObjectiveScratch& scratch) const {
  auto& st = static_cast<DensityState&>(state);
  auto& s = static_cast<DensityScratch&>(scratch);
  Footprint f, grown;
  collect_runs<true>(st, change, shapes_, width_, height_, s, f);
  if (!f.empty() && mark_flips<true>(st.count.data(), width_, f, s)) {
    blur_flips(s, f, grown);
    const int gw = grown.x1 - grown.x0;
    for (int y = grown.y0; y < grown.y1; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * width_;
      const std::int32_t* db = s.flip_blurred.data() + static_cast<std::size_t>(y - grown.y0) * gw - grown.x0;
      for (int x = grown.x0; x < grown.x1; ++x) {
        if (db[x] == 0) continue;
        const std::int64_t t = target_[row + x], before = st.blurred[row + x], after = before + db[x];
        st.sum += std::abs(t - after) - std::abs(t - before);
        st.blurred[row + x] = static_cast<std::int32_t>(after);
        st.tiles.sum[static_cast<std::size_t>(st.tiles.index(x, y))] -= db[x];
      }
    }
  }
  st.z = z_of(st.sum);
  update_span_cache(st.cache, change, s);
}

}  // namespace lp
