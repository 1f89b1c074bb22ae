#pragma once
// An MP4 read back as a player would: its top-level boxes (mp4_boxes.hpp) and every frame
// decoded with libavformat/libavcodec.
#include <string>

#include "mp4_boxes.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

namespace hexplorer::test {

struct DecodedVideo {
  std::string error;  ///< empty when the file opened and every packet was fed to the decoder
  int width = 0, height = 0;
  long packets = 0, frames = 0;
};

/// Opens `path` with libavformat and decodes every frame with libavcodec.
inline DecodedVideo decode_video(const std::string& path) {
  DecodedVideo v;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) {
    v.error = "cannot open " + path;
    return v;
  }
  const int si = avformat_find_stream_info(fmt, nullptr) < 0
                     ? -1
                     : av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const AVCodec* dec = si >= 0 ? avcodec_find_decoder(fmt->streams[si]->codecpar->codec_id) : nullptr;
  AVCodecContext* ctx = dec ? avcodec_alloc_context3(dec) : nullptr;
  if (!ctx || avcodec_parameters_to_context(ctx, fmt->streams[si]->codecpar) < 0 ||
      avcodec_open2(ctx, dec, nullptr) < 0) {
    v.error = "no decodable video stream in " + path;
    avcodec_free_context(&ctx);
    avformat_close_input(&fmt);
    return v;
  }
  v.width = ctx->width;
  v.height = ctx->height;
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  const auto take = [&] {
    while (avcodec_receive_frame(ctx, frame) >= 0) {
      ++v.frames;
      av_frame_unref(frame);
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si) {
      ++v.packets;
      if (avcodec_send_packet(ctx, pkt) < 0) v.error = "a packet the decoder refused";
      take();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(ctx, nullptr);
  take();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&ctx);
  avformat_close_input(&fmt);
  return v;
}

}  // namespace hexplorer::test
