#include "hexplorer/render/video_encoder.hpp"

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hexplorer/cli/output_file.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

namespace hexplorer::render {
namespace {

std::string av_error(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

// BT.601 limited range in 8.8 fixed point (the classic integer form; swscale's default
// matrix and range for RGB to YUV 4:2:0).
constexpr int kYr = 66, kYg = 129, kYb = 25;
constexpr int kUr = -38, kUg = -74, kUb = 112;
constexpr int kVr = 112, kVg = -94, kVb = -18;

}  // namespace

void bgrx_to_yuv420p(const std::uint8_t* bgrx, int stride, int width, int height, std::uint8_t* y,
                     int y_stride, std::uint8_t* u, int u_stride, std::uint8_t* v, int v_stride) {
  for (int r = 0; r + 1 < height; r += 2) {
    const std::uint8_t* __restrict p0 = bgrx + static_cast<std::ptrdiff_t>(r) * stride;
    const std::uint8_t* __restrict p1 = p0 + stride;
    std::uint8_t* __restrict y0 = y + static_cast<std::ptrdiff_t>(r) * y_stride;
    std::uint8_t* __restrict y1 = y0 + y_stride;
    std::uint8_t* __restrict ur = u + static_cast<std::ptrdiff_t>(r / 2) * u_stride;
    std::uint8_t* __restrict vr = v + static_cast<std::ptrdiff_t>(r / 2) * v_stride;
    // Luma: a plain loop over the pixels of both rows (GCC vectorizes it).
    for (int c = 0; c < width; ++c) {
      const int b0 = p0[4 * c], g0 = p0[4 * c + 1], r0 = p0[4 * c + 2];
      const int b1 = p1[4 * c], g1 = p1[4 * c + 1], r1 = p1[4 * c + 2];
      y0[c] = static_cast<std::uint8_t>(((kYr * r0 + kYg * g0 + kYb * b0 + 128) >> 8) + 16);
      y1[c] = static_cast<std::uint8_t>(((kYr * r1 + kYg * g1 + kYb * b1 + 128) >> 8) + 16);
    }
    // Chroma from the 2×2 sums (÷ 4 folded into the shift, rounded).
    for (int c = 0; c < width / 2; ++c) {
      const int i = 8 * c;
      const int b = p0[i] + p0[i + 4] + p1[i] + p1[i + 4];
      const int g = p0[i + 1] + p0[i + 5] + p1[i + 1] + p1[i + 5];
      const int rr = p0[i + 2] + p0[i + 6] + p1[i + 2] + p1[i + 6];
      ur[c] = static_cast<std::uint8_t>(((kUr * rr + kUg * g + kUb * b + 512) >> 10) + 128);
      vr[c] = static_cast<std::uint8_t>(((kVr * rr + kVg * g + kVb * b + 512) >> 10) + 128);
    }
  }
}

struct VideoEncoder::Impl {
  cli::OutputFile out;  // where the muxer writes (`url`), put in place by close()
  std::string url;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVPacket* pkt = nullptr;
  int width = 0, height = 0;
  long frames = 0;
  std::string encoder;

  // Converted frames: `free_frames` to fill, `queue` for the encoder (FIFO).  With no
  // worker, one frame is filled and encoded in place.
  std::vector<AVFrame*> all_frames;
  std::vector<AVFrame*> free_frames;
  std::deque<AVFrame*> queue;
  std::thread worker;
  std::mutex mu;
  std::condition_variable cv;
  bool stop = false;        // no more frames: the worker ends once the queue is empty
  bool abandon = false;     // the worker ends now (destructor)
  bool failed = false;      // an encoding error (message in `error`)
  std::string error;

  void release() {
    for (AVFrame*& f : all_frames) av_frame_free(&f);
    all_frames.clear();
    free_frames.clear();
    queue.clear();
    if (pkt) av_packet_free(&pkt);
    if (enc) avcodec_free_context(&enc);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    fmt = nullptr;
    stream = nullptr;
  }

  /// Sends `f` (nullptr: flush) and writes every packet the encoder returns.
  bool drain(const AVFrame* f, std::string* why) {
    int ret = avcodec_send_frame(enc, f);
    if (ret < 0) {
      if (why) *why = "avcodec_send_frame: " + av_error(ret);
      return false;
    }
    for (;;) {
      ret = avcodec_receive_packet(enc, pkt);
      if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return true;
      if (ret < 0) {
        if (why) *why = "avcodec_receive_packet: " + av_error(ret);
        return false;
      }
      // libx264 through FFmpeg 5.1 leaves the duration at 0: one tick of 1/fps.
      pkt->duration = 1;
      av_packet_rescale_ts(pkt, enc->time_base, stream->time_base);
      pkt->stream_index = stream->index;
      ret = av_interleaved_write_frame(fmt, pkt);  // takes the packet's reference
      if (ret < 0) {
        if (why) *why = "av_interleaved_write_frame: " + av_error(ret);
        return false;
      }
    }
  }

  /// The worker: encodes queued frames in order until stopped; after an error it only
  /// returns frames to the pool (so `write()` never waits for a dead encoder).
  void run() {
    std::unique_lock lock(mu);
    for (;;) {
      cv.wait(lock, [&] { return abandon || stop || !queue.empty(); });
      if (abandon || queue.empty()) return;  // (stop with an empty queue: done)
      AVFrame* f = queue.front();
      queue.pop_front();
      const bool skip = failed;
      lock.unlock();
      std::string why;
      const bool ok = skip || drain(f, &why);
      lock.lock();
      if (!ok && !failed) {
        failed = true;
        error = why;
      }
      free_frames.push_back(f);
      cv.notify_all();
    }
  }

  void stop_worker(bool now) {
    if (!worker.joinable()) return;
    {
      std::lock_guard lock(mu);
      (now ? abandon : stop) = true;
    }
    cv.notify_all();
    worker.join();
  }
};

VideoEncoder::VideoEncoder() : impl_(std::make_unique<Impl>()) {}

VideoEncoder::~VideoEncoder() {
  impl_->stop_worker(true);
  if (impl_->fmt) impl_->release();
  impl_->out.abandon();
}

bool VideoEncoder::is_open() const { return impl_->fmt != nullptr; }
long VideoEncoder::frames_written() const { return impl_->frames; }
std::string VideoEncoder::encoder_name() const { return impl_->encoder; }

bool VideoEncoder::open(const std::string& path, int width, int height, int fps, std::string* why,
                        const VideoOptions& options) {
  Impl& d = *impl_;
  const auto bad = [&](const std::string& m) {
    if (why) *why = m;
    d.release();
    d.out.abandon();
    return false;
  };
  if (d.fmt) {
    if (why) *why = "video encoder already open";
    return false;
  }
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    return bad("video size must be positive and even (H.264 4:2:0), got " + std::to_string(width) + "x" +
               std::to_string(height));
  if (fps <= 0 || fps > 1000) return bad("fps out of range (1..1000)");
  if (options.pipeline_depth < 0 || options.pipeline_depth > 16) return bad("pipeline depth out of range (0..16)");
  if (!d.out.open(path, "video", why, /*stream=*/false)) return false;
  // Standard output as FFmpeg's pipe (the path /dev/stdout would be reopened, truncated).
  d.url = d.out.target_path() == "-" ? std::string("pipe:1") : d.out.writing_path();
  d.width = width;
  d.height = height;
  d.frames = 0;
  d.stop = d.abandon = d.failed = false;
  d.error.clear();
  av_log_set_level(AV_LOG_ERROR);  // x264's banner and statistics are info-level
  int ret = avformat_alloc_output_context2(&d.fmt, nullptr, "mp4", d.url.c_str());
  if (ret < 0 || !d.fmt) return bad("avformat_alloc_output_context2: " + av_error(ret));
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!codec) return bad("no H.264 encoder in this libavcodec");
  d.encoder = codec->name;
  d.stream = avformat_new_stream(d.fmt, nullptr);
  if (!d.stream) return bad("avformat_new_stream failed");
  d.enc = avcodec_alloc_context3(codec);
  if (!d.enc) return bad("avcodec_alloc_context3 failed");
  d.enc->width = width;
  d.enc->height = height;
  d.enc->time_base = AVRational{1, fps};
  d.enc->framerate = AVRational{fps, 1};
  d.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  d.enc->gop_size = fps * options.keyframe_interval_s;
  d.enc->max_b_frames = 2;
  d.enc->thread_count = options.threads;
  if (d.fmt->oformat->flags & AVFMT_GLOBALHEADER) d.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (d.encoder == "libx264") {
    av_opt_set(d.enc->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(d.enc->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
    if (!options.x264_params.empty() &&
        (ret = av_opt_set(d.enc->priv_data, "x264-params", options.x264_params.c_str(), 0)) < 0)
      return bad("x264-params \"" + options.x264_params + "\": " + av_error(ret));
  }
  ret = avcodec_open2(d.enc, codec, nullptr);
  if (ret < 0) return bad("avcodec_open2: " + av_error(ret));
  ret = avcodec_parameters_from_context(d.stream->codecpar, d.enc);
  if (ret < 0) return bad("avcodec_parameters_from_context: " + av_error(ret));
  d.stream->time_base = d.enc->time_base;
  d.stream->avg_frame_rate = d.enc->framerate;
  ret = avio_open(&d.fmt->pb, d.url.c_str(), AVIO_FLAG_WRITE);
  if (ret < 0) return bad("cannot open " + d.url + ": " + av_error(ret));
  // The index (moov) before the media (mdat), so a browser plays the file as it streams
  // in: the muxer moves the index to the front when it writes the trailer.  A FIFO, a
  // device or standard output cannot be rewritten: there the index comes first and empty,
  // and each keyframe starts a fragment that indexes itself (fragmented MP4).
  AVDictionary* mux = nullptr;
  av_dict_set(&mux, "movflags", d.out.direct() ? "+frag_keyframe+empty_moov+default_base_moof" : "+faststart", 0);
  ret = avformat_write_header(d.fmt, &mux);
  av_dict_free(&mux);
  if (ret < 0) return bad("avformat_write_header: " + av_error(ret));
  d.pkt = av_packet_alloc();
  if (!d.pkt) return bad("out of memory");
  // The queue's frames, one being encoded and one being filled.
  const int n_frames = options.pipeline_depth > 0 ? options.pipeline_depth + 2 : 1;
  for (int i = 0; i < n_frames; ++i) {
    AVFrame* f = av_frame_alloc();
    if (!f) return bad("out of memory");
    d.all_frames.push_back(f);
    f->format = AV_PIX_FMT_YUV420P;
    f->width = width;
    f->height = height;
    ret = av_frame_get_buffer(f, 0);
    if (ret < 0) return bad("av_frame_get_buffer: " + av_error(ret));
    d.free_frames.push_back(f);
  }
  if (options.pipeline_depth > 0) d.worker = std::thread([&d] { d.run(); });
  return true;
}

bool VideoEncoder::write(const render::Image& image, std::string* why) {
  Impl& d = *impl_;
  const auto bad = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!d.fmt) return bad("video encoder not open");
  if (image.width != d.width || image.height != d.height ||
      image.bgrx.size() < 4 * static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height))
    return bad("frame size differs from the video's");
  const bool threaded = d.worker.joinable();
  AVFrame* f = nullptr;
  {
    std::unique_lock lock(d.mu);
    // A full queue leaves no free frame: wait for the worker (it frees frames even after
    // an error, so this cannot hang while it runs).
    d.cv.wait(lock, [&] { return d.failed || !d.free_frames.empty(); });
    if (d.failed) return bad(d.error);
    f = d.free_frames.back();
    d.free_frames.pop_back();
  }
  // The encoder may still hold a reference to this frame's buffer: writable first.
  const int ret = av_frame_make_writable(f);
  if (ret >= 0)
    bgrx_to_yuv420p(image.bgrx.data(), image.stride(), d.width, d.height, f->data[0], f->linesize[0], f->data[1],
                    f->linesize[1], f->data[2], f->linesize[2]);
  f->pts = d.frames;
  std::string err = ret < 0 ? "av_frame_make_writable: " + av_error(ret) : std::string();
  bool ok = ret >= 0;
  if (ok && threaded) {
    {
      std::lock_guard lock(d.mu);
      d.queue.push_back(f);
    }
    d.cv.notify_all();
    ++d.frames;
    return true;
  }
  if (ok) ok = d.drain(f, &err);
  std::lock_guard lock(d.mu);
  d.free_frames.push_back(f);
  if (!ok) {
    d.failed = true;
    d.error = err;
    return bad(err);
  }
  ++d.frames;
  return true;
}

bool VideoEncoder::close(std::string* why) {
  Impl& d = *impl_;
  if (!d.fmt) {
    if (why) *why = "video encoder not open";
    return false;
  }
  d.stop_worker(false);  // encodes what is queued
  std::string err;
  bool ok = !d.failed;
  if (!ok) err = d.error;
  if (ok) ok = d.drain(nullptr, &err);
  if (ok) {
    const int ret = av_write_trailer(d.fmt);
    if (ret < 0) {
      ok = false;
      err = "av_write_trailer: " + av_error(ret);
    }
  }
  if (d.fmt->pb) {
    const int ret = avio_closep(&d.fmt->pb);
    if (ok && ret < 0) {
      ok = false;
      err = "closing " + d.url + ": " + av_error(ret);
    }
  }
  d.release();
  if (ok) ok = d.out.commit(&err);
  if (!ok) {
    d.out.abandon();
    if (why) *why = err;
  }
  return ok;
}

}  // namespace hexplorer::render
