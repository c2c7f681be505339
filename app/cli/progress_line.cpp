#include "app/cli/progress_line.h"

#include <unistd.h>

#include <cstdio>

namespace lp::cli {

ProgressLine::ProgressLine(std::string what, long long total)
    : what_(std::move(what)), total_(total), tty_(::isatty(2) != 0), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressLine::update(long long done) {
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (done < total_ && since_last < (tty_ ? 0.1 : 5.0)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const long long left = rate > 0.0 ? static_cast<long long>(static_cast<double>(total_ - done) / rate + 0.5) : 0;
  char line[160];
  std::snprintf(line, sizeof line, "%s %lld/%lld  %.1f fps  %lld:%02lld left", what_.c_str(), done, total_, rate,
                left / 60, left % 60);
  if (tty_) {
    std::fprintf(stderr, "\r%s\033[K", line);
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (tty_ && drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

}  // namespace lp::cli
