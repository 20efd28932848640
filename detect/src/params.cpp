#include "vigil/detect/params.hpp"

#include <cmath>
#include <stdexcept>

namespace vigil::detect {

void ParamTable::set(const std::string& name, double value) {
  for (auto& [n, p] : entries_)
    if (n == name) {
      if (!std::isfinite(value))
        throw std::invalid_argument("parameter " + name + " must be a finite number");
      *p = value;
      return;
    }
  std::string known;
  for (const auto& e : entries_)
    known += (known.empty() ? "" : ", ") + e.first;
  throw std::invalid_argument("unknown parameter '" + name + "'; known: " + known);
}

void ParamTable::apply(const std::map<std::string, double>& overrides) {
  for (const auto& [name, value] : overrides)
    set(name, value);
}

std::vector<std::pair<std::string, double>> ParamTable::values() const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [n, p] : entries_)
    out.emplace_back(n, *p);
  return out;
}

ParamTable AdaptationParams::table() {
  ParamTable t;
  t.add("blur_max_px", &blur_max_px);
  t.add("blur_sway_amplitude_m", &blur_sway_amplitude_m);
  t.add("blur_reference_quantile", &blur_reference_quantile);
  t.add("edge_radius_px", &edge_radius_px);
  t.add("edge_distance_ratio", &edge_distance_ratio);
  t.add("far_thin_box_px", &far_thin_box_px);
  t.add("far_thin_box_from_m", &far_thin_box_from_m);
  t.add("far_growth_span_s", &far_growth_span_s);
  t.add("slow_background_from_m", &slow_background_from_m);
  t.add("slow_background_max", &slow_background_max);
  t.add("far_report_frame", &far_report_frame);
  t.add("far_context_release", &far_context_release);
  t.add("far_min_height_px", &far_min_height_px);
  t.add("candidate_floor_px", &candidate_floor_px);
  t.add("min_area_of_track", &min_area_of_track);
  t.add("sky_piece_measure", &sky_piece_measure);
  t.add("plume_piece_area", &plume_piece_area);
  t.add("skyline_foot_gap_px", &skyline_foot_gap_px);
  t.add("water_foot_lift_max_m", &water_foot_lift_max_m);
  t.add("growth_window_s", &growth_window_s);
  t.add("still_outline_cells", &still_outline_cells);
  t.add("smoke_speed_min_m_s", &smoke_speed_min_m_s);
  t.add("fri_min", &fri_min);
  return t;
}

}  // namespace vigil::detect
