// Reads the key tables of docs/scenes.md (scene_reference.h). A table is a run of lines starting with
// '|'; its first line is the header, its second the |---| rule. A table whose header has a " key "
// cell is a key table; one with a " keys " cell (the size keys per distribution) names keys by variant.
#include "core/scene/scene_reference.h"

#include <regex>
#include <sstream>

namespace sg {

namespace {

// The cells of a table row, trimmed; "\|" inside a cell is a '|' of the text, not a cell border.
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += "\\|", ++i;
      continue;
    }
    if (line[i] != '|') {
      cell += line[i];
      continue;
    }
    const std::size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    cell.clear();
  }
  return cells;
}

std::vector<std::string> backticked_names(const std::string& cell) {
  static const std::regex name("`([a-z_][a-z0-9_]*)`");
  std::vector<std::string> out;
  for (std::sregex_iterator it(cell.begin(), cell.end(), name), end; it != end; ++it) out.push_back((*it)[1]);
  return out;
}

// A cell as plain text: no backticks, "\|" as '|', a link [text](#anchor) as its text.
std::string plain_text(const std::string& cell) {
  static const std::regex link(R"(\[([^\]]*)\]\([^)]*\))");
  std::string out;
  for (char c : std::regex_replace(cell, link, "$1"))
    if (c != '`') out += c;
  std::string::size_type at;
  while ((at = out.find("\\|")) != std::string::npos) out.replace(at, 2, "|");
  return out;
}

// `0.3`, `"cubic"`, `[0.0, 0.0, -9.81]`, `true`: the whole cell one backticked value that is not a
// key's name (`wall_material`).
bool is_literal(const std::string& cell) {
  static const std::regex value(R"(^`([-+0-9.\["][^`]*|true|false)`$)");
  return std::regex_match(cell, value);
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name || header[c].rfind(name + " ", 0) == 0) return static_cast<int>(c);
  return -1;
}

}  // namespace

std::vector<DocumentedKey> documented_scene_keys(const std::string& markdown) {
  std::istringstream doc(markdown);
  std::vector<DocumentedKey> out;
  static const std::regex heading(R"(^## (\[\[?)([a-z_]+)\]?\])");
  std::string section;
  bool array = false;
  std::vector<std::string> header;  // of the table being read; empty between tables
  bool rule_seen = false;
  std::string line;
  while (std::getline(doc, line)) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) {
      section = m[2], array = m[1] == "[[";
      continue;
    }
    if (line.rfind("## ", 0) == 0) section.clear();
    if (line.rfind("|", 0) != 0) {
      header.clear(), rule_seen = false;
      continue;
    }
    if (section.empty()) continue;
    if (header.empty()) {
      header = cells_of(line);
      continue;
    }
    if (!rule_seen) {
      rule_seen = true;
      continue;
    }
    const std::vector<std::string> cells = cells_of(line);
    const auto cell = [&cells](int c) {
      return c >= 0 && c < static_cast<int>(cells.size()) ? cells[c] : std::string();
    };
    if (const int k = column(header, "key"); k >= 0) {
      for (const std::string& key : backticked_names(cell(k))) {
        DocumentedKey d{section,
                        array,
                        key,
                        plain_text(cell(column(header, "type"))),
                        plain_text(cell(column(header, "unit"))),
                        plain_text(cell(column(header, "default"))),
                        is_literal(cell(column(header, "default"))),
                        plain_text(cell(column(header, "allowed")))};
        out.push_back(d);
      }
    } else if (const int ks = column(header, "keys"); ks >= 0) {
      for (const std::string& key : backticked_names(cell(ks))) {
        // The header says what the keys are: "keys (all numbers, m, required)".
        DocumentedKey d{
            section,
            array,
            key,
            "",
            "",
            "required",
            false,
            plain_text(header[0] + " = " + cell(0) + ", " + header[ks] + ": " + cell(column(header, "allowed")))};
        out.push_back(d);
      }
    }
  }
  return out;
}

}  // namespace sg
