#pragma once
// The fire-risk layers file (TOML, docs/FIRE_RISK.md): which GIS layers feed the micro-location
// fire risk index, their weights and ramps, and the weather factor.

#include <string>

#include "vigil/maps/fire_risk.hpp"
#include "vigil/maps/fire_risk_layers.hpp"

namespace vigil::host {

struct RiskLayersConfig {
  std::string path;
  maps::FireRiskLayers layers;
  maps::WeatherFactorModel weather;
  std::string content_hash;  // of the file's text and the named inputs' sizes and times
};

RiskLayersConfig parse_risk_layers_file(const std::string& path);
RiskLayersConfig parse_risk_layers_text(const std::string& text,
                                        const std::string& path_for_messages);

}  // namespace vigil::host
