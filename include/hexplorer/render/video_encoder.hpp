#pragma once
/// \file video_encoder.hpp
/// H.264 in MP4 with FFmpeg's libraries (libavcodec's libx264, libavformat's mp4 muxer):
/// no shell-out.  Frames are numbered 0, 1, 2, … in a time base of 1/fps, each lasting one
/// tick; the file is written whole or not at all (cli::OutputFile): a regular file through
/// `path.partial`, renamed into place by `close()`, so an interrupted or failed run never
/// leaves a file that looks complete.  The index (moov) precedes the media (mdat), so the
/// file plays while it streams (FFmpeg's faststart: the muxer rewrites the file once in
/// `close()`); a FIFO, a device or "-" (standard output), which cannot be rewritten, gets a
/// fragmented MP4 instead (an empty moov first, then one fragment per keyframe).  Output is
/// deterministic for the same frames and options, pipelined or not.
///
/// `write()` converts the BGRX frame to YUV 4:2:0 (BT.601, limited range, as swscale's
/// default) on the caller's thread; with `pipeline_depth` > 0 the encoding and muxing then
/// run on a worker thread, so the caller may render the next frame meanwhile.  At most
/// `pipeline_depth` converted frames wait for the worker (`write()` blocks while the queue
/// is full).  An error on the worker is returned by the next `write()` or by `close()`.
#include <cstdint>
#include <memory>
#include <string>

#include "hexplorer/render/image.hpp"

namespace hexplorer::render {

struct VideoOptions {
  std::string preset = "superfast";  ///< x264 preset
  int crf = 20;                      ///< x264 constant rate factor (lower: better)
  /// Extra x264 options ("key=value:key=value"), applied after the preset.  The default
  /// restores superfast's one costly omission that pays here: the macroblock tree over a
  /// 10-frame lookahead (≈ 35 % fewer bits at the same PSNR for ≈ 10 % more time).
  std::string x264_params = "mbtree=1:rc-lookahead=10";
  int threads = 0;                   ///< x264 threads (0: x264's choice)
  int keyframe_interval_s = 2;       ///< a keyframe every this many seconds
  int pipeline_depth = 2;            ///< frames queued to the encoder thread (0: none)
};

/// BGRX (top row first, even width and height) to planar YUV 4:2:0, BT.601 limited range;
/// chroma is the mean of each 2×2 block.  Exposed for the tests.
void bgrx_to_yuv420p(const std::uint8_t* bgrx, int stride, int width, int height, std::uint8_t* y,
                     int y_stride, std::uint8_t* u, int u_stride, std::uint8_t* v, int v_stride);

class VideoEncoder {
 public:
  VideoEncoder();
  ~VideoEncoder();  ///< abandons an unclosed file (stops the worker, removes the .partial)
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Opens `path` for width × height (both even) at `fps` frames per second.
  bool open(const std::string& path, int width, int height, int fps, std::string* why,
            const VideoOptions& options = {});
  /// Converts and encodes (or queues) one frame (the size given to `open`).  False with
  /// `why` if the frame is refused or the encoder has failed (then the video is lost:
  /// `close()` removes it).
  bool write(const render::Image& frame, std::string* why);
  /// Encodes what is queued, flushes the encoder, writes the trailer and renames the file
  /// into place.  False with `why` if any frame failed (no file is left then).
  bool close(std::string* why);

  bool is_open() const;
  /// Frames accepted by `write()` (all of them in the file once `close()` succeeds).
  long frames_written() const;
  /// Name of the encoder in use (e.g. "libx264").
  std::string encoder_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexplorer::render
