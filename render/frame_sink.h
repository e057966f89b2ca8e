// Where rendered frames go: the renderer hands each finished frame to a FrameSink and knows nothing of
// what it does with it (encode a movie, write PNGs, compare with a golden image).
#pragma once

#include <cstddef>
#include <cstdint>

namespace sg::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;

  // The size every pushed frame must have, pixels.
  virtual int width() const = 0;
  virtual int height() const = 0;

  // One frame: height() rows of width() RGBA8 pixels (4 bytes each, alpha ignored by sinks that have no
  // use for it), the top row first, each row `stride_bytes` (≥ 4 · width()) after the previous one.
  // `time_s` is the simulated time the frame shows, s; it must not decrease from one frame to the next.
  // The sink copies what it needs before returning: the caller may reuse `rgba` at once.
  // Throws when the frame is malformed or the sink has failed (a failure found while working on an
  // earlier frame is reported here).
  virtual void push(const std::uint8_t* rgba, std::size_t stride_bytes, double time_s) = 0;

  // Completes the output (every frame pushed is in it) and reports any failure. Call once, after the
  // last push().
  virtual void finish() = 0;
};

}  // namespace sg::render
