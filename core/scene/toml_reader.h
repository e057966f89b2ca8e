// A reader over one TOML table that checks types and ranges, remembers which keys it consumed and
// reports every problem as "file:line: key: what is wrong; what is allowed". Unknown keys (typos) are
// errors with a suggestion, never silently ignored.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/physics/hd.h"

namespace sg {

// Collected errors and warnings of one scene file.
struct Diagnostics {
  std::string file;
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  void error(int line, const std::string& key, const std::string& message);
  void warning(int line, const std::string& key, const std::string& message);
  std::string location(int line) const;
};

// Thrown by the scene loader with every error found; what() lists them one per line.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(const std::vector<std::string>& errors);
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

class TomlReader {
 public:
  // `prefix` is the table's dotted path as the user wrote it ("hopper", "materials[2]").
  TomlReader(const toml::table& table, std::string prefix, Diagnostics& diag);

  bool has(const std::string& key) const;
  bool is_string(const std::string& key) const;  // present and a string (nothing is reported or consumed)
  int line_of(const std::string& key) const;     // line of the key's value (the table's if absent)
  int table_line() const;
  std::string path(const std::string& key) const;  // "prefix.key"

  // Typed getters. `fallback` is returned (and the key counted as consumed) when the key is absent;
  // required getters report a missing key. A wrong type or a value out of range is an error, and the
  // fallback is returned so that reading can go on and collect further errors.
  double number(const std::string& key, double fallback, const std::string& unit);
  std::optional<double> optional_number(const std::string& key, const std::string& unit);
  double required_number(const std::string& key, const std::string& unit);
  long long integer(const std::string& key, long long fallback);
  std::optional<long long> optional_integer(const std::string& key);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::optional<std::string> optional_string(const std::string& key);
  // One of `allowed`; anything else is an error listing them.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  Vec3<double> vec3(const std::string& key, const Vec3<double>& fallback, const std::string& unit);
  // A non-empty array of finite numbers.
  std::vector<double> number_list(const std::string& key, const std::vector<double>& fallback, const std::string& unit);
  // A non-empty array of whole numbers (empty when absent).
  std::vector<long long> integer_list(const std::string& key);
  std::optional<Vec3<double>> optional_vec3(const std::string& key, const std::string& unit);

  // Sub-tables and arrays of tables (nullptr / empty when absent; a wrong type is an error).
  const toml::table* table(const std::string& key);
  std::vector<const toml::table*> table_array(const std::string& key);

  // Range checks on a value already read; report at the key's line.
  void require(bool ok, const std::string& key, const std::string& message);

  // Report keys that were never asked for, with the closest allowed name.
  void finish();

  Diagnostics& diagnostics() { return diag_; }

 private:
  const toml::node* node(const std::string& key);
  void type_error(const std::string& key, const std::string& expected);

  const toml::table& table_;
  std::string prefix_;
  Diagnostics& diag_;
  std::vector<std::string> known_;
};

int line_of_node(const toml::node& n);

}  // namespace sg
