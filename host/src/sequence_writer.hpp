#pragma once
// Writing a rendered sequence as a dataset (frames as JPEG, masks as PNG, manifest).

#include <filesystem>
#include <string>

#include "vigil/eval/dataset.hpp"
#include "vigil/sim/scene.hpp"

namespace vigil::host {

struct SequenceToWrite {
  std::string id;
  int frames = 0;
  double fps = 1.0;
  int jpeg_quality = 80;
  eval::SequenceSource source;
};

// Renders every frame and writes the dataset; returns how many frames have smoke.
int write_sequence(const sim::SceneRenderer& renderer, const SequenceToWrite& sequence,
                   const std::filesystem::path& dir);

}  // namespace vigil::host
