// Frame-to-frame association of candidate regions (vigil/detect/tracker.hpp).
#include <catch2/catch.hpp>

#include "vigil/detect/tracker.hpp"

using vigil::detect::Track;
using vigil::detect::Tracker;

TEST_CASE("a region keeps its track from frame to frame, a new one starts its own", "[detect]") {
  Tracker tracker;
  const int plume = tracker.associate({cv::Rect(100, 100, 10, 20)})[0]->id;
  const std::vector<Track*> next = tracker.associate({cv::Rect(300, 50, 8, 8), {101, 98, 12, 22}});
  CHECK(next[1]->id == plume);
  CHECK(next[0]->id != plume);
  // Gone for more than max_misses (2) frames, the track is forgotten.
  for (int k = 0; k < 3; ++k)
    tracker.associate({});
  CHECK(tracker.associate({cv::Rect(101, 98, 12, 22)})[0]->id != plume);
}

TEST_CASE("a band of change over a small plume does not take the plume's track", "[detect]") {
  Tracker tracker;
  Track* plume = tracker.associate({cv::Rect(300, 340, 30, 10)})[0];
  plume->alarmed = true;
  const int plume_id = plume->id;
  // Next frame: the plume's own region, and a frame-wide band (an illumination change on the
  // horizon) that covers it whole. By raw overlap both tie at the plume's grown box, and the
  // larger band would be served first.
  const std::vector<Track*> next =
      tracker.associate({cv::Rect(0, 320, 1200, 150), cv::Rect(302, 339, 31, 11)});
  CHECK(next[1]->id == plume_id);
  CHECK(next[1]->alarmed);
  CHECK(next[0]->id != plume_id);
  CHECK_FALSE(next[0]->alarmed);
}

namespace {
// A plume; then its pixels are part of one frame-wide region (an exposure step), whose grown box
// overlaps the plume's by 38 x 18 px of a 1208 x 158-px union, an IoU of 0.004; then the plume is
// seen alone again beside what is left of the band.
const cv::Rect plume_box(300, 340, 30, 10), band_box(0, 320, 1200, 150);
const std::vector<cv::Rect> after = {cv::Rect(0, 330, 1200, 140), cv::Rect(301, 339, 31, 11)};
}  // namespace

TEST_CASE("a band of change that swallows a plume's region does not end the plume's track",
          "[detect]") {
  Tracker tracker;
  Track* plume = tracker.associate({plume_box})[0];
  plume->alarmed = true;
  const int plume_id = plume->id;
  const Track* band = tracker.associate({band_box})[0];
  CHECK(band->id == plume_id);  // the merged region carries the track, and its alarm
  const std::vector<Track*> next = tracker.associate(after);
  CHECK(next[1]->id == plume_id);
  CHECK(next[1]->alarmed);
  CHECK(next[0]->id != plume_id);
  // Without the merge floor the band's box would be the track's, and its remainder would take it.
  Tracker unfloored(4, 2, 0.0);
  const int unfloored_id = unfloored.associate({plume_box})[0]->id;
  unfloored.associate({band_box});
  CHECK(unfloored.associate(after)[0]->id == unfloored_id);
}

TEST_CASE("a track keeps its box through at most max_misses merged frames in a row", "[detect]") {
  Tracker two_frames;  // max_misses 2
  const int id = two_frames.associate({plume_box})[0]->id;
  for (int k = 0; k < 2; ++k)
    two_frames.associate({band_box});
  CHECK(two_frames.associate(after)[1]->id == id);
  // A third merged frame in a row: the region is no longer a plume swallowed for a moment, and
  // the track follows it.
  Tracker three_frames;
  const int id3 = three_frames.associate({plume_box})[0]->id;
  for (int k = 0; k < 3; ++k)
    three_frames.associate({band_box});
  CHECK(three_frames.associate(after)[0]->id == id3);
}

TEST_CASE("a track knows for how long its region has kept its box and pixel count", "[detect]") {
  Track track;
  CHECK(track.still_run().observations == 0);
  const cv::Rect box(187, 431, 6, 7);
  track.record({0.0, 7, 9.3, 434, cv::Rect(187, 434, 6, 4)});
  track.record({1.0, 10, 9.3, 434, box});
  CHECK(track.still_run().observations == 1);
  CHECK(track.still_run().span_s == 0);
  for (int t = 2; t <= 14; ++t)
    track.record({double(t), 10, 9.3, 434, box});
  CHECK(track.still_run().observations == 14);
  CHECK(track.still_run().span_s == Approx(13.0));  // seconds 1 to 14
  track.record({15.0, 11, 9.3, 434, box});          // one pixel more: it moves again
  CHECK(track.still_run().observations == 1);
  CHECK(track.still_run().span_s == 0);
  // A run longer than the history it keeps: a far patch of lasting change holds still for minutes.
  const int longest = int(Track::kHistory) * 3;
  for (int t = 16; t < 15 + longest; ++t)
    track.record({double(t), 11, 9.3, 434, box});
  CHECK(track.history.size() == Track::kHistory);
  CHECK(track.still_run().observations == longest);
  CHECK(track.still_run().span_s == Approx(longest - 1.0));
}

TEST_CASE("a track knows when its region comes back to an outline it had just left", "[detect]") {
  Track track;
  const cv::Rect tall(187, 431, 6, 7), flat(187, 434, 6, 4);
  track.record({0.0, 10, 9.3, 434, tall});
  track.record({1.0, 7, 9.3, 435, flat});
  CHECK_FALSE(track.returned(4));  // two observations: nothing to come back to
  track.record({2.0, 10, 9.3, 434, tall});
  CHECK(track.returned(4));        // tall, flat, tall: the patch of seed 2's clear19
  CHECK_FALSE(track.returned(1));  // ... but not within the one observation before
  track.record({3.0, 10, 9.3, 434, tall});
  CHECK(track.returned(4));  // held since, the flip is still in the window
  CHECK_FALSE(track.returned(2));
  // A plume grows: one pixel more, or the same count in a box one row taller, is a new outline.
  Track plume;
  for (int t = 0; t < 6; ++t)
    plume.record({double(t), 10 + t, 9.3, 434, cv::Rect(187, 431 - t / 2, 6, 7 + t / 2)});
  CHECK_FALSE(plume.returned(6));
  plume.record({6.0, 15, 9.3, 434, cv::Rect(187, 428, 6, 10)});  // the count of t = 5, taller
  CHECK_FALSE(plume.returned(6));
  // Held still (the frozen rule's case) is not a return: nothing different lies between.
  Track still;
  for (int t = 0; t < 5; ++t)
    still.record({double(t), 10, 9.3, 434, tall});
  CHECK_FALSE(still.returned(4));
}

TEST_CASE("a raised alarm's track keeps the foot its region stood on land", "[detect]") {
  using vigil::detect::kKeptFootFrames;
  using vigil::detect::kKeptFootRisePx;
  Track track;
  const cv::Rect on_shore(100, 90, 10, 20);  // lowest row 109
  const auto lifted = [&](int rise_px, int shift_x) {
    return cv::Rect(on_shore.x + shift_x, on_shore.y - rise_px, on_shore.width, on_shore.height);
  };
  for (int k = 1; k < kKeptFootFrames; ++k)
    track.keep_foot(on_shore, true, 0.4);
  CHECK_FALSE(track.stands_on_kept_foot(lifted(2, 0)));  // a glint's frame or two on a shore
  track.keep_foot(lifted(3, 0), false, 0.0);             // frames off the land do not count
  CHECK_FALSE(track.stands_on_kept_foot(lifted(2, 0)));
  track.keep_foot(on_shore, true, 0.4);
  REQUIRE(track.kept_foot->frames == kKeptFootFrames);
  CHECK(track.kept_foot->fri == 0.4);
  CHECK(track.stands_on_kept_foot(lifted(kKeptFootRisePx, 0)));
  CHECK(track.stands_on_kept_foot(lifted(-5, 0)));  // lower still: nearer the ground
  CHECK_FALSE(track.stands_on_kept_foot(lifted(kKeptFootRisePx + 1, 0)));
  CHECK(track.stands_on_kept_foot(lifted(2, 9)));         // shares column 109
  CHECK_FALSE(track.stands_on_kept_foot(lifted(2, 10)));  // beside it
  // The foot follows the newest frame on land.
  track.keep_foot(lifted(0, 30), true, 0.5);
  CHECK_FALSE(track.stands_on_kept_foot(lifted(2, 0)));
  CHECK(track.stands_on_kept_foot(lifted(2, 30)));
}

TEST_CASE("a region split off a track's region takes the ground its parent stood on", "[detect]") {
  Tracker tracker;
  // A plume's region on the shore: 25 frames on burnable land, its source at (200, 412).
  Track* plume = tracker.associate({cv::Rect(160, 386, 60, 28)})[0];
  for (int k = 0; k < 25; ++k)
    plume->stood_on_land(0.56);
  plume->lowest_ground_px = cv::Point(200, 412);
  plume->alarmed = true;
  const int plume_id = plume->id;
  // The wind tears it in two: its base stays on the shore, its drifted part lies over the lake,
  // and a glint far off on the lake appears at the same time.
  const std::vector<Track*> next = tracker.associate(
      {cv::Rect(183, 398, 30, 15), cv::Rect(153, 386, 26, 14), cv::Rect(600, 420, 4, 3)});
  REQUIRE(next[0]->id == plume_id);  // the base overlaps the plume's box most
  const Track& drifted = *next[1];
  CHECK(drifted.id != plume_id);
  CHECK(drifted.land_frames == 25);
  CHECK(drifted.land_fri == 0.56);
  REQUIRE(drifted.lowest_ground_px);
  CHECK(*drifted.lowest_ground_px == cv::Point(200, 412));
  CHECK(drifted.kept_land_risk(cv::Rect(153, 386, 26, 14), 0.1) == 0.56);
  // Alarm and history are its own.
  CHECK_FALSE(drifted.alarmed);
  CHECK(drifted.history.empty());
  // The glint overlaps no track: it starts with no ground of its own.
  const Track& glint = *next[2];
  CHECK(glint.land_frames == 0);
  CHECK_FALSE(glint.lowest_ground_px);
  CHECK_FALSE(glint.kept_land_risk(cv::Rect(600, 420, 4, 3), 0.0));
}
