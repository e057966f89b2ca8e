// H.264 (libx264) in an MP4 file through the FFmpeg libraries, on the calling thread: RGBA frames are
// converted to yuv420p (BT.709, limited range, tagged so players show the colours that were rendered)
// with libswscale, encoded at a constant frame rate (time base 1/fps, frame k has pts k and lasts one
// tick) and muxed with movflags=+faststart, so the index (moov) precedes the data and a browser can
// start playing before the whole file has arrived.
//
// The file is written atomically: everything goes to `<path>.tmp.<pid>` beside the target (the same
// temporary name as core/io/atomic_file.h) and is renamed onto the target only when finish() succeeds.
// Any failure, and destruction without finish(), removes the temporary file; the target is then
// untouched (an older movie there stays as it was).
//
// MovieEncoder (movie_encoder.h) runs this on a background thread; use it directly only where blocking
// the caller for the encode is fine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "render/movie/movie_settings.h"

struct AVCodec;
struct AVCodecContext;
struct AVFormatContext;
struct AVFrame;
struct AVPacket;
struct AVStream;
struct SwsContext;

namespace sg::render {

class Mp4Writer {
 public:
  // Checks the settings (std::invalid_argument listing every problem), finds the H.264 encoder, opens
  // the temporary file and writes the MP4 header. Throws std::runtime_error naming the movie and the
  // reason (a missing folder, no write permission, libx264 missing from libavcodec).
  explicit Mp4Writer(const MovieSettings& settings);
  // Without a successful finish(): closes and removes the temporary file. Never throws.
  ~Mp4Writer();

  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Converts and encodes one frame: height rows of width RGBA8 pixels, top row first, `stride_bytes`
  // apart. Throws std::runtime_error naming the movie when encoding or writing fails (e.g. disk full);
  // the writer is then unusable and its temporary file is gone.
  void write_frame(const std::uint8_t* rgba, std::size_t stride_bytes);

  // Flushes the encoder's delayed frames, writes the trailer (and, for faststart, moves the index to the
  // front) and renames the temporary file onto the target. Throws std::runtime_error on failure, leaving
  // no file behind. Call once.
  void finish();

  const MovieSettings& settings() const { return settings_; }
  const std::string& temp_path() const { return temp_path_; }
  // Frames given to the encoder so far.
  std::int64_t frames_written() const { return frames_written_; }

 private:
  void open_encoder(const AVCodec* codec);
  void open_file();
  // Sends `frame` (nullptr: end of stream) and writes every packet the encoder has ready.
  void encode(AVFrame* frame);
  // Frees every FFmpeg object and, unless finished, removes the temporary file.
  void release() noexcept;
  [[noreturn]] void fail(const std::string& what, int av_error);

  MovieSettings settings_;
  std::string temp_path_;
  AVFormatContext* format_ = nullptr;
  AVCodecContext* codec_ = nullptr;
  AVStream* stream_ = nullptr;  // owned by format_
  AVFrame* frame_ = nullptr;    // the yuv420p frame handed to the encoder
  AVPacket* packet_ = nullptr;
  SwsContext* to_yuv_ = nullptr;
  std::int64_t frames_written_ = 0;
  bool file_open_ = false;     // format_->pb is open
  bool temp_created_ = false;  // the temporary file exists and is ours to remove
  bool finished_ = false;
};

// The libavcodec video encoder called `name` (for the movie: "libx264"). Throws std::runtime_error
// naming it and the libavcodec version when this FFmpeg build lacks it.
const AVCodec* find_video_encoder(const std::string& name);

}  // namespace sg::render
