#include "render/movie/movie_encoder.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "render/movie/mp4_writer.h"

namespace sg::render {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

MovieEncoder::MovieEncoder(const MovieSettings& settings)
    : settings_(settings), writer_(std::make_unique<Mp4Writer>(settings)) {
  frame_bytes_ = static_cast<std::size_t>(settings_.width) * static_cast<std::size_t>(settings_.height) * 4;
  buffers_.resize(static_cast<std::size_t>(settings_.queue_frames));
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    buffers_[i].resize(frame_bytes_);
    free_buffers_.push_back(static_cast<int>(i));
  }
  worker_ = std::thread([this] { encode_loop(); });
}

MovieEncoder::~MovieEncoder() {
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      aborting_ = true;
    }
    frame_queued_.notify_all();
    worker_.join();
  }
  // writer_ goes now: without a successful finish() it removes its temporary file.
}

void MovieEncoder::push(const std::uint8_t* rgba, std::size_t stride_bytes, double time_s) {
  const std::string movie = "movie '" + settings_.path + "'";
  if (finished_) throw std::logic_error(movie + ": push() after finish()");
  if (!rgba) throw std::invalid_argument(movie + ": push() was given no pixels");
  const std::size_t row_bytes = static_cast<std::size_t>(settings_.width) * 4;
  if (stride_bytes < row_bytes)
    throw std::invalid_argument(movie + ": row stride of " + std::to_string(stride_bytes) + " bytes is less than " +
                                std::to_string(row_bytes) + " (" + std::to_string(settings_.width) + " RGBA pixels)");
  if (!std::isfinite(time_s) || (stats_.frames_pushed > 0 && time_s < last_time_s_))
    throw std::invalid_argument(movie + ": frame time " + std::to_string(time_s) + " s after " +
                                std::to_string(last_time_s_) + " s: frame times must be finite and must not decrease");

  // Take a free buffer, waiting for the encoder if every buffer is queued.
  int buffer = -1;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (error_) std::rethrow_exception(error_);
    if (free_buffers_.empty()) {
      const auto wait_start = std::chrono::steady_clock::now();
      ++stats_.blocked_pushes;
      buffer_freed_.wait(lock, [&] { return !free_buffers_.empty() || error_; });
      stats_.blocked_s += seconds_since(wait_start);
      if (error_) std::rethrow_exception(error_);
    }
    buffer = free_buffers_.front();
    free_buffers_.pop_front();
  }

  // The buffer belongs to this thread until it is queued: copy without the lock.
  const auto copy_start = std::chrono::steady_clock::now();
  std::uint8_t* dst = buffers_[static_cast<std::size_t>(buffer)].data();
  if (stride_bytes == row_bytes) {
    std::memcpy(dst, rgba, frame_bytes_);
  } else {
    for (int row = 0; row < settings_.height; ++row)
      std::memcpy(dst + static_cast<std::size_t>(row) * row_bytes, rgba + static_cast<std::size_t>(row) * stride_bytes,
                  row_bytes);
  }
  const double copy_s = seconds_since(copy_start);

  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_frames_.push_back(buffer);
    ++stats_.frames_pushed;
    stats_.copy_s += copy_s;
    last_time_s_ = time_s;
  }
  frame_queued_.notify_one();
}

void MovieEncoder::encode_loop() {
  for (;;) {
    int buffer = -1;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      frame_queued_.wait(lock, [&] { return !queued_frames_.empty() || closing_ || aborting_; });
      if (aborting_ || queued_frames_.empty()) return;  // aborted, or closing with nothing left
      buffer = queued_frames_.front();
      queued_frames_.pop_front();
    }
    try {
      writer_->write_frame(buffers_[static_cast<std::size_t>(buffer)].data(), static_cast<std::size_t>(settings_.width) * 4);
    } catch (...) {
      // The writer has removed its temporary file. Keep the error for the caller and wake a waiting push().
      {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        queued_frames_.clear();
      }
      buffer_freed_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      free_buffers_.push_back(buffer);
      ++stats_.frames_encoded;
    }
    buffer_freed_.notify_one();
  }
}

void MovieEncoder::finish() {
  if (finished_) throw std::logic_error("movie '" + settings_.path + "': finish() called twice");
  finished_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  frame_queued_.notify_all();
  worker_.join();
  // The encoding thread is gone: the writer is this thread's now.
  if (error_) std::rethrow_exception(error_);
  writer_->finish();
}

MovieEncoder::Stats MovieEncoder::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace sg::render
