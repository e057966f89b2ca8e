// Text that goes into the JSON files Sandglass writes (summary.json, study.json, beverloo.json, the
// bench's JSON, ...). JSON strings are UTF-8; a path or name is bytes, and need not be UTF-8 (a scene
// file named in Latin-1, `sc\xe9ne.toml`). The rule every writer follows:
//   - a string value is written as valid UTF-8: each byte that is not part of a valid UTF-8 sequence
//     becomes U+FFFD (json_file_text());
//   - a path keeps its exact bytes beside it: put_path() adds "<key>_bytes", the path with every byte
//     outside printable ASCII and every '%' written as %XX (upper-case hex), where the path is not UTF-8.
// So no JSON writer throws on a name, and a script can recover the file's real name.
#pragma once

#include <string>
#include <string_view>

namespace sg {

// True when `text` is valid UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool is_utf8(std::string_view text);

// `text` with each byte outside valid UTF-8 replaced by U+FFFD.
std::string utf8_or_replaced(std::string_view text);

// `text` with every byte below 0x21 or above 0x7e, and '%', written as %XX: the path's bytes, in ASCII.
std::string percent_encoded(std::string_view text);

// The file text of `j` (nlohmann::json or ordered_json), indented by 2, with a final newline. Invalid
// UTF-8 in any string becomes U+FFFD, so this never throws on a name.
template <class Json>
std::string json_file_text(const Json& j) {
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

// j[key] = path, and j[key + "_bytes"] = percent_encoded(path) where the path is not UTF-8.
template <class Json>
void put_path(Json& j, const std::string& key, const std::string& path) {
  j[key] = utf8_or_replaced(path);
  if (!is_utf8(path)) j[key + "_bytes"] = percent_encoded(path);
}

}  // namespace sg
