#include "toml_reader.hpp"

#include <fstream>

namespace vigil::host {

std::string read_config_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the " + what);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

toml::table parse_toml(const std::string& text, const std::string& path) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": invalid TOML: " << e.description();
    throw ConfigError(s.str());
  }
}

}  // namespace vigil::host
