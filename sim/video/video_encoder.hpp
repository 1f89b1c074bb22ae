#pragma once
/// \file video_encoder.hpp
/// H.264 in MP4 with FFmpeg's libraries (libavcodec's libx264, libavformat's mp4 muxer,
/// libswscale for BGRX → YUV 4:2:0): no shell-out.  Frames are numbered 0, 1, 2, … in a
/// time base of 1/fps, each lasting one tick; the file is written to `path.partial` and
/// renamed into place by `close()`, so an interrupted run never leaves a file that looks
/// complete.  Output is deterministic for the same frames.
#include <memory>
#include <string>

#include "render/image.hpp"

namespace hexplorer::video {

struct VideoOptions {
  std::string preset = "veryfast";  ///< x264 preset
  int crf = 20;                     ///< x264 constant rate factor (lower: better)
  int keyframe_interval_s = 2;      ///< a keyframe every this many seconds
};

class VideoEncoder {
 public:
  VideoEncoder();
  ~VideoEncoder();  ///< abandons an unclosed file (removes the .partial)
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Opens `path` for width × height (both even) at `fps` frames per second.
  bool open(const std::string& path, int width, int height, int fps, std::string* why,
            const VideoOptions& options = {});
  /// Encodes one frame (the size given to `open`).
  bool write(const render::Image& frame, std::string* why);
  /// Flushes the encoder, writes the trailer and renames the file into place.
  bool close(std::string* why);

  bool is_open() const;
  long frames_written() const;
  /// Name of the encoder in use (e.g. "libx264").
  std::string encoder_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexplorer::video
