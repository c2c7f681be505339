#include "framework/post/video_writer.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "framework/core/error.h"
#include "framework/core/temporaries.h"
#include "framework/image/colour.h"

extern char** environ;

namespace lp {

namespace fs = std::filesystem;

namespace {
std::string describe_status(int status) {
  return WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                           : "signal " + std::to_string(WTERMSIG(status));
}
}  // namespace

fs::path find_program(const std::string& name) {
  auto runnable = [](const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return runnable(name) ? fs::path(name) : fs::path();
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (runnable(p)) return p;
  }
  return {};
}

std::vector<std::string> ffmpeg_encode_args(const VideoSettings& s, const std::string& output) {
  const int w = s.width + (s.width & 1), h = s.height + (s.height & 1);
  std::ostringstream fps;
  fps.precision(17);
  fps << s.fps;
  std::vector<std::string> a = {"-hide_banner",
                                "-loglevel",
                                "error",
                                "-nostdin",
                                "-y",
                                "-f",
                                "rawvideo",
                                "-pix_fmt",
                                "rgb24",
                                "-s",
                                std::to_string(w) + "x" + std::to_string(h),
                                "-r",
                                fps.str(),
                                "-i",
                                "pipe:0"};
  if (s.format == VideoFormat::Gif) {
    a.insert(a.end(), {"-vf", "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse", "-f", "gif", output});
    return a;
  }
  // swscale's default RGB -> YUV matrix is BT.601, and its fast path rounds coarsely (a colour
  // came back 4 levels off): the BT.709 matrix, exact rounding, and tags that say so.
  a.insert(a.end(), {"-vf",
                     "scale=out_color_matrix=bt709:out_range=tv:flags=accurate_rnd+full_chroma_int,format=yuv420p",
                     "-c:v",
                     "libx264",
                     "-preset",
                     s.preset,
                     "-crf",
                     std::to_string(s.crf),
                     "-pix_fmt",
                     "yuv420p",
                     "-color_primaries",
                     "bt709",
                     "-color_trc",
                     "bt709",
                     "-colorspace",
                     "bt709",
                     "-color_range",
                     "tv",
                     "-movflags",
                     "+faststart",
                     "-f",
                     "mp4",
                     output});
  return a;
}

std::uint64_t video_encoder_bytes(const VideoSettings& s, long long frames) {
  const double pixels = static_cast<double>(s.width + (s.width & 1)) * static_cast<double>(s.height + (s.height & 1));
  const double per_pixel = s.format == VideoFormat::Gif ? 4.0 * static_cast<double>(std::max(frames, 1LL)) : 112.0;
  const double bytes = pixels * per_pixel;
  return bytes >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(bytes);
}

void to_rgb8(const Image& image, std::vector<std::uint8_t>& out) {
  out.resize(image.pixel_count() * 3);
  tbb::parallel_for(0, image.height, [&](int y) {
    const float* src = image.row(y);
    std::uint8_t* dst = out.data() + static_cast<std::size_t>(y) * image.width * 3;
    for (int x = 0; x < image.width; ++x)
      for (int k = 0; k < 3; ++k) {
        dst[x * 3 + k] = linear_to_srgb8(src[static_cast<std::size_t>(x) * image.channels + k]);
      }
  });
}

VideoWriter::VideoWriter(const fs::path& target, const VideoSettings& s) : s_(s), file_(target) {
  const fs::path program = find_program(s.ffmpeg);
  if (program.empty())
    throw InputError("--video: no '" + s.ffmpeg + "' program on PATH (install ffmpeg, or write frames only)");
  out_w_ = s.width + (s.width & 1);
  out_h_ = s.height + (s.height & 1);
  // Tried here, so a folder that cannot hold it (/proc, a read-only mount) is our one line, not
  // ffmpeg's message followed by ours. Removed again: finish() tells an ffmpeg that wrote nothing
  // by the file's absence.
  {
    const int probe = ::open(file_.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (probe < 0) fail_output(file_.target().string(), std::string("cannot write: ") + std::strerror(errno));
    ::close(probe);
    ::unlink(file_.temp_path().c_str());
  }
  // A write to a pipe whose reader died must come back as EPIPE, not kill lightplan.
  std::signal(SIGPIPE, SIG_IGN);

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  // ffmpeg must not inherit our ignored SIGPIPE or a blocked SIGINT mask.
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);

  // As "file:/absolute/path": ffmpeg reads a name starting with '-' as an option and one like
  // "pipe:1" or "http://..." as a protocol; the file protocol with an absolute path is neither.
  std::vector<std::string> args = ffmpeg_encode_args(s, "file:" + fs::absolute(file_.temp_path()).string());
  args.insert(args.begin(), program.string());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = ::posix_spawn(&pid_, program.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(pipe_fds[0]);
  if (rc != 0) {
    ::close(pipe_fds[1]);
    pid_ = -1;
    throw std::runtime_error("cannot start " + program.string() + ": " + std::strerror(rc));
  }
  fd_ = pipe_fds[1];
  child_slot_ = remember_child(pid_);
}

void VideoWriter::reaped() {
  forget_child(child_slot_);
  child_slot_ = -1;
  pid_ = -1;
}

VideoWriter::~VideoWriter() { abandon(); }

void VideoWriter::abandon() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  reaped();
}

void VideoWriter::write(const std::uint8_t* rgb) {
  if (fd_ < 0) throw std::runtime_error("video already finished");
  const std::uint8_t* data = rgb;
  const std::size_t row = static_cast<std::size_t>(s_.width) * 3, out_row = static_cast<std::size_t>(out_w_) * 3;
  if (out_w_ != s_.width || out_h_ != s_.height) {
    // Odd sizes: repeat the last column and row, since yuv420p needs even ones.
    padded_.resize(out_row * out_h_);
    for (int y = 0; y < out_h_; ++y) {
      const std::uint8_t* src = rgb + std::min(y, s_.height - 1) * row;
      std::uint8_t* dst = padded_.data() + y * out_row;
      std::memcpy(dst, src, row);
      if (out_w_ != s_.width) std::memcpy(dst + row, src + row - 3, 3);
    }
    data = padded_.data();
  }
  std::size_t left = out_row * out_h_;
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      if (err == EPIPE) {
        // ffmpeg has gone: collect its status for the message instead of killing it.
        ::close(fd_);
        fd_ = -1;
        int status = 0;
        while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        reaped();
        fail_output(file_.target().string(), "ffmpeg stopped reading frames after " + std::to_string(frames_) + " (" +
                                                 describe_status(status) + "; see its message above)");
      }
      abandon();
      throw std::runtime_error(std::string("writing to ffmpeg: ") + std::strerror(err));
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::finish() {
  if (fd_ < 0) throw std::runtime_error("video already finished");
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waiting for ffmpeg: ") + std::strerror(errno));
  }
  reaped();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail_output(file_.target().string(), "ffmpeg failed (" + describe_status(status) + "; see its message above)");
  std::error_code ec;
  if (!fs::is_regular_file(file_.temp_path(), ec)) fail_output(file_.target().string(), "ffmpeg wrote no file");
  file_.commit();
}

}  // namespace lp
