#include "vigil/detect/tracker.hpp"

#include <algorithm>
#include <numeric>

namespace vigil::detect {

const Observation* Track::before(double t_s, double window_s) const {
  for (auto it = history.rbegin(); it != history.rend(); ++it)
    if (t_s - it->t_s >= window_s) return &*it;
  return nullptr;
}

void Track::record(const Observation& o) {
  history.push_back(o);
  if (history.size() > kHistory) history.pop_front();
}

std::vector<Track*> Tracker::associate(const std::vector<cv::Rect>& boxes) {
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return boxes[a].area() > boxes[b].area(); });
  std::vector<Track*> out(boxes.size(), nullptr);
  std::vector<bool> taken(tracks_.size(), false);
  const auto grow = [&](cv::Rect r) {
    return cv::Rect(r.x - margin_px_, r.y - margin_px_, r.width + 2 * margin_px_,
                    r.height + 2 * margin_px_);
  };
  for (std::size_t i : order) {
    int best = -1, best_overlap = 0;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
      if (taken[k]) continue;
      const int overlap = (grow(boxes[i]) & grow(tracks_[k]->bbox)).area();
      if (overlap > best_overlap) {
        best_overlap = overlap;
        best = int(k);
      }
    }
    if (best >= 0) {
      taken[std::size_t(best)] = true;
      out[i] = tracks_[std::size_t(best)].get();
    }
  }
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
      out[i] = tracks_.back().get();
    }
    out[i]->bbox = boxes[i];
    out[i]->misses = 0;
  }
  return out;
}

}  // namespace vigil::detect
