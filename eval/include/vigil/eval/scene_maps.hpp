#pragma once
// A preset's maps from a map store, in the form the detectors take (detect::SceneMaps).

#include <filesystem>
#include <string>

#include "vigil/detect/detector.hpp"

namespace vigil::eval {

// The latest geometry and (when stored) fire-risk layers of camera/preset; fri stays empty
// without a fire-risk set. Throws storage::StorageError when the store, preset or a layer is
// missing or corrupt.
detect::SceneMaps load_scene_maps(const std::filesystem::path& db_path, const std::string& camera,
                                  const std::string& preset);

}  // namespace vigil::eval
