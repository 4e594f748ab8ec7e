#include "render/video.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <filesystem>

#include "core/io/output_file.h"

namespace camx::render {

namespace {

std::string av_message(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

struct VideoWriter::Av {
  std::string path, tmp;
  int width = 0, height = 0;
  int64_t frames = 0;
  bool closed = false;
  AVFormatContext* fmt = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;

  ~Av() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (fmt) {
      if (fmt->pb) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    if (!closed && !tmp.empty()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
    }
  }

  // sends a frame (or, with null, the end) and writes every packet the encoder returns
  Status encode(AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) return Error{"video " + path + ": encoding failed: " + av_message(rc)};
    while ((rc = avcodec_receive_packet(codec, packet)) == 0) {
      // every frame lasts one tick; without it the MP4 edit list cuts the last frame
      packet->duration = 1;
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(fmt, packet);
      if (rc < 0) return Error{"video " + path + ": cannot write: " + av_message(rc)};
    }
    if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF)
      return Error{"video " + path + ": encoding failed: " + av_message(rc)};
    return Ok{};
  }
};

Result<std::unique_ptr<VideoWriter>> VideoWriter::open(const std::string& path, int width,
                                                       int height, int fps) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    return Error{"video " + path + ": width and height must be positive and even, got " +
                 std::to_string(width) + "x" + std::to_string(height)};
  if (fps < 1 || fps > 240)
    return Error{"video " + path + ": fps must be in [1, 240], got " + std::to_string(fps)};
  std::unique_ptr<VideoWriter> w(new VideoWriter());
  w->av_ = std::make_unique<Av>();
  Av& a = *w->av_;
  a.path = path;
  a.tmp = path + ".tmp";
  a.width = width;
  a.height = height;
  av_log_set_level(AV_LOG_ERROR);
  int rc = avformat_alloc_output_context2(&a.fmt, nullptr, "mp4", a.tmp.c_str());
  if (rc < 0 || !a.fmt) return Error{"video " + path + ": no MP4 muxer: " + av_message(rc)};
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (!codec) return Error{"video " + path + ": this FFmpeg has no H.264 encoder"};
  a.stream = avformat_new_stream(a.fmt, nullptr);
  a.codec = avcodec_alloc_context3(codec);
  if (!a.stream || !a.codec) return Error{"video " + path + ": out of memory"};
  a.codec->width = width;
  a.codec->height = height;
  a.codec->time_base = AVRational{1, fps};
  a.codec->framerate = AVRational{fps, 1};
  a.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  a.codec->gop_size = 2 * fps;
  a.codec->colorspace = AVCOL_SPC_BT709;
  a.codec->color_primaries = AVCOL_PRI_BT709;
  a.codec->color_trc = AVCOL_TRC_BT709;
  a.codec->color_range = AVCOL_RANGE_MPEG;
  if (a.fmt->oformat->flags & AVFMT_GLOBALHEADER) a.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* opts = nullptr;
  av_dict_set(&opts, "preset", "veryfast", 0);
  av_dict_set(&opts, "crf", "20", 0);
  rc = avcodec_open2(a.codec, codec, &opts);
  av_dict_free(&opts);
  if (rc < 0) return Error{"video " + path + ": cannot open the H.264 encoder: " + av_message(rc)};
  avcodec_parameters_from_context(a.stream->codecpar, a.codec);
  a.stream->time_base = a.codec->time_base;
  rc = avio_open(&a.fmt->pb, a.tmp.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) return Error{"video " + path + ": cannot create " + a.tmp + ": " + av_message(rc)};
  AVDictionary* mux = nullptr;
  av_dict_set(&mux, "movflags", "+faststart", 0);
  rc = avformat_write_header(a.fmt, &mux);
  av_dict_free(&mux);
  if (rc < 0) return Error{"video " + path + ": cannot write the header: " + av_message(rc)};
  a.frame = av_frame_alloc();
  a.packet = av_packet_alloc();
  if (!a.frame || !a.packet) return Error{"video " + path + ": out of memory"};
  a.frame->format = AV_PIX_FMT_YUV420P;
  a.frame->width = width;
  a.frame->height = height;
  if (av_frame_get_buffer(a.frame, 0) < 0) return Error{"video " + path + ": out of memory"};
  a.sws = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
                         SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!a.sws) return Error{"video " + path + ": no RGBA to yuv420p conversion"};
  // BT.709 coefficients, limited range, as the stream is tagged
  const int* coef = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(a.sws, coef, 1, coef, 0, 0, 1 << 16, 1 << 16);
  return w;
}

VideoWriter::~VideoWriter() = default;
int64_t VideoWriter::frames() const { return av_->frames; }

Status VideoWriter::add(const Image& img) {
  Av& a = *av_;
  if (a.closed) return Error{"video " + a.path + ": already closed"};
  if (img.width != a.width || img.height != a.height)
    return Error{"video " + a.path + ": a frame of " + std::to_string(img.width) + "x" +
                 std::to_string(img.height) + " in a video of " + std::to_string(a.width) + "x" +
                 std::to_string(a.height)};
  if (av_frame_make_writable(a.frame) < 0) return Error{"video " + a.path + ": out of memory"};
  const uint8_t* src[1] = {img.rgba.data()};
  const int stride[1] = {img.width * 4};
  sws_scale(a.sws, src, stride, 0, img.height, a.frame->data, a.frame->linesize);
  a.frame->pts = a.frames++;
  return a.encode(a.frame);
}

Status VideoWriter::close() {
  Av& a = *av_;
  if (a.closed) return Ok{};
  if (Status s = a.encode(nullptr); !s) return s;
  int rc = av_write_trailer(a.fmt);
  if (rc < 0) return Error{"video " + a.path + ": cannot finish the file: " + av_message(rc)};
  rc = avio_closep(&a.fmt->pb);
  if (rc < 0) return Error{"video " + a.path + ": cannot close: " + av_message(rc)};
  if (Status st = publish_file(a.tmp, a.path); !st)
    return Error{"video " + a.path + ": " + st.error().message};
  a.closed = true;
  return Ok{};
}

Result<VideoInfo> probe_video(const std::string& path, int64_t want, Image* out) {
  av_log_set_level(AV_LOG_ERROR);
  AVFormatContext* fmt = nullptr;
  int rc = avformat_open_input(&fmt, path.c_str(), nullptr, nullptr);
  if (rc < 0) return Error{"cannot open video " + path + ": " + av_message(rc)};
  struct Closer {
    AVFormatContext** f;
    AVCodecContext* c = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* pkt = nullptr;
    SwsContext* sws = nullptr;
    ~Closer() {
      sws_freeContext(sws);
      av_packet_free(&pkt);
      av_frame_free(&frame);
      avcodec_free_context(&c);
      avformat_close_input(f);
    }
  } closer{&fmt};
  if ((rc = avformat_find_stream_info(fmt, nullptr)) < 0)
    return Error{"video " + path + ": no stream information: " + av_message(rc)};
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (si < 0) return Error{"video " + path + ": no video stream"};
  const AVStream* st = fmt->streams[si];
  VideoInfo info;
  info.width = st->codecpar->width;
  info.height = st->codecpar->height;
  info.codec = avcodec_get_name(st->codecpar->codec_id);
  const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(st->codecpar->format));
  info.pixel_format = pf ? pf : "unknown";
  info.fps = av_q2d(st->avg_frame_rate);
  const AVCodec* dec = avcodec_find_decoder(st->codecpar->codec_id);
  if (!dec) return Error{"video " + path + ": no decoder for " + info.codec};
  closer.c = avcodec_alloc_context3(dec);
  avcodec_parameters_to_context(closer.c, st->codecpar);
  if ((rc = avcodec_open2(closer.c, dec, nullptr)) < 0)
    return Error{"video " + path + ": cannot open the decoder: " + av_message(rc)};
  closer.frame = av_frame_alloc();
  closer.pkt = av_packet_alloc();
  auto take = [&]() -> Status {
    while ((rc = avcodec_receive_frame(closer.c, closer.frame)) == 0) {
      if (out && info.frames == want) {
        closer.sws = sws_getContext(closer.frame->width, closer.frame->height,
                                    static_cast<AVPixelFormat>(closer.frame->format),
                                    closer.frame->width, closer.frame->height, AV_PIX_FMT_RGBA,
                                    SWS_BILINEAR, nullptr, nullptr, nullptr);
        const int* coef = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(closer.sws, coef, 0, coef, 1, 0, 1 << 16, 1 << 16);
        *out = Image(closer.frame->width, closer.frame->height);
        uint8_t* dst[1] = {out->rgba.data()};
        const int stride[1] = {out->width * 4};
        sws_scale(closer.sws, closer.frame->data, closer.frame->linesize, 0, closer.frame->height,
                  dst, stride);
      }
      ++info.frames;
    }
    if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF)
      return Error{"video " + path + ": decoding failed: " + av_message(rc)};
    return Ok{};
  };
  while (av_read_frame(fmt, closer.pkt) >= 0) {
    if (closer.pkt->stream_index == si) {
      rc = avcodec_send_packet(closer.c, closer.pkt);
      av_packet_unref(closer.pkt);
      if (rc < 0) return Error{"video " + path + ": decoding failed: " + av_message(rc)};
      if (Status s = take(); !s) return s.error();
    } else {
      av_packet_unref(closer.pkt);
    }
  }
  avcodec_send_packet(closer.c, nullptr);
  if (Status s = take(); !s) return s.error();
  if (out && want >= info.frames)
    return Error{"video " + path + " has " + std::to_string(info.frames) + " frames, no frame " +
                 std::to_string(want)};
  return info;
}

}  // namespace camx::render
