#pragma once
// A progress report on stderr: on a terminal one line redrawn at most ten times a second
// ("frame 120/900  58.1 fps  0:13 left"); otherwise a plain line every five seconds, so logs
// stay readable.
#include <chrono>
#include <string>

namespace lp::cli {

class ProgressLine {
 public:
  ProgressLine(std::string what, long long total);
  void update(long long done);
  void finish();  // ends the redrawn line

 private:
  std::string what_;
  long long total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace lp::cli
