#pragma once
// The evaluation measures of the paper (§6, Eq. 13-17) and of Jakovčević et al. 2010:
// global (the image is the unit) and local (the pixel is the unit, fuzzy ground truth).

#include <cstdint>
#include <span>

namespace vigil::eval {

struct Confusion {
  double tp = 0, tn = 0, fp = 0, fn = 0;  // counts, or sums of fuzzy memberships
};

struct Measures {
  double cd = 0, cr = 0, fa = 0, md = 0, mcc = 0;
};

// cd = TP/(TP+FN) (13), cr = TN/(TN+FP) (14), fa = FP/(TN+FP) (15), md = FN/(TP+FN) (16),
// MCC (17). A ratio whose denominator is 0 is 0; MCC is 0 when any factor of its denominator is.
Measures measures_of(const Confusion& c);

// Fuzzy local confusion of one image: ground-truth memberships mu in [0, 255] (255 = smoke),
// detections d in {0, non-zero}: TP = sum mu d, FN = sum mu (1 - d), FP = sum (1 - mu) d,
// TN = sum (1 - mu)(1 - d), with mu scaled to [0, 1].
Confusion local_confusion(std::span<const std::uint8_t> truth,
                          std::span<const std::uint8_t> detection);

}  // namespace vigil::eval
