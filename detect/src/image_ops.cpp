#include "vigil/detect/image_ops.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace vigil::detect {

ColumnRuns column_runs(const cv::Mat1b& mask) {
  ColumnRuns runs(std::size_t(mask.rows));
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* row = mask.ptr(v);
    for (int u = 0; u < mask.cols;) {
      if (!row[u]) {
        ++u;
        continue;
      }
      const int start = u;
      while (u < mask.cols && row[u])
        ++u;
      runs[std::size_t(v)].emplace_back(start, u);
    }
  }
  return runs;
}

ValueRuns value_runs(const cv::Mat1f& values, float skip) {
  ValueRuns runs(std::size_t(values.rows));
  for (int v = 0; v < values.rows; ++v) {
    const float* row = values.ptr<float>(v);
    for (int u = 0; u < values.cols;) {
      const float value = row[u];
      const int start = u;
      while (u < values.cols && row[u] == value)
        ++u;
      if (value != skip) runs[std::size_t(v)].push_back({cv::Range(start, u), value});
    }
  }
  return runs;
}

bool in_runs(const ColumnRuns& runs, cv::Point p) {
  if (p.y < 0 || std::size_t(p.y) >= runs.size()) return false;
  const auto& row = runs[std::size_t(p.y)];
  return std::any_of(row.begin(), row.end(),
                     [&](const cv::Range& run) { return p.x >= run.start && p.x < run.end; });
}

void luma_and_chroma(const cv::Mat& bgr, cv::Mat1b& luma, cv::Mat1b& chroma_saturation,
                     ColourScratch& scratch) {
  // Whole-plane operations (SIMD in OpenCV) into buffers kept from frame to frame: fresh 1080p
  // buffers every frame would cost a page fault per 4 KB. Chroma at half resolution: it is only
  // averaged over regions, and a quarter of the pixels is a quarter of the memory.
  cv::cvtColor(bgr, luma, cv::COLOR_BGR2GRAY);  // the weights of Y in YCrCb
  cv::resize(bgr, scratch.half, cv::Size((bgr.cols + 1) / 2, (bgr.rows + 1) / 2), 0, 0,
             cv::INTER_AREA);
  cv::cvtColor(scratch.half, scratch.ycrcb, cv::COLOR_BGR2YCrCb);
  cv::extractChannel(scratch.ycrcb, scratch.cr, 1);
  cv::extractChannel(scratch.ycrcb, scratch.cb, 2);
  cv::absdiff(scratch.cr, cv::Scalar::all(128), scratch.cr);
  cv::absdiff(scratch.cb, cv::Scalar::all(128), scratch.cb);
  cv::add(scratch.cr, scratch.cb, chroma_saturation);  // saturates at 255
}

namespace {

// Whether mask holds (x, y); the pixels beyond it lie outside the region it is the mask of.
bool in_mask(const cv::Mat1b& mask, int x, int y) {
  return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask(y, x);
}

// Whether the 2x2 block at (x, y) of mask counts (WaveletBlocks). Interior: its four pixels
// and their eight 4-neighbours outside it are all in the mask, i.e. the block lies in the mask
// eroded by a pixel, so that a ragged outline's step reaches none of its pixels' differences.
bool block_counts(const cv::Mat1b& mask, int x, int y, WaveletBlocks blocks) {
  if (mask.empty()) return true;
  if (blocks == WaveletBlocks::interior) {
    for (int dy = -1; dy <= 2; ++dy)
      for (int dx = -1; dx <= 2; ++dx) {
        const bool corner = (dx == -1 || dx == 2) && (dy == -1 || dy == 2);
        if (!corner && !in_mask(mask, x + dx, y + dy)) return false;
      }
    return true;
  }
  return mask(y, x) | mask(y, x + 1) | mask(y + 1, x) | mask(y + 1, x + 1);
}

// LH^2 + HL^2 + HH^2 of the 2x2 block whose top row starts at r0, its bottom row at r1.
template <typename T>
double block_energy(const T* r0, const T* r1) {
  const double a = r0[0], b = r0[1], c = r1[0], d = r1[1];
  const double lh = (a + b - c - d) / 4, hl = (a - b + c - d) / 4, hh = (a - b - c + d) / 4;
  return lh * lh + hl * hl + hh * hh;
}

template <typename T>
double energy_of(const cv::Mat& image, cv::Rect roi, const cv::Mat1b& mask, WaveletBlocks blocks) {
  double sum = 0;
  for (int y = 0; y + 1 < roi.height; y += 2) {
    const T* r0 = image.ptr<T>(roi.y + y) + roi.x;
    const T* r1 = image.ptr<T>(roi.y + y + 1) + roi.x;
    for (int x = 0; x + 1 < roi.width; x += 2)
      if (block_counts(mask, x, y, blocks)) sum += block_energy(r0 + x, r1 + x);
  }
  return sum;
}

template <typename N, typename B>
WaveletComparison compare_of(const cv::Mat& now, const cv::Mat& background, cv::Rect roi,
                             const cv::Mat1b& mask, WaveletBlocks blocks) {
  WaveletComparison e;
  for (int y = 0; y + 1 < roi.height; y += 2) {
    const N* n0 = now.ptr<N>(roi.y + y) + roi.x;
    const N* n1 = now.ptr<N>(roi.y + y + 1) + roi.x;
    const B* b0 = background.ptr<B>(roi.y + y) + roi.x;
    const B* b1 = background.ptr<B>(roi.y + y + 1) + roi.x;
    for (int x = 0; x + 1 < roi.width; x += 2) {
      if (!block_counts(mask, x, y, blocks)) continue;
      e.energy_now += block_energy(n0 + x, n1 + x);
      e.energy_background += block_energy(b0 + x, b1 + x);
      ++e.blocks;
    }
  }
  return e;
}

template <typename N>
WaveletComparison compare_with_background(const cv::Mat& now, const cv::Mat& background,
                                          cv::Rect roi, const cv::Mat1b& mask,
                                          WaveletBlocks blocks) {
  if (background.type() == CV_8UC1)
    return compare_of<N, std::uint8_t>(now, background, roi, mask, blocks);
  CV_Assert(background.type() == CV_32FC1);
  return compare_of<N, float>(now, background, roi, mask, blocks);
}

}  // namespace

double mean_lift_grey(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect roi,
                      const cv::Mat1b& mask) {
  cv::Mat1f now;
  frame(roi).convertTo(now, CV_32F);
  return cv::mean(now - background(roi), mask)[0];
}

double change_coherence(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect roi,
                        const cv::Mat1b& mask, double offset_grey) {
  cv::Mat1f change;
  frame(roi).convertTo(change, CV_32F);
  change -= background(roi);
  change -= offset_grey;
  const double mean_abs = cv::mean(cv::abs(change), mask)[0];
  return mean_abs > 0 ? cv::mean(change, mask)[0] / mean_abs : 0.0;
}

double mean_change_around(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect box,
                          int inner_px, int outer_px) {
  const cv::Rect image(0, 0, frame.cols, frame.rows);
  const cv::Rect outer = grown_by(box, outer_px) & image;
  const cv::Rect inner = grown_by(box, inner_px) & image;
  cv::Mat1b ring(outer.size(), std::uint8_t(255));
  ring(inner - outer.tl()).setTo(0);
  if (cv::countNonZero(ring) == 0) return 0;
  cv::Mat1f now;
  frame(outer).convertTo(now, CV_32F);
  return cv::mean(now - background(outer), ring)[0];
}

double shift_explained_share(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect roi,
                             const cv::Mat1b& mask) {
  double gxx = 0, gxy = 0, gyy = 0, gxd = 0, gyd = 0, dd = 0;
  const int last_x = background.cols - 1, last_y = background.rows - 1;
  for (int y = 0; y < roi.height; ++y)
    for (int x = 0; x < roi.width; ++x) {
      if (!mask(y, x)) continue;
      const int u = roi.x + x, v = roi.y + y;
      // Central differences, one-sided at the image's border.
      const double gx =
          (background(v, std::min(u + 1, last_x)) - background(v, std::max(u - 1, 0))) / 2.0;
      const double gy =
          (background(std::min(v + 1, last_y), u) - background(std::max(v - 1, 0), u)) / 2.0;
      const double d = frame(v, u) - background(v, u);
      gxx += gx * gx;
      gxy += gx * gy;
      gyy += gy * gy;
      gxd += gx * d;
      gyd += gy * d;
      dd += d * d;
    }
  const double det = gxx * gyy - gxy * gxy;
  if (!(dd > 0) || !(det > 1e-9 * (gxx + gyy) * (gxx + gyy))) return 0;  // no slope to fit
  // The fitted coefficients a, b of d ~ a gx + b gy, and the part of sum d^2 they explain.
  const double a = (gyy * gxd - gxy * gyd) / det, b = (gxx * gyd - gxy * gxd) / det;
  return std::clamp((a * gxd + b * gyd) / dd, 0.0, 1.0);
}

double wavelet_energy(const cv::Mat& image, cv::Rect roi, const cv::Mat1b& mask,
                      WaveletBlocks blocks) {
  roi &= cv::Rect(0, 0, image.cols, image.rows);
  CV_Assert(mask.empty() || mask.size() == roi.size());
  if (image.type() == CV_8UC1) return energy_of<std::uint8_t>(image, roi, mask, blocks);
  CV_Assert(image.type() == CV_32FC1);
  return energy_of<float>(image, roi, mask, blocks);
}

int wavelet_blocks(cv::Rect roi, const cv::Mat1b& mask, WaveletBlocks blocks) {
  int n = 0;
  for (int y = 0; y + 1 < roi.height; y += 2)
    for (int x = 0; x + 1 < roi.width; x += 2)
      n += block_counts(mask, x, y, blocks);
  return n;
}

WaveletComparison compare_wavelet_energy(const cv::Mat& now, const cv::Mat& background,
                                         cv::Rect roi, const cv::Mat1b& mask,
                                         WaveletBlocks blocks) {
  roi &= cv::Rect(0, 0, now.cols, now.rows);
  CV_Assert(now.size() == background.size());
  CV_Assert(mask.empty() || mask.size() == roi.size());
  if (now.type() == CV_8UC1)
    return compare_with_background<std::uint8_t>(now, background, roi, mask, blocks);
  CV_Assert(now.type() == CV_32FC1);
  return compare_with_background<float>(now, background, roi, mask, blocks);
}

namespace {

// Whether the set pixels on a line form one run, ignoring gaps of up to max_gap pixels.
template <typename At>
bool one_run(int length, At at, int max_gap) {
  int runs = 0, last_set = -(max_gap + 2);
  for (int i = 0; i < length; ++i)
    if (at(i)) {
      if (i - last_set - 1 > max_gap) ++runs;
      last_set = i;
    }
  return runs <= 1;
}

}  // namespace

int convex_lines(const cv::Mat1b& mask, int max_gap_px) {
  int good = 0;
  for (int k = 1; k <= 5; ++k) {
    const int row = std::min(mask.rows - 1, k * mask.rows / 6);
    const int col = std::min(mask.cols - 1, k * mask.cols / 6);
    good += one_run(
        mask.cols, [&](int i) { return mask(row, i) != 0; }, max_gap_px);
    good += one_run(
        mask.rows, [&](int i) { return mask(i, col) != 0; }, max_gap_px);
  }
  return good;
}

std::vector<Candidate> candidates_of(const cv::Mat1b& foreground, int min_pixels, int merge_gap_px,
                                     ComponentScratch& scratch) {
  std::vector<Candidate> out;
  if (cv::countNonZero(foreground) == 0) return out;
  // Outer contours give each 8-connected component's box in one pass over the mask, far faster
  // than labelling every pixel of a sparse 1080p mask.
  cv::findContours(foreground, scratch.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  // Specks far below the minimum cannot make a candidate alone; dropping them first keeps the
  // merge cheap and keeps scattered noise from adding up to a region.
  const int speck = std::max(2, min_pixels / 4);
  std::vector<cv::Rect> boxes;
  for (const auto& contour : scratch.contours) {
    const cv::Rect box = cv::boundingRect(contour);
    if (box.area() >= speck) boxes.push_back(box);
  }
  constexpr std::size_t kMaxGroups = 400;
  if (boxes.size() > kMaxGroups) {
    std::partial_sort(boxes.begin(), boxes.begin() + kMaxGroups, boxes.end(),
                      [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
    boxes.resize(kMaxGroups);
  }
  // Merge boxes that, grown by the gap, touch; repeat until nothing changes. After the merge the
  // grown boxes are disjoint, so each box holds the pixels of its own group only (and specks).
  // Each pass lets a box absorb every later box it touches as it grows; a box it came to touch
  // only by growing, earlier in the list, is caught by the next pass. The groups do not depend
  // on the order of the merges, and each keeps the place of its first box.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (std::size_t j = i + 1; j < boxes.size();) {
        if ((grown_by(boxes[i], merge_gap_px) & boxes[j]).empty()) {
          ++j;
          continue;
        }
        boxes[i] |= boxes[j];
        boxes.erase(boxes.begin() + std::ptrdiff_t(j));
        merged = true;
      }
  }
  for (const auto& box : boxes) {
    Candidate c;
    c.bbox = box;
    c.mask = foreground(box).clone();
    c.pixel_count = cv::countNonZero(c.mask);
    if (c.pixel_count >= min_pixels) out.push_back(std::move(c));
  }
  return out;
}

void mark_sky_from_top(const cv::Mat& bgr, const SkyLikeParams& params, cv::Mat1b& out,
                       std::uint8_t value) {
  CV_Assert(bgr.type() == CV_8UC3 && out.size() == bgr.size());
  const int stop = std::max(1, int(params.end_px));
  for (int u = 0; u < bgr.cols; ++u) {
    int misses = 0;
    for (int v = 0; v < bgr.rows && misses < stop; ++v) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      const int b = p[0], g = p[1], r = p[2];
      const bool bluish = b - r >= params.blue_margin && b >= g;
      const bool cloud = (r + g + b) / 3 >= params.cloud_brightness_min &&
                         std::max({r, g, b}) - std::min({r, g, b}) < params.cloud_spread_max;
      if (bluish || cloud) {
        misses = 0;
        out(v, u) = value;
      } else {
        ++misses;
      }
    }
  }
}

void running_mean_q8(const cv::Mat1b& frame, double weight_new, cv::Mat1w& mean) {
  if (mean.size() != frame.size() || !(weight_new < 1)) {
    frame.convertTo(mean, CV_16U, kGreyFixedOne);
    return;
  }
  // M += w (256 I - M), w in 1/32768 (so that the product fits 32 bits), rounded to nearest:
  // plain integer arithmetic, which the compiler vectorises.
  const std::int32_t w = std::int32_t(std::lround(weight_new * 32768));
  for (int v = 0; v < frame.rows; ++v) {
    const std::uint8_t* __restrict in = frame.ptr(v);
    std::uint16_t* __restrict m = mean.ptr<std::uint16_t>(v);
    for (int u = 0; u < frame.cols; ++u) {
      const std::int32_t step = ((std::int32_t(in[u]) << kGreyFixedShift) - std::int32_t(m[u])) * w;
      m[u] = std::uint16_t(std::int32_t(m[u]) + ((step + 16384) >> 15));
    }
  }
}

}  // namespace vigil::detect
