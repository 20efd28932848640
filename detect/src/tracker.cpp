#include "vigil/detect/tracker.hpp"

#include "vigil/detect/image_ops.hpp"

#include <algorithm>

namespace vigil::detect {

const Observation* Track::before(double t_s, double window_s) const {
  for (auto it = history.rbegin(); it != history.rend(); ++it)
    if (t_s - it->t_s >= window_s) return &*it;
  return nullptr;
}

void Track::record(const Observation& o) {
  if (history.empty() || !history.back().same_outline(o)) {
    still_observations_ = 0;
    still_since_t_s_ = o.t_s;
  }
  ++still_observations_;
  history.push_back(o);
  if (history.size() > kHistory) history.pop_front();
}

Track::StillRun Track::still_run() const {
  if (history.empty()) return {};
  return {still_observations_, history.back().t_s - still_since_t_s_};
}

bool Track::returned(std::size_t window) const {
  if (history.size() < 3) return false;
  const Observation& now = history.back();
  bool changed = false;
  const std::size_t oldest = history.size() - 1 - std::min(window, history.size() - 1);
  for (std::size_t k = history.size() - 1; k-- > oldest;) {
    if (!history[k].same_outline(now))
      changed = true;
    else if (changed)
      return true;
  }
  return false;
}

void Track::stood_on_land(double foot_fri) {
  ++land_frames;
  land_fri = foot_fri;
}

void Track::descend_from(const Track& parent) {
  land_frames = parent.land_frames;
  land_fri = parent.land_fri;
  lowest_ground_px = parent.lowest_ground_px;
}

std::optional<double> Track::kept_land_risk(const cv::Rect& box, double min_fri) const {
  if (stands_on_kept_foot(box) && kept_foot->fri >= min_fri) return kept_foot->fri;
  if (land_frames >= kSettledLandFrames) return land_fri;
  return std::nullopt;
}

bool Track::stands_on_kept_foot(const cv::Rect& box) const {
  if (!kept_foot || kept_foot->frames < kKeptFootFrames) return false;
  const bool shares_a_column =
      box.x <= kept_foot->right_x && box.x + box.width - 1 >= kept_foot->left_x;
  return shares_a_column && box.y + box.height - 1 >= kept_foot->bottom_y - kKeptFootRisePx;
}

void Track::keep_foot(const cv::Rect& box, bool foot_on_land, double foot_fri) {
  if (!foot_on_land) return;
  const int frames = kept_foot ? kept_foot->frames + 1 : 1;
  kept_foot = Foot{box.y + box.height - 1, box.x, box.x + box.width - 1, foot_fri, frames};
}

std::vector<Track*> Tracker::associate(const std::vector<cv::Rect>& boxes) {
  const auto grow = [&](const cv::Rect& r) { return grown_by(r, margin_px_); };
  // Every overlapping (box, track) pair by the intersection over union of the grown boxes, the
  // best first. Our choice over the raw intersection: a scene-wide band of change that covers a
  // small plume's box overlaps it by the whole box, as the plume's own next region does, and
  // would otherwise take its track (and its raised alarm) away from it.
  struct Pair {
    double iou;
    std::size_t box, track;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      const cv::Rect a = grow(boxes[i]), b = grow(tracks_[k]->bbox);
      const double overlap = (a & b).area();
      if (overlap > 0) pairs.push_back({overlap / (a.area() + b.area() - overlap), i, k});
    }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const Pair& x, const Pair& y) { return x.iou > y.iou; });
  std::vector<Track*> out(boxes.size(), nullptr);
  std::vector<double> out_iou(boxes.size(), 1.0);
  std::vector<bool> taken(tracks_.size(), false);
  for (const Pair& p : pairs)
    if (!out[p.box] && !taken[p.track]) {
      taken[p.track] = true;
      out[p.box] = tracks_[p.track].get();
      out_iou[p.box] = p.iou;
    }
  // A box left without a track whose grown box overlaps a track's has split off that track's
  // region (the track went to a box that overlaps it more): its parent, the one it overlaps most.
  std::vector<const Track*> parent(boxes.size(), nullptr);
  for (const Pair& p : pairs)
    if (!out[p.box] && !parent[p.box]) parent[p.box] = tracks_[p.track].get();
  for (std::size_t k = 0; k < tracks_.size(); ++k)
    if (!taken[k]) {
      ++tracks_[k]->misses;
      tracks_[k]->passes = 0;
    }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const auto& t) { return t->misses > max_misses_; }),
                tracks_.end());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (!out[i]) {
      tracks_.push_back(std::make_unique<Track>());
      tracks_.back()->id = next_id_++;
      // The parent was taken this frame, so it is not among the forgotten tracks.
      if (parent[i]) tracks_.back()->descend_from(*parent[i]);
      out[i] = tracks_.back().get();
    }
    // A box that continues its track by an IoU below the merge floor is mostly the track's region
    // swallowed by a much larger one (a frame-wide exposure step or cloud light over a plume):
    // it carries the track, alarm and all, but the next frame's regions are matched against the
    // track's own box, as after a miss, so that the plume seen alone again takes its track back
    // (and a large region left as a small fragment keeps its box for as long).
    if (out_iou[i] < merge_iou_ && out[i]->merged_frames < max_misses_) {
      ++out[i]->merged_frames;
    } else {
      out[i]->bbox = boxes[i];
      out[i]->merged_frames = 0;
    }
    out[i]->misses = 0;
  }
  return out;
}

}  // namespace vigil::detect
