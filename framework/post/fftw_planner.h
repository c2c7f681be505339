#pragma once
// FFTW's planner (plan creation and destruction, in every precision) shares global state and is
// not thread-safe, while executing an existing plan is. Every module that creates or destroys an
// FFTW plan holds this one mutex, so animations, blurs and tests may build plans from any thread.
#include <mutex>

namespace lp {

std::mutex& fftw_planner_mutex();

}  // namespace lp
