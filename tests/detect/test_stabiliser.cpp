// Mast-shake compensation: shifts measured against known sub-pixel shifts, what it leaves alone,
// and what it changes for a detector on a shaking mast.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "scenes.hpp"
#include "vigil/detect/methods.hpp"
#include "vigil/detect/stabiliser.hpp"

using namespace vigil::detect;

namespace {

const cv::Size kSize(480, 360);

// A mast's view: sky above a ridge line on row 150 (a high-contrast edge, as a skyline is), the
// textured land below.
cv::Mat ridge_view(cv::Size size = kSize) {
  cv::Mat bgr = vigil::test::textured_background(size);
  bgr(cv::Rect(0, 0, size.width, 150)).setTo(cv::Scalar(215, 200, 185));
  return bgr;
}

// The whole view moved by (dx, dy) px with bilinear interpolation, as the simulator's mast shake
// does (docs/SIMULATOR.md): content at x appears at x + (dx, dy).
cv::Mat shifted(const cv::Mat& bgr, double dx, double dy) {
  cv::Mat out;
  cv::warpAffine(bgr, out, cv::Matx23d(1, 0, dx, 0, 1, dy), bgr.size(), cv::INTER_LINEAR,
                 cv::BORDER_REPLICATE);
  return out;
}

double blurred_difference(const cv::Mat& a, const cv::Mat& b, cv::Rect roi) {
  cv::Mat blurred_a, blurred_b, diff;
  cv::GaussianBlur(a, blurred_a, cv::Size(0, 0), 2.0);
  cv::GaussianBlur(b, blurred_b, cv::Size(0, 0), 2.0);
  cv::absdiff(blurred_a(roi), blurred_b(roi), diff);
  return cv::mean(diff)[0];
}

}  // namespace

TEST_CASE("shift_bilinear is the exact bilinear translation to within 1.5 grey levels",
          "[detect][stab]") {
  // Against bilinear interpolation in double precision, edges replicated (cv::warpAffine's
  // translation would differ by up to 3 grey levels at the ridge line: it rounds the fraction to
  // 1/32 px).
  const cv::Mat view = vigil::test::with_noise(ridge_view(), 3);
  const auto exact = [&](int u, int v, int c, cv::Point2d s) {
    const double x = u + s.x, y = v + s.y;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    const auto at = [&](int xx, int yy) {
      return double(view.at<cv::Vec3b>(std::clamp(yy, 0, view.rows - 1),
                                       std::clamp(xx, 0, view.cols - 1))[c]);
    };
    return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
           fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  };
  // The fixed-point form the header documents, one pixel at a time: what the vectorised rows
  // must give to the grey level.
  const auto fixed = [&](int u, int v, int c, cv::Point2d s) {
    const int x0 = int(std::floor(s.x)) + u, y0 = int(std::floor(s.y)) + v;
    const int wx1 = int(std::lround((s.x - std::floor(s.x)) * 256));
    const int wy1 = int(std::lround((s.y - std::floor(s.y)) * 256));
    const auto at = [&](int xx, int yy) {
      return int(view.at<cv::Vec3b>(std::clamp(yy, 0, view.rows - 1),
                                    std::clamp(xx, 0, view.cols - 1))[c]);
    };
    const auto row = [&](int yy) {
      return ((256 - wx1) * at(x0, yy) + wx1 * at(x0 + 1, yy) + 128) >> 8;
    };
    return ((256 - wy1) * row(y0) + wy1 * row(y0 + 1) + 128) >> 8;
  };
  const cv::Point2d shifts[] = {{0.3, 0.4}, {-0.7, 1.6}, {2.25, -1.5}, {-3.9, -0.05}, {0, 0}};
  for (const cv::Point2d s : shifts) {
    CAPTURE(s.x, s.y);
    cv::Mat ours;
    shift_bilinear(view, s, ours);
    double worst = 0;
    int off_fixed = 0;
    for (int v = 0; v < view.rows; ++v)
      for (int u = 0; u < view.cols; ++u)
        for (int c = 0; c < 3; ++c) {
          worst = std::max(worst, std::abs(ours.at<cv::Vec3b>(v, u)[c] - exact(u, v, c, s)));
          off_fixed += ours.at<cv::Vec3b>(v, u)[c] != fixed(u, v, c, s);
        }
    CHECK(worst <= 1.5);  // weights in 1/256 and a rounding after each pass
    CHECK(off_fixed == 0);
  }
}

TEST_CASE("the stabiliser measures sub-pixel shifts and moves a shaking view back",
          "[detect][stab]") {
  const cv::Mat view = ridge_view();
  Stabiliser stabiliser;
  cv::Mat out;
  CHECK_FALSE(stabiliser.apply(vigil::test::with_noise(view, 0), 0, out));  // the reference
  const cv::Point2d shifts[] = {{0.37, -0.81}, {-1.6, 1.2},  {2.5, -0.3}, {-0.9, -1.9},
                                {0.8, 0.6},    {-0.2, -1.1}, {1.3, 0.9},  {-1.4, 0.2}};
  int k = 1;
  for (const cv::Point2d s : shifts) {
    CAPTURE(k);
    const cv::Mat frame = vigil::test::with_noise(shifted(view, s.x, s.y), k);
    const auto compensated = stabiliser.apply(frame, k, out);
    CHECK(stabiliser.last_shift_px().x == Approx(s.x).margin(0.05));
    CHECK(stabiliser.last_shift_px().y == Approx(s.y).margin(0.05));
    // From the second frame after the reference on, two steps tell a shake
    // (StabiliserParams::shake_min_px).
    REQUIRE(compensated.has_value() == (k >= 2));
    if (compensated) {
      CHECK(*compensated == stabiliser.last_shift_px());
      // Back onto the reference: seen through a blur that hides noise and interpolation, the
      // frame differs from the reference view by a fraction of what it did.
      const cv::Rect inner(8, 8, kSize.width - 16, kSize.height - 16);
      CHECK(blurred_difference(out, view, inner) < 0.25 * blurred_difference(frame, view, inner));
    }
    ++k;
  }
}

TEST_CASE("the stabiliser's measure ignores an exposure step", "[detect][stab]") {
  const cv::Mat view = ridge_view();
  Stabiliser stabiliser;
  cv::Mat out, brighter;
  stabiliser.apply(view, 0, out);
  shifted(view, 0.6, -0.4).convertTo(brighter, -1, 1.12, 4);  // +12 % gain and an offset
  stabiliser.apply(brighter, 1, out);
  CHECK(stabiliser.last_shift_px().x == Approx(0.6).margin(0.05));
  CHECK(stabiliser.last_shift_px().y == Approx(-0.4).margin(0.05));
}

TEST_CASE("the stabiliser leaves still and creeping views, flat views and large jumps alone",
          "[detect][stab]") {
  cv::Mat out;
  const cv::Mat view = ridge_view();
  SECTION("a still mast: the frames are handed on untouched") {
    Stabiliser stabiliser;
    for (int k = 0; k < 10; ++k) {
      out.release();
      CHECK_FALSE(stabiliser.apply(vigil::test::with_noise(view, k), k, out));
      CHECK(out.empty());
      CHECK(cv::norm(stabiliser.last_shift_px()) < 0.05);
    }
  }
  SECTION("a steady creep, what clouds drifting through every window measure, is not a shake") {
    Stabiliser stabiliser;
    stabiliser.apply(view, 0, out);
    for (int k = 1; k < 12; ++k) {
      CHECK_FALSE(stabiliser.apply(vigil::test::with_noise(shifted(view, 0.1 * k, 0), k), k, out));
      CHECK(stabiliser.last_shift_px().x == Approx(0.1 * k).margin(0.05));
    }
  }
  SECTION("a view without texture (fog, a blank sky): nothing to measure on") {
    const cv::Mat grey(kSize, CV_8UC3, cv::Scalar(128, 128, 128));
    Stabiliser stabiliser;
    stabiliser.apply(vigil::test::with_noise(grey, 0), 0, out);
    for (int k = 1; k < 8; ++k) {
      const double dx = k % 2 ? 1.0 : -1.0;
      CHECK_FALSE(stabiliser.apply(shifted(vigil::test::with_noise(grey, k), dx, 0.5), k, out));
      CHECK(stabiliser.last_shift_px() == cv::Point2d());
    }
  }
  SECTION("a jump beyond max_shift_px (a preset change, a knock) is not compensated") {
    Stabiliser stabiliser;
    stabiliser.apply(view, 0, out);
    for (int k = 1; k < 8; ++k) {
      CHECK_FALSE(stabiliser.apply(shifted(view, k % 2 ? 7.0 : -7.0, 0.0), k, out));
      CHECK(stabiliser.last_shift_px() == cv::Point2d());
    }
  }
  SECTION("switched off, it does nothing") {
    StabiliserParams off;
    off.enabled = false;
    Stabiliser stabiliser(off);
    stabiliser.apply(view, 0, out);
    for (int k = 1; k < 8; ++k)
      CHECK_FALSE(stabiliser.apply(shifted(view, k % 2 ? 1.0 : -1.0, 1.0), k, out));
  }
}

TEST_CASE("the stabiliser: content drifting through one window does not carry the measure",
          "[detect][stab]") {
  // The most textured patch of the land (a chequer, what the windows are chosen for) drifts
  // 0.3 px per frame, as a cloud's shadow or a plume does, while the whole view shakes.
  const cv::Mat view = ridge_view();
  cv::Mat texture(50, 50, CV_8UC3);
  for (int v = 0; v < texture.rows; ++v)
    for (int u = 0; u < texture.cols; ++u)
      texture.at<cv::Vec3b>(v, u) = (u / 7 + v / 7) % 2 ? cv::Vec3b(230, 230, 230) : cv::Vec3b();
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 0.8);
  const auto scene = [&](int k) {
    cv::Mat frame = view.clone();
    cv::Mat moved;
    cv::warpAffine(texture, moved, cv::Matx23d(1, 0, 0.3 * k, 0, 1, 0), texture.size(),
                   cv::INTER_LINEAR, cv::BORDER_REFLECT);
    moved.copyTo(frame(cv::Rect(380, 260, 50, 50)));
    return frame;
  };
  Stabiliser stabiliser;
  cv::Mat out;
  stabiliser.apply(scene(0), 0, out);
  for (int k = 1; k < 12; ++k) {
    CAPTURE(k);
    const double dx = k % 2 ? 0.7 : -0.5, dy = k % 3 ? -0.6 : 0.8;
    stabiliser.apply(vigil::test::with_noise(shifted(scene(k), dx, dy), k), k, out);
    CHECK(stabiliser.last_shift_px().x == Approx(dx).margin(0.05));
    CHECK(stabiliser.last_shift_px().y == Approx(dy).margin(0.05));
  }
}

TEST_CASE("the stabiliser: clouds drifting above the skyline do not carry the measure",
          "[detect][stab]") {
  // Hazy land under a skyline, and clouds drifting 0.4 px a frame above it while the whole
  // view shakes: the windows that hold the skyline hold the clouds' texture too and, ranked
  // first, outnumber the land's. Until the forty-second pass they agreed on the clouds' drift
  // and carried it (errors of up to 4.6 px here, and no measure on 13 of the 24 frames; seed 75's
  // clear17: up to 0.6 px). Now a sky that holds clouds is left out of every window.
  cv::Mat view = ridge_view();
  view(cv::Rect(0, 0, kSize.width, 150)).setTo(cv::Scalar(230, 215, 200));  // the horizon sky
  cv::Mat land = view(cv::Rect(0, 150, kSize.width, kSize.height - 150));
  cv::addWeighted(land, 0.2, cv::Mat(land.size(), CV_8UC3, cv::Scalar(200, 195, 185)), 0.8, 0,
                  land);  // a fifth of its contrast, as far land in haze
  cv::Mat clouds(150, kSize.width + 40, CV_8UC3);
  cv::RNG rng(3);
  cv::Mat1f puff(clouds.rows / 3, clouds.cols / 3);
  rng.fill(puff, cv::RNG::UNIFORM, 0, 1);
  cv::resize(puff, puff, clouds.size(), 0, 0, cv::INTER_CUBIC);
  for (int v = 0; v < clouds.rows; ++v)
    for (int u = 0; u < clouds.cols; ++u) {
      // The sky's colour toward a cloud's white (the simulator's, docs/SIMULATOR.md).
      const float density = std::clamp((puff(v, u) - 0.4f) * 2.5f, 0.0f, 1.0f);
      clouds.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(230 + 10 * density),
                                             cv::saturate_cast<uchar>(215 + 21 * density),
                                             cv::saturate_cast<uchar>(200 + 35 * density));
    }
  const auto scene = [&](int k) {
    cv::Mat frame = view.clone(), drifted;
    cv::warpAffine(clouds, drifted, cv::Matx23d(1, 0, 0.4 * k - 20, 0, 1, 0), clouds.size(),
                   cv::INTER_LINEAR, cv::BORDER_REFLECT);
    drifted(cv::Rect(0, 0, kSize.width, 150)).copyTo(frame(cv::Rect(0, 0, kSize.width, 150)));
    return frame;
  };
  Stabiliser stabiliser;
  cv::Mat out;
  stabiliser.apply(vigil::test::with_noise(scene(0), 0), 0, out);
  for (int k = 1; k <= 24; ++k) {
    CAPTURE(k);
    const double dx = k % 2 ? 0.6 : -0.7, dy = k % 3 ? -0.5 : 0.7;
    stabiliser.apply(vigil::test::with_noise(shifted(scene(k), dx, dy), k), k, out);
    CHECK(stabiliser.last_shift_px().x == Approx(dx).margin(0.05));
    CHECK(stabiliser.last_shift_px().y == Approx(dy).margin(0.05));
  }
}

TEST_CASE("the stabiliser measures with one window where only one has texture", "[detect][stab]") {
  // A hazy view with a single textured patch of land (the real tile's views, where one window
  // passes the texture floor): until the forty-second pass two agreeing windows were asked, and
  // such a view was never compensated.
  cv::Mat view(kSize, CV_8UC3, cv::Scalar(150, 160, 150));
  vigil::test::textured_background(cv::Size(60, 60)).copyTo(view(cv::Rect(200, 250, 60, 60)));
  Stabiliser stabiliser;
  cv::Mat out;
  stabiliser.apply(vigil::test::with_noise(view, 0), 0, out);
  for (int k = 1; k <= 8; ++k) {
    CAPTURE(k);
    const double dx = k % 2 ? 0.8 : -0.6, dy = k % 3 ? 0.5 : -0.9;
    const auto compensated =
        stabiliser.apply(vigil::test::with_noise(shifted(view, dx, dy), k), k, out);
    CHECK(stabiliser.last_shift_px().x == Approx(dx).margin(0.05));
    CHECK(stabiliser.last_shift_px().y == Approx(dy).margin(0.05));
    CHECK(compensated.has_value() == (k >= 2));
  }
}

TEST_CASE("the stabiliser: two windows whose measures differ by 0.15 px still agree",
          "[detect][stab]") {
  // A hazy view with two textured patches of land, the second measuring 0.15 px more than the
  // first (as two windows' estimates differ on the far, faint texture of a real view: seed 78's
  // clear22, docs/EVALUATION.md, forty-fourth pass). Within 0.1 px they never agreed and the
  // view was never compensated; now the shift is their mean: the shake plus half the 0.15 px.
  cv::Mat view(kSize, CV_8UC3, cv::Scalar(150, 160, 150));
  const cv::Rect first_patch(60, 250, 60, 60), second_patch(340, 250, 60, 60);
  vigil::test::textured_background(first_patch.size(), 7).copyTo(view(first_patch));
  vigil::test::textured_background(second_patch.size(), 11).copyTo(view(second_patch));
  // The second patch with its edges, moved within the flat haze around it.
  const cv::Rect around_second(second_patch.x - 20, second_patch.y - 20, 100, 100);
  cv::Mat biased = view.clone();
  shifted(view(around_second), 0.15, 0).copyTo(biased(around_second));
  Stabiliser stabiliser;
  cv::Mat out;
  stabiliser.apply(vigil::test::with_noise(view, 0), 0, out);
  for (int k = 1; k <= 8; ++k) {
    CAPTURE(k);
    const double dx = k % 2 ? 0.7 : -0.6, dy = k % 3 ? -0.5 : 0.8;
    const auto compensated =
        stabiliser.apply(vigil::test::with_noise(shifted(biased, dx, dy), k), k, out);
    REQUIRE(compensated.has_value() == (k >= 2));
    CHECK(stabiliser.last_shift_px().x == Approx(dx + 0.075).margin(0.05));
    CHECK(stabiliser.last_shift_px().y == Approx(dy).margin(0.05));
  }
}

TEST_CASE("the stabiliser's renewed reference keeps the first frame's alignment",
          "[detect][stab]") {
  // A shake about a 1.5-px offset, over several reference periods: every frame is still
  // measured against the first frame's alignment.
  const cv::Mat view = ridge_view();
  StabiliserParams p;
  p.reference_period_s = 3;
  Stabiliser stabiliser(p);
  cv::Mat out;
  stabiliser.apply(view, 0, out);
  for (int k = 1; k <= 12; ++k) {
    const double dx = 1.5 + (k % 2 ? 0.6 : -0.6), dy = k % 3 ? 0.4 : -0.5;
    stabiliser.apply(vigil::test::with_noise(shifted(view, dx, dy), k), k, out);
    CHECK(stabiliser.last_shift_px().x == Approx(dx).margin(0.05));
    CHECK(stabiliser.last_shift_px().y == Approx(dy).margin(0.05));
  }
}

TEST_CASE("on a shaking mast the skyline raises no region, and a plume still alarms",
          "[detect][stab]") {
  // Every frame moved by up to +-1 px, as the simulator's mast shake does; a plume rises on the
  // land from t = 10 s. Without the stabiliser the ridge line flickers across its pixels, and
  // the per-pixel backgrounds see it as motion.
  const cv::Mat view = ridge_view();
  const cv::Point source(240, 260);
  const cv::Rect around_plume(source.x - 40, source.y - 60, 80, 80);
  cv::RNG rng(5);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 40; ++k) {
    cv::Mat scene = view;
    const int radius = 8 + (k - 10) / 2;
    if (k >= 10)
      scene = vigil::test::with_plume(view, {source.x, source.y + 10 - radius}, radius, 0.65);
    frames.push_back(
        vigil::test::with_noise(shifted(scene, rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)), k));
  }
  for (const Method method : {Method::m1, Method::m3}) {
    CAPTURE(to_string(method));
    struct Seen {
      // Regions off the plume once the plume has started: the stabiliser tells a shake from the
      // second frame on, and Method 3's running mean of the frames forgets the first one.
      int skyline_regions = 0;
      bool plume_alarm = false;
    };
    const auto run = [&](bool stabilise) {
      DetectorConfig c;
      c.method = method;
      c.variant = Variant::standard;
      c.stabiliser.enabled = stabilise;
      auto detector = make_detector(c, {});
      Seen seen;
      for (int k = 0; k < int(frames.size()); ++k)
        for (const auto& r : detector->process(frames[std::size_t(k)], k).regions) {
          seen.skyline_regions += k >= 10 && (r.bbox & around_plume).area() == 0;
          seen.plume_alarm |= r.alarm && r.bbox.contains(source);
        }
      return seen;
    };
    const Seen stabilised = run(true), shaking = run(false);
    CHECK(stabilised.plume_alarm);
    CHECK(stabilised.skyline_regions <= 2);
    CHECK(shaking.skyline_regions > 20);  // what the stabiliser is for
  }
}
