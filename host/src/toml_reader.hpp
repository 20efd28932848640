#pragma once
// Reading one TOML table of a config file: typed values with ranges, errors naming the file,
// line, column and field, and unknown keys reported rather than silently ignored.

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "vigil/host/site_file.hpp"

namespace vigil::host {

// The whole text of a config file; `what` names it in the error ("site file").
std::string read_config_text(const std::string& path, const std::string& what);

// Parses TOML; a syntax error becomes a ConfigError "file:line:column: invalid TOML: ...".
toml::table parse_toml(const std::string& text, const std::string& path);

// Remembers which keys it read so that unknown keys (typos) can be reported.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, std::string name)
      : table_(table), path_(std::move(path)), name_(std::move(name)) {}

  [[noreturn]] void fail_at(const toml::source_region& where, const std::string& what) const {
    std::ostringstream s;
    s << path_ << ":" << where.begin.line << ":" << where.begin.column << ": " << what;
    throw ConfigError(s.str());
  }
  std::string field(const std::string& key) const { return name_ + "." + key; }

  const toml::node* find(const std::string& key) {
    used_.insert(key);
    return table_.get(key);
  }
  const toml::node& require(const std::string& key) {
    const toml::node* node = find(key);
    if (!node)
      fail_at(table_.source(), "[" + name_ + "] is missing the required key '" + key + "'");
    return *node;
  }

  double number(const toml::node& node, const std::string& key, double lo, double hi) const {
    double value = 0.0;
    if (auto i = node.as_integer())
      value = double(i->get());
    else if (auto f = node.as_floating_point())
      value = f->get();
    else
      fail_at(node.source(), field(key) + " must be a number");
    if (!(value >= lo && value <= hi)) {
      std::ostringstream s;
      s << field(key) << " = " << value << " is outside [" << lo << ", " << hi << "]";
      fail_at(node.source(), s.str());
    }
    return value;
  }
  double number(const std::string& key, double lo, double hi) {
    return number(require(key), key, lo, hi);
  }
  std::optional<double> optional_number(const std::string& key, double lo, double hi) {
    const toml::node* node = find(key);
    if (!node) return std::nullopt;
    return number(*node, key, lo, hi);
  }
  int positive_int(const std::string& key, int hi) {
    const toml::node& node = require(key);
    const auto* i = node.as_integer();
    if (!i) fail_at(node.source(), field(key) + " must be an integer");
    if (i->get() < 1 || i->get() > hi)
      fail_at(node.source(), field(key) + " = " + std::to_string(i->get()) + " is outside [1, " +
                                 std::to_string(hi) + "]");
    return int(i->get());
  }
  std::string text(const std::string& key) {
    const toml::node& node = require(key);
    const auto* s = node.as_string();
    if (!s) fail_at(node.source(), field(key) + " must be a string");
    if (s->get().empty()) fail_at(node.source(), field(key) + " must not be empty");
    return s->get();
  }
  std::optional<std::string> optional_text(const std::string& key) {
    if (!table_.get(key)) {
      used_.insert(key);
      return std::nullopt;
    }
    return text(key);
  }

  // A file name, relative to the config file's folder unless absolute.
  std::string resolve(const std::string& file) const {
    std::filesystem::path p(file);
    if (p.is_relative()) p = std::filesystem::path(path_).parent_path() / p;
    return p.string();
  }
  std::optional<std::string> optional_path(const std::string& key) {
    auto text = optional_text(key);
    if (text) *text = resolve(*text);
    return text;
  }

  void reject_unknown_keys() const {
    for (const auto& [key, node] : table_) {
      const std::string k(key.str());
      if (!used_.count(k)) fail_at(node.source(), "unknown key '" + k + "' in [" + name_ + "]");
    }
  }

 private:
  const toml::table& table_;
  std::string path_;
  std::string name_;
  std::set<std::string> used_;
};

}  // namespace vigil::host
