#include "movie_probe.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "support/cli.h"

namespace sg::test {

ProbedMovie probe_movie(const std::string& path) {
  ProbedMovie m;
  const CliResult r = run_shell("ffprobe -v error -count_frames -select_streams v:0 -show_streams -show_format "
                                "-of json '" + path + "'");
  if (r.code != 0) {
    ADD_FAILURE() << "ffprobe failed (exit " << r.code << "; CI installs it with tools/bootstrap.sh): " << r.output;
    return m;
  }
  const nlohmann::json j = nlohmann::json::parse(r.output, nullptr, /*allow_exceptions*/ false);
  if (j.is_discarded() || !j.contains("streams") || j["streams"].empty()) {
    ADD_FAILURE() << "ffprobe found no video stream in " << path << ": " << r.output;
    return m;
  }
  const nlohmann::json& s = j["streams"][0];
  m.codec_name = s.value("codec_name", "");
  m.pix_fmt = s.value("pix_fmt", "");
  m.width = s.value("width", 0);
  m.height = s.value("height", 0);
  m.frames_decoded = std::stol(s.value("nb_read_frames", "0"));
  m.avg_frame_rate = s.value("avg_frame_rate", "");
  m.color_space = s.value("color_space", "");
  m.color_range = s.value("color_range", "");
  m.duration_s = std::stod(j["format"].value("duration", "0"));
  return m;
}

std::vector<std::string> top_level_boxes(const std::string& path) {
  std::vector<std::string> types;
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::uint64_t file_size = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t at = 0;
  // Each box: a 32-bit big-endian size (1: a 64-bit size follows the type; 0: to the end of the file)
  // and a four-letter type.
  while (at + 8 <= file_size) {
    unsigned char head[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(head), 8)) break;
    std::uint64_t size = (std::uint64_t{head[0]} << 24) | (head[1] << 16) | (head[2] << 8) | head[3];
    types.emplace_back(reinterpret_cast<char*>(head + 4), 4);
    if (size == 1) {
      if (!in.read(reinterpret_cast<char*>(head + 8), 8)) break;
      size = 0;
      for (int i = 8; i < 16; ++i) size = (size << 8) | head[i];
    } else if (size == 0) {
      size = file_size - at;
    }
    if (size < 8) break;  // malformed: stop rather than loop
    at += size;
  }
  return types;
}

std::vector<std::uint8_t> decode_frame_rgb(const std::string& path, int index, int width, int height) {
  const std::string out = path + ".frame.yuv";
  const CliResult r = run_shell("ffmpeg -v error -y -i '" + path + "' -vf 'select=eq(n\\," + std::to_string(index) +
                                ")' -vframes 1 -f rawvideo -pix_fmt yuv420p '" + out + "'");
  std::vector<std::uint8_t> rgb;
  if (r.code != 0) {
    ADD_FAILURE() << "ffmpeg could not decode frame " << index << " of " << path << ": " << r.output;
    return rgb;
  }
  const std::string yuv = read_text(out);
  std::remove(out.c_str());
  const std::size_t luma = static_cast<std::size_t>(width) * height, chroma = luma / 4;
  if (yuv.size() != luma + 2 * chroma) {
    ADD_FAILURE() << "ffmpeg decoded " << yuv.size() << " bytes for a " << width << "x" << height << " yuv420p frame";
    return rgb;
  }
  // BT.709, limited range (Y 16–235, Cb/Cr 16–240), each pixel with the chroma of its 2×2 block.
  auto byte = [&](std::size_t i) { return static_cast<double>(static_cast<unsigned char>(yuv[i])); };
  auto clamp = [](double v) { return static_cast<std::uint8_t>(std::lround(std::min(255.0, std::max(0.0, v)))); };
  rgb.resize(luma * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t c = static_cast<std::size_t>(y / 2) * (width / 2) + x / 2;
      const double l = (byte(static_cast<std::size_t>(y) * width + x) - 16) * 255.0 / 219.0;
      const double cb = (byte(luma + c) - 128) * 255.0 / 224.0, cr = (byte(luma + chroma + c) - 128) * 255.0 / 224.0;
      std::uint8_t* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
      p[0] = clamp(l + 1.5748 * cr);
      p[1] = clamp(l - 0.1873 * cb - 0.4681 * cr);
      p[2] = clamp(l + 1.8556 * cb);
    }
  return rgb;
}

}  // namespace sg::test
