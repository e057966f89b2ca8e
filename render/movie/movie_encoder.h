// The movie a run writes beside the simulation: a FrameSink that copies each pushed frame into a
// bounded queue and encodes it (Mp4Writer: H.264 in MP4, faststart, written atomically) on a
// background thread, so the simulation waits only for the copy.
//
// Queue policy: `settings.queue_frames` frame buffers are allocated once. push() copies into a free one
// and returns; when every buffer is waiting for the encoder, push() blocks until the encoder frees one.
// No frame is ever dropped: a movie of N pushed frames has N frames, and an encoder slower than the
// simulation slows the simulation down (stats() says by how much) rather than lose frames.
//
// Errors: a failure on the encoding thread (disk full, write error) stops encoding, removes the
// temporary file and is rethrown by the next push() and by finish(), on the caller's thread; it is
// never lost. Destroying the encoder without finish() (an exception unwinding the run, a cancelled
// run) stops the thread, drops the queued frames and removes the temporary file: the target path never
// holds a broken movie.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "render/frame_sink.h"
#include "render/movie/movie_settings.h"

namespace sg::render {

class Mp4Writer;

class MovieEncoder final : public FrameSink {
 public:
  // Where the time went, for reports and for checking that the movie does not stall the run.
  struct Stats {
    std::int64_t frames_pushed = 0;   // accepted by push()
    std::int64_t frames_encoded = 0;  // given to the encoder by the background thread
    std::int64_t blocked_pushes = 0;  // push() calls that found the queue full and waited
    double blocked_s = 0;             // wall time push() spent waiting for a free buffer, s
    double copy_s = 0;                // wall time push() spent copying frames into the queue, s
  };

  // Checks the settings (std::invalid_argument listing every problem), opens the encoder and the
  // temporary file on the calling thread (std::runtime_error naming the movie: missing folder, no
  // permission, no libx264), then starts the encoding thread.
  explicit MovieEncoder(const MovieSettings& settings);
  ~MovieEncoder() override;

  MovieEncoder(const MovieEncoder&) = delete;
  MovieEncoder& operator=(const MovieEncoder&) = delete;

  int width() const override { return settings_.width; }
  int height() const override { return settings_.height; }

  // Copies the frame into the queue (see FrameSink::push); frame k of the movie is shown at k / fps s
  // whatever `time_s` says: the caller picks the cadence (e.g. one frame every 1/30 simulated second
  // for a real-time movie at 30 fps). Throws std::invalid_argument for a null frame, a stride below
  // 4 · width or a decreasing time, the encoding thread's error if it failed, std::logic_error after
  // finish().
  void push(const std::uint8_t* rgba, std::size_t stride_bytes, double time_s) override;

  // Waits until every queued frame is encoded, writes the trailer and renames the temporary file onto
  // the target. Throws the encoding thread's error, or the error of the trailer or the rename; the
  // target is then left as it was. Call once.
  void finish() override;

  Stats stats() const;
  const MovieSettings& settings() const { return settings_; }

 private:
  void encode_loop();

  MovieSettings settings_;
  std::unique_ptr<Mp4Writer> writer_;   // used by the encoding thread until it is joined
  std::size_t frame_bytes_ = 0;         // width · height · 4
  std::vector<std::vector<std::uint8_t>> buffers_;  // queue_frames packed RGBA frames

  mutable std::mutex mutex_;            // guards everything below
  std::condition_variable buffer_freed_;
  std::condition_variable frame_queued_;
  std::deque<int> free_buffers_;        // indices into buffers_ the caller may fill
  std::deque<int> queued_frames_;       // indices into buffers_ waiting for the encoder, oldest first
  bool closing_ = false;                // finish(): encode what is queued, then stop
  bool aborting_ = false;               // destructor: stop now
  std::exception_ptr error_;            // the encoding thread's failure
  Stats stats_;
  double last_time_s_ = 0;
  bool finished_ = false;

  std::thread worker_;                  // last: started once everything above exists
};

}  // namespace sg::render
