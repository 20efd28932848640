#pragma once
// Where a region's smoke rises, for the alarm an operator acts on: its ground point.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "vigil/detect/detector.hpp"

namespace vigil::detect {

// Sets the region's ground point (Region::ground_px) to the ground pixel p of the maps, with
// its distance and, when the maps have them, its latitude and longitude.
void set_ground_point(const SceneMaps& maps, cv::Point p, Region& region);

// How far below a region's box (rows) and beside it (columns) the lower piece of its plume may
// begin, px (our choice, measured on seeds 1-8, docs/DETECTORS.md "Ground point").
inline constexpr int kPlumePieceGapPx = 24;

// The first land pixel below the water pixel p, down its column through water only and within
// reach_px; none when p is not water. Fire does not burn on water: smoke seen against a lake
// rises from the shore (or crest) below it.
std::optional<cv::Point> land_below_water(const SceneMaps& maps, cv::Point p, int reach_px);

// Whether more of the region's pixels show water than land (measure_region counts them).
bool mostly_water(const Region& region);

// A region with no ground pixel (all sky, or beyond the DEM; measured[i] false for
// regions[i]) standing on a piece below it - a measured region, not mostly water, whose box
// begins within kPlumePieceGapPx below the region's box and lies within kPlumePieceGapPx beside
// it, and whose ground point lies below the region's box (the lowest such) - is the body of
// that piece's plume, seen against the sky: it takes the piece's distances, risk, foot risk and
// ground point (not the piece's standing on land: foot_on_land stays false), and its area is its
// pixel count at the piece's conservative coverage per pixel (§5's min coverage, at which
// measure_region counts a plume's sky pixels when both lie in one region). Its measured[i] turns
// true. Only measured regions lend: a measure is not passed on. Returns each region's lender
// (nullopt for a region that took no measure).
std::vector<std::optional<std::size_t>> measure_sky_pieces(std::vector<Region>& regions,
                                                           std::vector<bool>& measured);

// The §5 area of the plume each region belongs to: a piece that lent its measure and the sky
// pieces that took it are one plume split by the segmentation, and each counts all of their
// areas (area_min_m2, all at the piece's min coverage per pixel, so the sum is §5's
// min coverage x pixel count over their union). A region in no such plume counts its own.
std::vector<double> plume_areas_m2(const std::vector<Region>& regions,
                                   const std::vector<std::optional<std::size_t>>& lender);

// A region with no ground pixel that the sky pieces left unmeasured (measured[i] false) and that
// stands on the skyline - below some column's lowest region pixel, within gap_px down through
// sky, lies terrain - is smoke rising from that skyline or from behind it (a nearer plume shows
// its base against the terrain in front, unless the background has learnt it), so it is
// measured at the skyline: at the terrain pixel of the smallest coverage among its columns', its
// area is its pixel count at that coverage (conservative, as §5's min coverage, for smoke at the
// skyline or behind it), and its distances, risk, foot risk and ground point are that pixel's
// (foot_on_land stays false, as for a sky piece). Its measured[i] turns true. gap_px 0: none is
// measured.
void measure_on_skyline(const SceneMaps& maps, std::vector<Region>& regions,
                        std::vector<bool>& measured, int gap_px);

// A plume seen in front of terrain far behind it is often segmented in pieces, and its base
// fades from the foreground as the background learns it; the region's own lowest pixel then
// shows the terrain behind the smoke (a 0.5 km plume's piece "at 14 km"). Three corrections, in
// this order, each only ever moving the ground point lower in the image:
// - The piece below. Smoke stands in front of everything it covers, so its source cannot be
//   farther than the ground at the foot of the piece below it. Each region takes the ground
//   point of the region whose ground point is lower and nearer, whose box begins within
//   kPlumePieceGapPx below its box and lies within kPlumePieceGapPx beside it (the lowest
//   such), and so on down the chain. Regions mostly on water are no such piece: glitter
//   sparkles next to a shore fire's plume.
// - The track's lowest. Smoke rises from a fixed source: the lowest own ground point the
//   region's track has had (track_lowest[i] for regions[i]; empty = none kept) is taken when it
//   lies lower still.
// - The shore. Fire does not burn on water: a ground point on water moves down its column to
//   the first terrain pixel within kPlumePieceGapPx. A region mostly on water (a shore fire's
//   plume seen against the lake behind it) takes this one alone: glitter next to it would lend
//   it a piece or an earlier foot on the near land.
// Only the ground point, its distance and position move; areas, distances and risk stay the
// region's own, and no detection decision reads this (it runs after them).
void place_ground_points(const SceneMaps& maps, std::vector<Region>& regions,
                         const std::vector<std::optional<cv::Point>>& track_lowest = {});

}  // namespace vigil::detect
