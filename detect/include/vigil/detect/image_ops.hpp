#pragma once
// Image measurements shared by the methods: luminance and chrominance planes, single-level 2-D
// wavelet energy, the convexity test, connected components grouped into candidate regions.

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace vigil::detect {

struct ColourScratch {
  cv::Mat half, ycrcb, cr, cb;
};
// Y (luma) and, at half resolution ((w + 1) / 2 x (h + 1) / 2), the chroma saturation
// |Cb - 128| + |Cr - 128| (0 = grey) of an 8-bit BGR frame.
void luma_and_chroma(const cv::Mat& bgr, cv::Mat1b& luma, cv::Mat1b& chroma_saturation,
                     ColourScratch& scratch);

// Where a per-pixel choice holds, as column runs [start, end) per row: a few per row, where a
// 1080p mask would hold 2 MB. Empty: nowhere.
using ColumnRuns = std::vector<std::vector<cv::Range>>;
// The runs of a mask's non-zero pixels, row by row.
ColumnRuns column_runs(const cv::Mat1b& mask);
// Whether pixel p lies in one of the runs of its row (false for empty runs or a row beyond them).
bool in_runs(const ColumnRuns& runs, cv::Point p);

// Per row, the runs of pixels that share one value other than `skip`, left to right: a map
// that is constant over long stretches (a quantised function of the distance), kept in a few
// bytes a run instead of four a pixel.
struct ValueRun {
  cv::Range columns;
  float value = 0;
};
using ValueRuns = std::vector<std::vector<ValueRun>>;
ValueRuns value_runs(const cv::Mat1f& values, float skip);

// Grey levels in 16-bit fixed point, 1/256 of a grey level per unit (up to 256 grey): Method 3's
// running mean and the thin-change test's threshold are kept so, at half a float plane's memory.
inline constexpr int kGreyFixedShift = 8;
inline constexpr float kGreyFixedOne = float(1 << kGreyFixedShift);

// The running mean M_n = a M_n-1 + (1 - a) I_n of 8-bit frames, kept in 16 bits in 1/256 of a
// grey level (half a float plane's memory; within 1/256 grey of the float mean): `mean` is
// set to I_n on the first frame (empty or of another size), or when weight_new is 1.
void running_mean_q8(const cv::Mat1b& frame, double weight_new, cv::Mat1w& mean);

// Which 2x2 blocks of a region the wavelet energy sums over: those that hold a pixel of its mask,
// or only those inside it a pixel away from its outline (the mask eroded by a pixel, 4-connected),
// which leave out the step at the region's outline.
enum class WaveletBlocks { touching, interior };

// High-frequency energy of one level of the Haar transform (A.1 step 2): the sum of
// LH^2 + HL^2 + HH^2 over the 2x2 blocks of roi that hold a pixel of mask (roi-sized, may be
// empty = all), or that lie in its interior. Works on 8-bit or float images.
double wavelet_energy(const cv::Mat& image, cv::Rect roi, const cv::Mat1b& mask,
                      WaveletBlocks blocks = WaveletBlocks::touching);
// The number of 2x2 blocks wavelet_energy() sums over, for a per-block noise floor.
int wavelet_blocks(cv::Rect roi, const cv::Mat1b& mask,
                   WaveletBlocks blocks = WaveletBlocks::touching);
// A region's wavelet energy in `now` against `background` (A.1 step 2, A.3's texture clue) over
// the blocks given, summed in one pass over them, with the number of those blocks.
struct WaveletComparison {
  double energy_now = 0, energy_background = 0;
  int blocks = 0;
  // e_n / e_b, or nothing where the background is flat (below floor_per_block grey^2 per
  // block), where the ratio tells nothing of translucency.
  std::optional<double> ratio(double floor_per_block) const {
    if (energy_background < floor_per_block * blocks) return std::nullopt;
    return energy_now / energy_background;
  }
};
WaveletComparison compare_wavelet_energy(const cv::Mat& now, const cv::Mat& background,
                                         cv::Rect roi, const cv::Mat1b& mask, WaveletBlocks blocks);

// The mean of frame - background over the pixels of mask (roi-sized) in roi, grey levels: how
// much a region lightens (> 0) or darkens (< 0) what lies behind it.
double mean_lift_grey(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect roi,
                      const cv::Mat1b& mask);

// How consistently the pixels of mask (roi-sized) in roi change one way: the mean of
// d = frame - background - offset_grey over the mean of |d|, in [-1, 1]: 1 where every pixel
// lightens, -1 where every one darkens, near 0 where as much lightens as darkens (an edge that
// moved, a texture that changed); 0 where nothing changed.
double change_coherence(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect roi,
                        const cv::Mat1b& mask, double offset_grey);

// The mean of frame - background over the ring between box grown by inner_px and by outer_px,
// clipped to the image, grey levels (0 when the ring is empty).
double mean_change_around(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect box,
                          int inner_px, int outer_px);

// The share (0..1) of the change frame - background over the pixels of mask (roi-sized) in roi
// that a shift of the background explains: the least-squares fit of the change to the
// background's gradients, d = -(gx dx + gy dy), as Lucas-Kanade linearises a small motion.
// 0 where the background has no gradient to shift.
double shift_explained_share(const cv::Mat1b& frame, const cv::Mat1f& background, cv::Rect roi,
                             const cv::Mat1b& mask);

// Calls at(x, y) with each column x of a 0/255 mask that holds a pixel and the row y of its
// lowest one: a region's foot, where smoke rises from the ground (the FRI rule, Method 3's
// silhouette). Stops early when at() returns true; returns whether one did.
template <typename At>
bool any_column_foot(const cv::Mat1b& mask, At at) {
  for (int x = 0; x < mask.cols; ++x)
    for (int y = mask.rows - 1; y >= 0; --y)
      if (mask(y, x)) {
        if (at(x, y)) return true;
        break;
      }
  return false;
}

// The sky seen from the top of an 8-bit BGR frame, told by its colours alone (no maps): per
// column, the run of sky-like pixels from the top row, bluish or bright and grey as clouds are,
// that ends at the first end_px pixels down the column that are neither. Distant hazy ridges look
// like sky too. Method 3's standard context and the stabiliser's windows (our choice).
struct SkyLikeParams {
  double blue_margin = 8;  // grey levels of blue above red, with blue not below green
  // A cloud: mean of the channels at least this, grey levels, with the channels within spread.
  double cloud_brightness_min = 170, cloud_spread_max = 30;
  double end_px = 3;
};
// Sets out (bgr-sized, 8-bit, allocated by the caller) to value where that sky is, and leaves
// every other pixel as it was.
void mark_sky_from_top(const cv::Mat& bgr, const SkyLikeParams& params, cv::Mat1b& out,
                       std::uint8_t value);

// A.1 step 5: of 5 equally spaced horizontal and 5 vertical lines across the mask, how many cross
// the region in one run (gaps of up to max_gap_px pixels are ignored).
int convex_lines(const cv::Mat1b& mask, int max_gap_px = 2);

// A box grown by px on every side (shrunk for negative px).
inline cv::Rect grown_by(const cv::Rect& box, int px) {
  return {box.x - px, box.y - px, box.width + 2 * px, box.height + 2 * px};
}

struct Candidate {
  cv::Rect bbox;
  cv::Mat1b mask;  // bbox-sized, 255 inside
  int pixel_count = 0;
};

// 8-connected components of a 0/255 mask with at least min_pixels pixels; components whose boxes
// are within merge_gap_px of each other are one candidate (a plume torn by noise stays one).
// The scratch keeps the contour buffers from frame to frame.
struct ComponentScratch {
  std::vector<std::vector<cv::Point>> contours;
};
std::vector<Candidate> candidates_of(const cv::Mat1b& foreground, int min_pixels, int merge_gap_px,
                                     ComponentScratch& scratch);

}  // namespace vigil::detect
