#include "vigil/detect/params.hpp"

#include <cmath>
#include <stdexcept>

namespace vigil::detect {

void ParamTable::set(const std::string& name, double value) {
  for (auto& [n, p] : entries_)
    if (n == name) {
      if (!std::isfinite(value))
        throw std::invalid_argument("parameter " + name + " must be a finite number");
      *p = value;
      return;
    }
  std::string known;
  for (const auto& e : entries_)
    known += (known.empty() ? "" : ", ") + e.first;
  throw std::invalid_argument("unknown parameter '" + name + "'; known: " + known);
}

void ParamTable::apply(const std::map<std::string, double>& overrides) {
  for (const auto& [name, value] : overrides)
    set(name, value);
}

std::vector<std::pair<std::string, double>> ParamTable::values() const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [n, p] : entries_)
    out.emplace_back(n, *p);
  return out;
}

}  // namespace vigil::detect
