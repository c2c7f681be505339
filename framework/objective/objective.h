#pragma once
// What a search minimises. Objectives are const and hold no per-call state, so one instance
// serves every thread; per-thread buffers live in Scratch.
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/pattern/pattern.h"
#include "framework/render/raster.h"

namespace lp {

// Per-thread working memory for evaluations: allocated once, reused for every candidate.
struct Scratch {
  RasterScratch raster;
  // "Covered in evaluation number epoch" per pixel. 16 bits: half the memory traffic of 32, for
  // one clear of the buffer every 65,535 evaluations.
  std::vector<std::uint16_t> stamp;
  std::uint16_t epoch = 0;
  struct Span {
    int y, x0, x1;
  };
  std::vector<Span> spans;  // one instance's spans, between rasterizing and summing them
};

class Objective {
 public:
  virtual ~Objective() = default;
  // Lower is better, in [0, 1].
  virtual double evaluate(const Pattern& pattern, Scratch& scratch) const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
};

}  // namespace lp
