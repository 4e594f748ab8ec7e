// H.264 MP4 video files (FFmpeg's libavcodec / libavformat / libswscale): yuv420p, BT.709,
// the moov atom first, so browsers play them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/base/result.h"
#include "render/image.h"

namespace camx::render {

class VideoWriter {
 public:
  // Encodes into path + ".tmp" and renames on close(): a killed or failed encode never leaves a
  // half file at path. width and height must be even (yuv420p).
  static Result<std::unique_ptr<VideoWriter>> open(const std::string& path, int width, int height,
                                                   int fps);
  ~VideoWriter();  // without close(): the temporary file is removed
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  Status add(const Image& frame);  // of the writer's size
  Status close();
  int64_t frames() const;

 private:
  VideoWriter() = default;
  struct Av;
  std::unique_ptr<Av> av_;
};

struct VideoInfo {
  int width = 0, height = 0;
  int64_t frames = 0;  // decoded frames
  double fps = 0;
  std::string codec, pixel_format;
};

// Reads a video file back: its stream parameters and frame count (every frame is decoded);
// with frame_out, frame number `frame` (0-based) as RGBA.
Result<VideoInfo> probe_video(const std::string& path, int64_t frame = -1,
                              Image* frame_out = nullptr);

}  // namespace camx::render
