// The paper's measures on tiny hand-made cases with the values written out.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "vigil/eval/measures.hpp"

using namespace vigil::eval;

TEST_CASE("global measures, Eq. 13-17", "[measures]") {
  const Measures m = measures_of({8, 85, 5, 2});  // tp, tn, fp, fn
  CHECK(m.cd == Approx(0.8));
  CHECK(m.md == Approx(0.2));
  CHECK(m.cr == Approx(85.0 / 90));
  CHECK(m.fa == Approx(5.0 / 90));
  CHECK(m.mcc == Approx((8.0 * 85 - 5 * 2) / std::sqrt(13.0 * 10 * 90 * 87)));
}

TEST_CASE("zero denominators give 0, not NaN", "[measures]") {
  const Measures none = measures_of({});
  CHECK(none.cd == 0.0);
  CHECK(none.fa == 0.0);
  CHECK(none.mcc == 0.0);
  const Measures no_alarms = measures_of({0, 10, 0, 5});  // TP + FP = 0
  CHECK(no_alarms.mcc == 0.0);
  CHECK(no_alarms.md == 1.0);
  const Measures perfect = measures_of({4, 6, 0, 0});
  CHECK(perfect.mcc == Approx(1.0));
  CHECK(measures_of({0, 0, 6, 4}).mcc == Approx(-1.0));
}

TEST_CASE("fuzzy local confusion weighs pixels by membership", "[measures]") {
  const std::vector<std::uint8_t> truth = {255, 128, 0, 0};
  const std::vector<std::uint8_t> detection = {255, 0, 255, 0};
  const Confusion c = local_confusion(truth, detection);
  const double half = 128.0 / 255;
  CHECK(c.tp == Approx(1.0));
  CHECK(c.fn == Approx(half));
  CHECK(c.fp == Approx(1.0));
  CHECK(c.tn == Approx((1 - half) + 1.0));
  CHECK_THROWS(local_confusion(truth, std::vector<std::uint8_t>(3)));
}
