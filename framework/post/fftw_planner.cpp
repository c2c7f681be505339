#include "framework/post/fftw_planner.h"

namespace lp {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace lp
