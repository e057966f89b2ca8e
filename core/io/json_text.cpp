#include "core/io/json_text.h"

#include <cstdint>
#include <cstdio>

namespace sg {

namespace {
// The length of the valid UTF-8 sequence at text[at], or 0 when the byte there does not start one.
std::size_t utf8_sequence(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(text[i]); };
  const std::uint8_t b = byte(at);
  if (b < 0x80) return 1;
  std::size_t n = 0;
  std::uint32_t code = 0, least = 0;
  if ((b & 0xe0) == 0xc0) n = 2, code = b & 0x1f, least = 0x80;
  else if ((b & 0xf0) == 0xe0) n = 3, code = b & 0x0f, least = 0x800;
  else if ((b & 0xf8) == 0xf0) n = 4, code = b & 0x07, least = 0x10000;
  else return 0;
  if (at + n > text.size()) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    if ((byte(at + i) & 0xc0) != 0x80) return 0;
    code = (code << 6) | (byte(at + i) & 0x3f);
  }
  if (code < least || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return 0;
  return n;
}
}  // namespace

bool is_utf8(std::string_view text) {
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = utf8_sequence(text, at);
    if (n == 0) return false;
    at += n;
  }
  return true;
}

std::string utf8_or_replaced(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = utf8_sequence(text, at);
    if (n == 0) {
      out += "\xef\xbf\xbd";  // U+FFFD
      ++at;
    } else {
      out.append(text, at, n);
      at += n;
    }
  }
  return out;
}

std::string percent_encoded(std::string_view text) {
  std::string out;
  char hex[4];
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    if (b > 0x20 && b < 0x7f && b != '%') {
      out += c;
    } else {
      std::snprintf(hex, sizeof hex, "%%%02X", b);
      out += hex;
    }
  }
  return out;
}

}  // namespace sg
