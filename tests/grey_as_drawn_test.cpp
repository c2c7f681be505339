// A dark grey an artist drew reads as light under the default objective, end to end: local_search
// on density's defaults lights a strip of 25/255 (the bundled foliage plan's) at about its grey and
// leaves the black beside it dark. Under the former grey bounds, (0.1, 0.9), the strip was scored
// as black and left empty (coverage 0 in every default run of the foliage plan).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "framework/objective/objective_registry.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/shape_loader.h"
#include "strategies/local_search/local_search.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

double coverage(const std::vector<std::uint8_t>& mask, int w, int x0, int x1, int y0, int y1) {
  std::int64_t lit = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) lit += mask[static_cast<std::size_t>(y) * w + x] != 0;
  return static_cast<double>(lit) / (static_cast<double>(x1 - x0) * (y1 - y0));
}

TEST(GreyAsDrawn, ADarkGreyStripIsLitAtItsGreyAndTheBlackBesideItStaysDark) {
  const int w = 128, h = 48;
  const float dark = 25.0f / 255.0f;
  Image guide(w, h, 1, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w / 2; ++x) guide.at(x, y) = dark;
  const ShapeSet shapes = load_shapes({"builtin:triangle", "builtin:square", "builtin:circle"});
  const auto objective = make_objective(ObjectiveConfig{}, guide, shapes);  // the default, density
  LocalSearch ls(LocalSearch::Options::from_json(Json::object(), "t", "/strategy"));
  Budget b;
  b.max_iterations = 2000;
  Pattern p = test::empty_frame(w, h);
  ls.run(Problem{*objective, guide, shapes, 1}, p, b, {});
  RasterScratch scratch;
  const std::vector<std::uint8_t> mask = render_mask(p, shapes, scratch);
  // Away from the strip's edge by more than the blur's reach (3 sigma = 9 px).
  EXPECT_NEAR(coverage(mask, w, 10, w / 2 - 10, 0, h), dark, 0.04);
  EXPECT_LT(coverage(mask, w, w / 2 + 10, w - 10, 0, h), 0.01);
}

}  // namespace
}  // namespace lp
