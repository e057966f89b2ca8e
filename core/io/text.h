// Small text helpers shared by the command line and the writers of reports: printf into a std::string,
// comma lists, and numbers read from a flag or a file with nothing left over.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sg {

// printf's formatting into a string of whatever length it needs.
std::string printf_string(const char* format, ...) __attribute__((format(printf, 1, 2)));

// "a,b,,c" → {"a", "b", "", "c"}; "a," → {"a", ""} (a trailing separator ends an empty item); "" gives none.
std::vector<std::string> split_list(const std::string& list, char separator = ',');

// A finite number and nothing else ("0.5", "1e-3"; not "", "1x", "nan", "inf", "1e999"); false leaves
// `value` unspecified.
bool finite_number(const std::string& text, double& value);

// Decimal digits only, at most `max_digits` of them ("05" is 5, "0x10", "-1" and "1e3" are refused).
bool whole_number(const std::string& text, std::size_t max_digits, std::uint64_t& value);

// Whether `text` holds a control character: C0 (U+0000–U+001F), DEL (U+007F) or C1 (U+0080–U+009F, in
// UTF-8 the bytes C2 80 … C2 9F).
bool has_control_character(const std::string& text);

// `text` with every control character written as an escape (\x1b, \u0085; a newline kept), so
// that a message quoting a user's name or path never sends raw control bytes to a terminal.
std::string printable(const std::string& text);

}  // namespace sg
