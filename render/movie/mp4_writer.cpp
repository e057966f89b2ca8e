#include "render/movie/mp4_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/avutil.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

#include <cstdio>
#include <stdexcept>

#include "core/io/atomic_file.h"

namespace sg::render {

namespace {

std::string av_error_text(int av_error) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(av_error, text, sizeof text);
  return text;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "; ") + l;
  return out;
}

}  // namespace

const AVCodec* find_video_encoder(const std::string& name) {
  const AVCodec* codec = avcodec_find_encoder_by_name(name.c_str());
  if (!codec || codec->type != AVMEDIA_TYPE_VIDEO)
    throw std::runtime_error("the video encoder '" + name + "' is not available in this FFmpeg build (FFmpeg " +
                             av_version_info() + "); movies need H.264 through '" + name +
                             "': install a libavcodec built with it (Debian 12: libavcodec59 from the main archive)");
  return codec;
}

Mp4Writer::Mp4Writer(const MovieSettings& settings) : settings_(settings), temp_path_(temp_path_beside(settings.path)) {
  if (const auto problems = settings_.validate(); !problems.empty())
    throw std::invalid_argument("movie '" + settings_.path + "': " + joined(problems));
  // x264 reports its options and statistics at FFmpeg's default level (info), a screenful per movie in
  // the middle of a run's progress output; keep warnings and errors unless the program chose a level.
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);
  try {
    open_encoder(find_video_encoder("libx264"));
    open_file();
  } catch (...) {
    release();
    throw;
  }
}

Mp4Writer::~Mp4Writer() { release(); }

void Mp4Writer::fail(const std::string& what, int av_error) {
  release();
  throw std::runtime_error("movie '" + settings_.path + "': " + what + ": " + av_error_text(av_error));
}

// [SECTION] set-up -----------------------------------------------------------------------------------

void Mp4Writer::open_encoder(const AVCodec* codec) {
  codec_ = avcodec_alloc_context3(codec);
  if (!codec_) fail("cannot allocate the H.264 encoder", AVERROR(ENOMEM));
  codec_->width = settings_.width;
  codec_->height = settings_.height;
  codec_->pix_fmt = AV_PIX_FMT_YUV420P;
  codec_->time_base = AVRational{1, settings_.fps};
  codec_->framerate = AVRational{settings_.fps, 1};
  codec_->gop_size = 2 * settings_.fps;  // a keyframe every 2 s: seeking in a player stays quick
  codec_->thread_count = settings_.threads;
  // The colours as rendered: BT.709 coefficients, limited range, said in the stream so that players and
  // ffmpeg convert back with the same matrix (the conversion below uses it too).
  codec_->color_range = AVCOL_RANGE_MPEG;
  codec_->colorspace = AVCOL_SPC_BT709;
  codec_->color_primaries = AVCOL_PRI_BT709;
  codec_->color_trc = AVCOL_TRC_BT709;
  codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;  // MP4 keeps SPS/PPS in the avcC box, not in the stream

  AVDictionary* options = nullptr;
  av_dict_set(&options, "preset", settings_.preset.c_str(), 0);
  av_dict_set(&options, "crf", std::to_string(settings_.crf).c_str(), 0);
  const int opened = avcodec_open2(codec_, codec, &options);
  av_dict_free(&options);
  if (opened < 0) fail("cannot open the H.264 encoder libx264", opened);

  frame_ = av_frame_alloc();
  packet_ = av_packet_alloc();
  if (!frame_ || !packet_) fail("cannot allocate frame buffers", AVERROR(ENOMEM));
  frame_->format = AV_PIX_FMT_YUV420P;
  frame_->width = settings_.width;
  frame_->height = settings_.height;
  frame_->color_range = codec_->color_range;
  frame_->colorspace = codec_->colorspace;
  frame_->color_primaries = codec_->color_primaries;
  frame_->color_trc = codec_->color_trc;
  if (const int r = av_frame_get_buffer(frame_, 0); r < 0) fail("cannot allocate a yuv420p frame", r);

  // RGBA (full range) → yuv420p (limited range), same size. Bilinear averages the 2×2 chroma block;
  // accurate rounding keeps flat colours within one level.
  to_yuv_ = sws_getContext(settings_.width, settings_.height, AV_PIX_FMT_RGBA, settings_.width, settings_.height,
                           AV_PIX_FMT_YUV420P, SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
  if (!to_yuv_) fail("cannot set up the RGBA to yuv420p conversion", AVERROR(EINVAL));
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  sws_setColorspaceDetails(to_yuv_, bt709, /*src full range*/ 1, bt709, /*dst full range*/ 0, 0, 1 << 16, 1 << 16);
}

void Mp4Writer::open_file() {
  // The format is named, not guessed: the temporary file's name does not end in .mp4.
  int r = avformat_alloc_output_context2(&format_, nullptr, "mp4", temp_path_.c_str());
  if (r < 0 || !format_) fail("cannot set up the MP4 muxer", r < 0 ? r : AVERROR(ENOMEM));
  stream_ = avformat_new_stream(format_, nullptr);
  if (!stream_) fail("cannot add the video stream", AVERROR(ENOMEM));
  stream_->time_base = codec_->time_base;
  stream_->avg_frame_rate = codec_->framerate;
  if ((r = avcodec_parameters_from_context(stream_->codecpar, codec_)) < 0) fail("cannot describe the video stream", r);

  if ((r = avio_open(&format_->pb, temp_path_.c_str(), AVIO_FLAG_WRITE)) < 0)
    fail("cannot create the temporary file '" + temp_path_ + "'", r);
  file_open_ = true;
  temp_created_ = true;

  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  r = avformat_write_header(format_, &options);
  const bool unused_option = av_dict_count(options) > 0;
  av_dict_free(&options);
  if (r < 0) fail("cannot write the MP4 header", r);
  if (unused_option) fail("the MP4 muxer did not accept movflags=+faststart", AVERROR(EINVAL));
}

// [SECTION] frames -----------------------------------------------------------------------------------

void Mp4Writer::write_frame(const std::uint8_t* rgba, std::size_t stride_bytes) {
  if (finished_ || !codec_) throw std::logic_error("movie '" + settings_.path + "': frame written after finish or failure");
  // The encoder may still hold a reference to the previous frame's buffers (lookahead).
  if (const int r = av_frame_make_writable(frame_); r < 0) fail("cannot get a writable frame", r);
  const std::uint8_t* const src[1] = {rgba};
  const int src_stride[1] = {static_cast<int>(stride_bytes)};
  sws_scale(to_yuv_, src, src_stride, 0, settings_.height, frame_->data, frame_->linesize);
  frame_->pts = frames_written_;
  encode(frame_);
  ++frames_written_;
}

void Mp4Writer::encode(AVFrame* frame) {
  int r = avcodec_send_frame(codec_, frame);
  if (r < 0) fail("H.264 encoding failed", r);
  for (;;) {
    r = avcodec_receive_packet(codec_, packet_);
    if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
    if (r < 0) fail("H.264 encoding failed", r);
    packet_->duration = 1;  // one tick of 1/fps, said rather than left to the muxer to guess for the last frame
    av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    r = av_interleaved_write_frame(format_, packet_);  // takes the packet's data, leaves it blank
    if (r < 0) fail("cannot write to '" + temp_path_ + "'", r);
  }
}

void Mp4Writer::finish() {
  if (finished_ || !codec_) throw std::logic_error("movie '" + settings_.path + "': finish() called twice or after a failure");
  encode(nullptr);  // the frames x264 still holds for its lookahead
  int r = av_write_trailer(format_);
  if (r < 0) fail("cannot write the MP4 index", r);
  r = avio_closep(&format_->pb);
  file_open_ = false;
  if (r < 0) fail("cannot close '" + temp_path_ + "'", r);
  finished_ = true;  // the temporary file is complete: release() must not remove it before the rename
  release();
  rename_onto(temp_path_, settings_.path);  // removes the temporary file itself if the rename fails
}

void Mp4Writer::release() noexcept {
  if (file_open_ && format_) avio_closep(&format_->pb);
  file_open_ = false;
  if (temp_created_ && !finished_) std::remove(temp_path_.c_str());
  temp_created_ = false;
  if (format_) avformat_free_context(format_);
  format_ = nullptr;
  stream_ = nullptr;
  avcodec_free_context(&codec_);
  av_frame_free(&frame_);
  av_packet_free(&packet_);
  sws_freeContext(to_yuv_);
  to_yuv_ = nullptr;
}

}  // namespace sg::render
