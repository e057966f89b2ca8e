// Looking at a written movie from outside, the way a user's tools see it: ffprobe's report, the order
// of the MP4's top-level boxes, and a frame decoded back by the ffmpeg program (not by our code).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sg::test {

struct ProbedMovie {
  std::string codec_name;      // e.g. "h264"
  std::string pix_fmt;         // e.g. "yuv420p"
  int width = 0, height = 0;   // pixels
  long frames_decoded = 0;     // frames ffprobe decoded (-count_frames), not the header's claim
  double duration_s = 0;       // the container's duration, s
  std::string avg_frame_rate;  // e.g. "30/1"
  std::string color_space;     // the matrix the stream is tagged with, e.g. "bt709"
  std::string color_range;     // "tv" (limited) or "pc" (full)
};

// Runs `ffprobe -count_frames` on the file and parses its JSON; fails the test (and returns what it
// has) when ffprobe is missing or the file has no video stream.
ProbedMovie probe_movie(const std::string& path);

// The four-letter types of the file's top-level MP4 boxes, in file order ("ftyp", "moov", "mdat", …).
std::vector<std::string> top_level_boxes(const std::string& path);

// Frame `index` (0 = first) decoded by ffmpeg to yuv420p and converted here to width · height RGB24
// pixels (top row first) with the BT.709 limited-range formula the stream is tagged with, as a
// player's shader would; ffmpeg's own conversion to RGB rounds saturated colours off by several levels
// and would blur what the test measures. Empty (and a test failure) if ffmpeg fails.
std::vector<std::uint8_t> decode_frame_rgb(const std::string& path, int index, int width, int height);

}  // namespace sg::test
