#pragma once
// The factories of the three methods (methods.cpp dispatches to them).

#include "vigil/detect/methods.hpp"

namespace vigil::detect {

std::unique_ptr<Detector> make_method1(const DetectorConfig& config, const SceneMaps& maps);
std::unique_ptr<Detector> make_method2(const DetectorConfig& config, const SceneMaps& maps);
std::unique_ptr<Detector> make_method3(const DetectorConfig& config, const SceneMaps& maps);
std::vector<std::pair<std::string, double>> method1_parameters();
std::vector<std::pair<std::string, double>> method2_parameters();
std::vector<std::pair<std::string, double>> method3_parameters();

}  // namespace vigil::detect
