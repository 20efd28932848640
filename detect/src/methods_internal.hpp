#pragma once
// The factories of the three methods (methods.cpp dispatches to them).

#include "vigil/detect/methods.hpp"

namespace vigil::detect {

std::unique_ptr<Detector> make_method1(const DetectorConfig& config, const SceneMaps& maps);
std::unique_ptr<Detector> make_method2(const DetectorConfig& config, const SceneMaps& maps);
std::unique_ptr<Detector> make_method3(const DetectorConfig& config, const SceneMaps& maps);
std::vector<std::pair<std::string, double>> method1_parameters(
    const std::map<std::string, double>& overrides);
std::vector<std::pair<std::string, double>> method2_parameters(
    const std::map<std::string, double>& overrides);
std::vector<std::pair<std::string, double>> method3_parameters(
    const std::map<std::string, double>& overrides);

}  // namespace vigil::detect
