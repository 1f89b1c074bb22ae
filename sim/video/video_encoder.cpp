#include "video/video_encoder.hpp"

#include <cstdio>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace hexplorer::video {
namespace {

std::string av_error(int err) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(err, buf, sizeof buf);
  return buf;
}

}  // namespace

struct VideoEncoder::Impl {
  std::string path, partial;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* pkt = nullptr;
  SwsContext* sws = nullptr;
  int width = 0, height = 0;
  long frames = 0;
  bool header_written = false;
  std::string encoder;

  void release() {
    if (sws) sws_freeContext(sws);
    sws = nullptr;
    if (frame) av_frame_free(&frame);
    if (pkt) av_packet_free(&pkt);
    if (enc) avcodec_free_context(&enc);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    fmt = nullptr;
    stream = nullptr;
    header_written = false;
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
};

VideoEncoder::VideoEncoder() : impl_(std::make_unique<Impl>()) {}

VideoEncoder::~VideoEncoder() {
  if (impl_->fmt) {
    impl_->release();
    std::remove(impl_->partial.c_str());
  }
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
    std::remove(d.partial.c_str());
    return false;
  };
  if (d.fmt) return bad("video encoder already open");
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    return bad("video size must be positive and even (H.264 4:2:0), got " + std::to_string(width) + "x" +
               std::to_string(height));
  if (fps <= 0 || fps > 1000) return bad("fps out of range (1..1000)");
  d.path = path;
  d.partial = path + ".partial";
  d.width = width;
  d.height = height;
  d.frames = 0;
  av_log_set_level(AV_LOG_ERROR);  // x264's banner and statistics are info-level
  int ret = avformat_alloc_output_context2(&d.fmt, nullptr, "mp4", d.partial.c_str());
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
  if (d.fmt->oformat->flags & AVFMT_GLOBALHEADER) d.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (d.encoder == "libx264") {
    av_opt_set(d.enc->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(d.enc->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
  }
  ret = avcodec_open2(d.enc, codec, nullptr);
  if (ret < 0) return bad("avcodec_open2: " + av_error(ret));
  ret = avcodec_parameters_from_context(d.stream->codecpar, d.enc);
  if (ret < 0) return bad("avcodec_parameters_from_context: " + av_error(ret));
  d.stream->time_base = d.enc->time_base;
  d.stream->avg_frame_rate = d.enc->framerate;
  ret = avio_open(&d.fmt->pb, d.partial.c_str(), AVIO_FLAG_WRITE);
  if (ret < 0) return bad("cannot open " + d.partial + ": " + av_error(ret));
  ret = avformat_write_header(d.fmt, nullptr);
  if (ret < 0) return bad("avformat_write_header: " + av_error(ret));
  d.header_written = true;
  d.frame = av_frame_alloc();
  d.pkt = av_packet_alloc();
  if (!d.frame || !d.pkt) return bad("out of memory");
  d.frame->format = AV_PIX_FMT_YUV420P;
  d.frame->width = width;
  d.frame->height = height;
  ret = av_frame_get_buffer(d.frame, 0);
  if (ret < 0) return bad("av_frame_get_buffer: " + av_error(ret));
  d.sws = sws_getContext(width, height, AV_PIX_FMT_BGR0, width, height, AV_PIX_FMT_YUV420P, SWS_FAST_BILINEAR,
                         nullptr, nullptr, nullptr);
  if (!d.sws) return bad("sws_getContext failed");
  return true;
}

bool VideoEncoder::write(const render::Image& image, std::string* why) {
  Impl& d = *impl_;
  if (!d.fmt) {
    if (why) *why = "video encoder not open";
    return false;
  }
  if (image.width != d.width || image.height != d.height) {
    if (why) *why = "frame size differs from the video's";
    return false;
  }
  int ret = av_frame_make_writable(d.frame);
  if (ret < 0) {
    if (why) *why = "av_frame_make_writable: " + av_error(ret);
    return false;
  }
  const std::uint8_t* src[4] = {image.bgrx.data(), nullptr, nullptr, nullptr};
  const int src_stride[4] = {image.stride(), 0, 0, 0};
  sws_scale(d.sws, src, src_stride, 0, d.height, d.frame->data, d.frame->linesize);
  d.frame->pts = d.frames;
  if (!d.drain(d.frame, why)) return false;
  ++d.frames;
  return true;
}

bool VideoEncoder::close(std::string* why) {
  Impl& d = *impl_;
  if (!d.fmt) {
    if (why) *why = "video encoder not open";
    return false;
  }
  bool ok = d.drain(nullptr, why);
  if (ok) {
    const int ret = av_write_trailer(d.fmt);
    if (ret < 0) {
      ok = false;
      if (why) *why = "av_write_trailer: " + av_error(ret);
    }
  }
  if (d.fmt->pb) {
    const int ret = avio_closep(&d.fmt->pb);
    if (ok && ret < 0) {
      ok = false;
      if (why) *why = "closing " + d.partial + ": " + av_error(ret);
    }
  }
  d.release();
  if (ok && std::rename(d.partial.c_str(), d.path.c_str()) != 0) {
    ok = false;
    if (why) *why = "cannot rename " + d.partial + " to " + d.path;
  }
  if (!ok) std::remove(d.partial.c_str());
  return ok;
}

}  // namespace hexplorer::video
