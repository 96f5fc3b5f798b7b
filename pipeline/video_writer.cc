#include "pipeline/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/common/error.h"
#include "core/common/version.h"

namespace hgpt::pipeline {
namespace {

const AVCodec* FindEncoder(VideoCodec codec) {
  if (codec == VideoCodec::kMpeg4) return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  // libx264 by name: another H.264 encoder (a hardware one) may be listed
  // first under the codec id and need a device this machine lacks.
  const AVCodec* h264 = avcodec_find_encoder_by_name("libx264");
  if (h264 == nullptr) h264 = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (codec == VideoCodec::kH264 || h264 != nullptr) return h264;
  return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof(text));
  return text;
}

}  // namespace

VideoCodec ParseVideoCodec(const std::string& name) {
  if (name == "auto") return VideoCodec::kAuto;
  if (name == "h264") return VideoCodec::kH264;
  if (name == "mpeg4") return VideoCodec::kMpeg4;
  throw std::invalid_argument("unknown video codec '" + name + "' (auto, h264, mpeg4)");
}

const char* VideoCodecName(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::kAuto: return "auto";
    case VideoCodec::kH264: return "h264";
    case VideoCodec::kMpeg4: return "mpeg4";
  }
  return "?";
}

VideoCodec AutoVideoCodec() {
  const AVCodec* c = FindEncoder(VideoCodec::kAuto);
  return c != nullptr && c->id == AV_CODEC_ID_H264 ? VideoCodec::kH264 : VideoCodec::kMpeg4;
}

// The FFmpeg objects of an open file; freed in reverse order of creation.
struct Mp4Writer::Encoder {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  cv::Size coded_size;  // even width and height
  cv::Mat padded;       // the frame padded to coded_size

  ~Encoder() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  // Sends a frame (nullptr: the end) and writes every packet it gives back;
  // the file is flushed after each key frame, when the muxer has just closed
  // the previous fragment. Returns 0 or an FFmpeg error code.
  int Encode(const AVFrame* in) {
    int rc = avcodec_send_frame(codec, in);
    if (rc < 0) return rc;
    while (true) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return 0;
      if (rc < 0) return rc;
      const bool key = (packet->flags & AV_PKT_FLAG_KEY) != 0;
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_write_frame(format, packet);  // takes the packet's data
      if (rc < 0) return rc;
      if (key) avio_flush(format->pb);
      if (format->pb->error < 0) return format->pb->error;
    }
  }
};

Mp4Writer::Mp4Writer(std::string path, double fps, VideoCodec codec, int crf)
    : path_(std::move(path)), fps_(fps), codec_(codec), crf_(crf) {
  if (!(fps_ > 0.0) || !std::isfinite(fps_)) throw InputError(path_, "an MP4 needs a finite frame rate > 0");
  if (crf_ < 0 || crf_ > 51) throw InputError(path_, "the quality (CRF) must be in [0, 51], got " + std::to_string(crf_));
  if (FindEncoder(codec_) == nullptr)
    throw InputError(path_, std::string("this FFmpeg build has no ") + VideoCodecName(codec_) + " encoder");
}

Mp4Writer::~Mp4Writer() {
  try {
    Close();
  } catch (...) {
    // A destructor cannot report; Close() is called explicitly on every path
    // that can (the sinks, the demo).
  }
}

bool Mp4Writer::IsOpen() const { return enc_ != nullptr; }

std::string Mp4Writer::Codec() const {
  const AVCodec* c = enc_ != nullptr ? enc_->codec->codec : FindEncoder(codec_);
  return c != nullptr && c->id == AV_CODEC_ID_H264 ? "h264" : "mpeg4";
}

void Mp4Writer::Fail(const std::string& what, int av_error) {
  enc_.reset();  // closes the file; what was flushed stays playable
  closed_ = true;
  throw InputError(path_, what + (av_error != 0 ? ": " + AvError(av_error) : std::string()));
}

void Mp4Writer::Open(const cv::Size& size) {
  // libx264 prints its settings and statistics at the default level; errors
  // still reach stderr, and every failure is also thrown naming the file.
  if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
  enc_ = std::make_unique<Encoder>();
  Encoder& e = *enc_;
  int rc = avformat_alloc_output_context2(&e.format, nullptr, "mp4", path_.c_str());
  if (rc < 0 || e.format == nullptr) Fail("cannot make an MP4 muxer", rc);
  const AVCodec* codec = FindEncoder(codec_);
  e.codec = avcodec_alloc_context3(codec);
  e.coded_size = cv::Size(size.width + size.width % 2, size.height + size.height % 2);
  e.codec->width = e.coded_size.width;
  e.codec->height = e.coded_size.height;
  e.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  const AVRational rate = av_d2q(fps_, 100000);
  e.codec->time_base = av_inv_q(rate);
  e.codec->framerate = rate;
  // A key frame, hence a fragment, per second (at least every 250 frames).
  e.codec->gop_size = std::max(1, std::min(250, static_cast<int>(std::lround(fps_))));
  e.codec->max_b_frames = 0;  // packets leave the encoder in display order
  if (codec->id == AV_CODEC_ID_H264) {
    // zerolatency: no look-ahead queue, so a killed run loses no more than
    // the fragment being written.
    av_opt_set(e.codec->priv_data, "preset", "veryfast", 0);
    av_opt_set(e.codec->priv_data, "tune", "zerolatency", 0);
    av_opt_set(e.codec->priv_data, "crf", std::to_string(crf_).c_str(), 0);
  } else {
    // 0.4 bits per pixel at CRF 23, doubling every 6 steps down (as x264's
    // rate does).
    const double bits = 0.4 * e.coded_size.area() * fps_ * std::pow(2.0, (kViewCrf - crf_) / 6.0);
    e.codec->bit_rate = std::max<int64_t>(2'000'000, static_cast<int64_t>(bits));
  }
  if ((e.format->oformat->flags & AVFMT_GLOBALHEADER) != 0) e.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  rc = avcodec_open2(e.codec, codec, nullptr);
  if (rc < 0) Fail(std::string("cannot open the ") + codec->name + " encoder", rc);
  e.stream = avformat_new_stream(e.format, nullptr);
  if (e.stream == nullptr) Fail("cannot add the video stream", 0);
  e.stream->time_base = e.codec->time_base;
  e.stream->avg_frame_rate = rate;
  rc = avcodec_parameters_from_context(e.stream->codecpar, e.codec);
  if (rc < 0) Fail("cannot set the stream's parameters", rc);
  rc = avio_open(&e.format->pb, path_.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) Fail("cannot open the video for writing", rc);
  av_dict_set(&e.format->metadata, "comment", ("hgptrack " + BuildVersion()).c_str(), 0);
  AVDictionary* options = nullptr;
  // Fragments that each start on a key frame; an empty index up front.
  av_dict_set(&options, "movflags", "frag_keyframe+empty_moov+default_base_moof", 0);
  rc = avformat_write_header(e.format, &options);
  av_dict_free(&options);
  if (rc < 0) Fail("cannot write the MP4 header", rc);
  avio_flush(e.format->pb);
  if (e.format->pb->error < 0) Fail("cannot write the MP4 header", e.format->pb->error);

  e.frame = av_frame_alloc();
  e.packet = av_packet_alloc();
  if (e.frame == nullptr || e.packet == nullptr) Fail("out of memory", 0);
  e.frame->format = AV_PIX_FMT_YUV420P;
  e.frame->width = e.coded_size.width;
  e.frame->height = e.coded_size.height;
  rc = av_frame_get_buffer(e.frame, 0);
  if (rc < 0) Fail("cannot allocate a frame", rc);
  e.sws = sws_getContext(e.coded_size.width, e.coded_size.height, AV_PIX_FMT_BGR24, e.coded_size.width,
                         e.coded_size.height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (e.sws == nullptr) Fail("cannot make the colour converter", 0);
  size_ = size;
}

void Mp4Writer::Write(const cv::Mat& frame) {
  if (closed_) throw InputError(path_, "the video was closed");
  if (frame.empty() || frame.type() != CV_8UC3)
    throw InputError(path_, "frame " + std::to_string(frames_) + " is not an 8-bit BGR image");
  if (enc_ == nullptr) Open(frame.size());
  if (frame.size() != size_)
    throw InputError(path_, "frame " + std::to_string(frames_) + " is " + std::to_string(frame.cols) + "x" +
                                std::to_string(frame.rows) + ", the video " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height));
  Encoder& e = *enc_;
  const cv::Mat* bgr = &frame;
  if (e.coded_size != size_ || !frame.isContinuous()) {
    cv::copyMakeBorder(frame, e.padded, 0, e.coded_size.height - size_.height, 0, e.coded_size.width - size_.width,
                       cv::BORDER_CONSTANT, cv::Scalar::all(0));
    bgr = &e.padded;
  }
  int rc = av_frame_make_writable(e.frame);
  if (rc < 0) Fail("cannot reuse the frame buffer", rc);
  const uint8_t* src[1] = {bgr->data};
  const int src_stride[1] = {static_cast<int>(bgr->step[0])};
  sws_scale(e.sws, src, src_stride, 0, e.coded_size.height, e.frame->data, e.frame->linesize);
  e.frame->pts = frames_;
  rc = e.Encode(e.frame);
  if (rc < 0) Fail("cannot write frame " + std::to_string(frames_), rc);
  ++frames_;
}

void Mp4Writer::Close() {
  if (closed_) return;
  closed_ = true;
  if (enc_ == nullptr) return;
  int rc = enc_->Encode(nullptr);
  if (rc < 0) Fail("cannot write the last frames", rc);
  rc = av_write_trailer(enc_->format);
  if (rc < 0) Fail("cannot write the MP4 index", rc);
  rc = avio_closep(&enc_->format->pb);
  if (rc < 0) Fail("cannot close the video", rc);
  enc_.reset();
}

}  // namespace hgpt::pipeline
