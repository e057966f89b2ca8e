#include "core/scene/toml_reader.h"

#include <algorithm>
#include <cmath>

#include "core/io/text.h"

namespace sg {

namespace {

std::string join_errors(const std::vector<std::string>& errors) {
  std::string s;
  for (const auto& e : errors) s += (s.empty() ? "" : "\n") + e;
  return s;
}

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date/time";
  }
}

}  // namespace

int line_of_node(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string Diagnostics::location(int line) const { return line > 0 ? file + ":" + std::to_string(line) : file; }
// Messages quote what the user wrote (names, paths): their control characters are escaped.
void Diagnostics::error(int line, const std::string& key, const std::string& message) {
  errors.push_back(printable(location(line) + ": " + key + ": " + message));
}
void Diagnostics::warning(int line, const std::string& key, const std::string& message) {
  warnings.push_back(printable(location(line) + ": " + key + ": " + message));
}

SceneError::SceneError(const std::vector<std::string>& errors)
    : std::runtime_error(join_errors(errors)), errors_(errors) {}

TomlReader::TomlReader(const toml::table& table, std::string prefix, Diagnostics& diag)
    : table_(table), prefix_(std::move(prefix)), diag_(diag) {}

bool TomlReader::has(const std::string& key) const { return table_.contains(key); }
bool TomlReader::is_string(const std::string& key) const {
  const toml::node* n = table_.get(key);
  return n && n->is_string();
}
int TomlReader::table_line() const { return line_of_node(table_); }
int TomlReader::line_of(const std::string& key) const {
  const toml::node* n = table_.get(key);
  return n ? line_of_node(*n) : table_line();
}
std::string TomlReader::path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

const toml::node* TomlReader::node(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  return table_.get(key);
}

void TomlReader::type_error(const std::string& key, const std::string& expected) {
  diag_.error(line_of(key), path(key), "expected " + expected + ", got " + type_name(*table_.get(key)));
}

void TomlReader::require(bool ok, const std::string& key, const std::string& message) {
  if (ok) return;
  // One error per key: a missing or mistyped value is not also reported as out of range.
  const std::string tag = ": " + path(key) + ": ";
  for (const std::string& e : diag_.errors)
    if (e.find(tag) != std::string::npos) return;
  diag_.error(line_of(key), path(key), message);
}

std::optional<double> TomlReader::optional_number(const std::string& key, const std::string& unit) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) {
    if (!std::isfinite(*v)) {
      diag_.error(line_of(key), path(key), "must be a finite number (" + unit + ")");
      return std::nullopt;
    }
    return *v;
  }
  type_error(key, "a number (" + unit + ")");
  return std::nullopt;
}

double TomlReader::number(const std::string& key, double fallback, const std::string& unit) {
  return optional_number(key, unit).value_or(fallback);
}

double TomlReader::required_number(const std::string& key, const std::string& unit) {
  if (!has(key)) {
    node(key);
    diag_.error(table_line(), path(key), "missing; a number (" + unit + ") is required");
    return 0.0;
  }
  return number(key, 0.0, unit);
}

std::optional<long long> TomlReader::optional_integer(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (n->is_integer()) return n->value<long long>();
  type_error(key, "an integer");
  return std::nullopt;
}

long long TomlReader::integer(const std::string& key, long long fallback) {
  return optional_integer(key).value_or(fallback);
}

bool TomlReader::boolean(const std::string& key, bool fallback) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  if (n->is_boolean()) return *n->value<bool>();
  type_error(key, "true or false");
  return fallback;
}

std::optional<std::string> TomlReader::optional_string(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  if (n->is_string()) return *n->value<std::string>();
  type_error(key, "a string");
  return std::nullopt;
}

std::string TomlReader::string(const std::string& key, const std::string& fallback) {
  return optional_string(key).value_or(fallback);
}

std::string TomlReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) {
  const auto v = optional_string(key);
  if (!v) return fallback;
  if (std::find(allowed.begin(), allowed.end(), *v) != allowed.end()) return *v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  diag_.error(line_of(key), path(key), "\"" + *v + "\" is not allowed; one of " + list);
  return fallback;
}

std::optional<Vec3<double>> TomlReader::optional_vec3(const std::string& key, const std::string& unit) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  bool ok = a && a->size() == 3;
  Vec3<double> out{0, 0, 0};
  for (std::size_t i = 0; ok && i < 3; ++i) {
    const toml::node& e = *a->get(i);
    if (!(e.is_integer() || e.is_floating_point()) || !std::isfinite(*e.value<double>())) ok = false;
    else out[static_cast<int>(i)] = *e.value<double>();
  }
  if (!ok) {
    diag_.error(line_of(key), path(key), "expected an array of 3 finite numbers [x, y, z] (" + unit + ")");
    return std::nullopt;
  }
  return out;
}

Vec3<double> TomlReader::vec3(const std::string& key, const Vec3<double>& fallback, const std::string& unit) {
  return optional_vec3(key, unit).value_or(fallback);
}

std::vector<double> TomlReader::number_list(const std::string& key, const std::vector<double>& fallback,
                                            const std::string& unit) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  std::vector<double> out;
  bool ok = a && !a->empty();
  for (std::size_t i = 0; ok && i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    ok = (e.is_integer() || e.is_floating_point()) && std::isfinite(*e.value<double>());
    if (ok) out.push_back(*e.value<double>());
  }
  if (!ok) {
    diag_.error(line_of(key), path(key), "expected a non-empty array of finite numbers (" + unit + ")");
    return fallback;
  }
  return out;
}

std::vector<long long> TomlReader::integer_list(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return {};
  const toml::array* a = n->as_array();
  std::vector<long long> out;
  bool ok = a && !a->empty();
  for (std::size_t i = 0; ok && i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    ok = e.is_integer();
    if (ok) out.push_back(*e.value<long long>());
  }
  if (!ok) {
    diag_.error(line_of(key), path(key), "expected a non-empty array of whole numbers");
    return {};
  }
  return out;
}

const toml::table* TomlReader::table(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  type_error(key, "a table [" + path(key) + "]");
  return nullptr;
}

std::vector<const toml::table*> TomlReader::table_array(const std::string& key) {
  std::vector<const toml::table*> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) {
    type_error(key, "an array of tables [[" + path(key) + "]]");
    return out;
  }
  for (const toml::node& e : *a) out.push_back(e.as_table());
  return out;
}

void TomlReader::finish() {
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& cand : known_) {
      const std::size_t d = edit_distance(key, cand);
      if (d < best_d) best_d = d, best = cand;
    }
    std::string allowed;
    for (const auto& cand : known_) allowed += (allowed.empty() ? "" : ", ") + cand;
    std::string msg = "unknown key";
    if (!best.empty() && best_d <= std::max<std::size_t>(2, key.size() / 3)) msg += " (did you mean \"" + best + "\"?)";
    msg += "; allowed here: " + (allowed.empty() ? std::string("none") : allowed);
    diag_.error(line_of_node(v), path(key), msg);
  }
}

}  // namespace sg
