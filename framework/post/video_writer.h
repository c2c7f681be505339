#pragma once
// MP4 (H.264, yuv420p) by piping raw RGB frames into the ffmpeg program. Colour: the frames are
// sRGB display values (to_rgb8 encodes the linear frames), converted to Y'CbCr by ffmpeg with the
// BT.709 matrix into limited ("tv") range, and the stream is tagged so: BT.709 primaries, transfer
// and matrix, tv range (the H.264 VUI and the MP4's colr atom, which ffprobe shows as
// color_primaries, color_transfer, color_space and color_range). ffmpeg is found on PATH
// by us and started with posix_spawn (no shell: paths are never interpreted), in its own process
// group so the artist's Ctrl-C reaches only lightplan, which then ends the stream cleanly.
// The video is written to a temporary name and renamed over the target only when ffmpeg exits 0.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

#include "framework/core/output_file.h"
#include "framework/image/image.h"

namespace lp {

// The first executable `name` in PATH, or empty. `name` containing '/' is checked as given.
std::filesystem::path find_program(const std::string& name);

enum class VideoFormat {
  Mp4,  // H.264, yuv420p, BT.709 (above)
  Gif,  // a 256-colour palette made from the whole clip (ffmpeg's palettegen and paletteuse)
};

struct VideoSettings {
  VideoFormat format = VideoFormat::Mp4;
  int width = 0, height = 0;  // even sizes are required by yuv420p; odd ones are padded by one
  double fps = 30.0;
  std::string preset = "veryfast";
  int crf = 18;
  std::string ffmpeg = "ffmpeg";  // program name looked up on PATH, or a path
};

// The ffmpeg arguments (without the program) that encode raw rgb24 from stdin into `output`.
std::vector<std::string> ffmpeg_encode_args(const VideoSettings& s, const std::string& output);

// What ffmpeg takes to encode `frames` frames of these settings, at its peak (measured on ffmpeg
// 5.1, docs/limits.md): libx264 about 112 bytes a pixel whatever the length (its lookahead);
// the GIF's palette pass keeps every frame, 4 bytes a pixel each. For a budget check before
// ffmpeg is started; saturates instead of overflowing.
std::uint64_t video_encoder_bytes(const VideoSettings& settings, long long frames);

// 8-bit sRGB from a 3-channel linear-light image (clamped to [0, 1], rounded), rows in parallel.
void to_rgb8(const Image& image, std::vector<std::uint8_t>& out);

class VideoWriter {
 public:
  // Throws InputError if ffmpeg is not on PATH, std::runtime_error if it cannot be started.
  VideoWriter(const std::filesystem::path& target, const VideoSettings& settings);
  ~VideoWriter();  // abandons the video (kills ffmpeg, removes the temporary) unless finished
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame of width * height * 3 bytes. Throws OutputError (naming the video) if ffmpeg went away.
  void write(const std::uint8_t* rgb);
  // Closes ffmpeg's input, waits for it, and renames the video into place on exit status 0;
  // throws OutputError (naming the video and ffmpeg's status) otherwise.
  void finish();
  long long frames() const { return frames_; }

 private:
  void abandon();
  void reaped();  // ffmpeg has been waited for: a signal has nothing left to kill
  VideoSettings s_;
  OutputFile file_;
  pid_t pid_ = -1;
  int child_slot_ = -1;  // temporaries.h: a signal kills ffmpeg before removing its temporary
  int fd_ = -1;
  long long frames_ = 0;
  std::vector<std::uint8_t> padded_;
  int out_w_ = 0, out_h_ = 0;
};

}  // namespace lp
