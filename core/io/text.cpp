#include "core/io/text.h"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace sg {

std::string printf_string(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
  va_end(again);
  return out;
}

std::vector<std::string> split_list(const std::string& list, char separator) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, separator)) out.push_back(item);
  // getline drops what follows a last separator: "4d,6d," is three items, the last one empty, so
  // that the callers refuse it rather than take the list as "4d,6d".
  if (!list.empty() && list.back() == separator) out.emplace_back();
  return out;
}

bool finite_number(const std::string& text, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && errno == 0 && std::isfinite(value);
}

bool whole_number(const std::string& text, std::size_t max_digits, std::uint64_t& value) {
  if (text.empty() || text.size() > max_digits || text.find_first_not_of("0123456789") != std::string::npos)
    return false;
  value = std::stoull(text);
  return true;
}

namespace {
// The length of the control character at text[i] (1 for C0 or DEL, 2 for a C1 in UTF-8), or 0.
std::size_t control_at(const std::string& text, std::size_t i) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  if (c < 0x20 || c == 0x7f) return 1;
  if (c == 0xc2 && i + 1 < text.size()) {
    const unsigned char d = static_cast<unsigned char>(text[i + 1]);
    if (d >= 0x80 && d <= 0x9f) return 2;
  }
  return 0;
}
}  // namespace

bool has_control_character(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (control_at(text, i)) return true;
  return false;
}

std::string printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::size_t n = text[i] == '\n' ? 0 : control_at(text, i);
    if (n == 1) out += printf_string("\\x%02x", static_cast<unsigned char>(text[i]));
    else if (n == 2) out += printf_string("\\u%04x", static_cast<unsigned char>(text[++i]));
    else out += text[i];
  }
  return out;
}

}  // namespace sg
