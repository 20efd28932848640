#include "vigil/eval/measures.hpp"

#include <cmath>
#include <stdexcept>

namespace vigil::eval {

Measures measures_of(const Confusion& c) {
  auto ratio = [](double num, double den) { return den > 0 ? num / den : 0.0; };
  Measures m;
  m.cd = ratio(c.tp, c.tp + c.fn);
  m.md = ratio(c.fn, c.tp + c.fn);
  m.cr = ratio(c.tn, c.tn + c.fp);
  m.fa = ratio(c.fp, c.tn + c.fp);
  const double den = (c.tp + c.fp) * (c.tp + c.fn) * (c.tn + c.fp) * (c.tn + c.fn);
  m.mcc = den > 0 ? (c.tp * c.tn - c.fp * c.fn) / std::sqrt(den) : 0.0;
  return m;
}

Confusion local_confusion(std::span<const std::uint8_t> truth,
                          std::span<const std::uint8_t> detection) {
  if (truth.size() != detection.size())
    throw std::invalid_argument("truth and detection differ in size");
  Confusion c;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double mu = truth[i] / 255.0;
    const double d = detection[i] ? 1.0 : 0.0;
    c.tp += mu * d;
    c.fn += mu * (1 - d);
    c.fp += (1 - mu) * d;
    c.tn += (1 - mu) * (1 - d);
  }
  return c;
}

}  // namespace vigil::eval
