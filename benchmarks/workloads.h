#pragma once
// The named workloads the issues' speed targets refer to.
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/change_set.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp::bench {

// W1: a 512x512 guide (soft blobs), 300 instances of the built-in triangle, square and circle,
// each about 32x32 pixels, tilted up to 30 degrees about x and y and turned freely about z.
struct Workload {
  Image guide;
  Pattern pattern;
  ShapeSet shapes;
};
Workload w1();

// 1024 one-instance moves of W1: an instance's centre moved by normal(0, 2) px and its rotation
// by normal(0, 10) degrees; and the pixels each touches (old and new placement), on average.
std::vector<ChangeSet> w1_moves(const Workload& w, double& touched_pixels);

// A frame workload: `count` coloured instances of the given size at width x height.
Workload frames(int width, int height, int count, double scale);

// A smooth grey guide of soft blobs.
Image blob_guide(int width, int height, std::uint64_t seed);

}  // namespace lp::bench
