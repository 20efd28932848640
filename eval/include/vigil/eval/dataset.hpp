#pragma once
// A sequence with ground truth (docs/DATASET.md): a directory with manifest.json, frames (PNG or
// JPEG) and masks (8-bit PNG, 0 = no smoke, 255 = smoke, between = fuzzy membership).

#include <opencv2/core/types.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vigil::eval {

inline constexpr int kDatasetSchema = 1;

class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FrameEntry {
  std::string image;  // relative to the dataset directory
  double t_s = 0.0;
  bool smoke = false;
  std::optional<std::string> mask;  // relative; none for frames without ground truth masks
  std::optional<double> smoke_distance_m;
  // The smoke's peak apparent contrast (simulated frames, docs/SIMULATOR.md); none where unknown.
  std::optional<double> smoke_contrast;
  // The mast shake in the frame, px (simulated frames: its content moved by it, docs/DATASET.md);
  // none where unknown.
  std::optional<cv::Point2d> shake_px;
};

// Where the sequence was taken (none for real footage without calibration).
struct SequenceSource {
  std::string site, camera, preset;
  std::optional<std::string> maps_db;  // relative to the dataset directory
};

struct Dataset {
  std::filesystem::path dir;
  std::string sequence_id;
  double fps = 1.0;
  std::optional<SequenceSource> source;
  std::vector<FrameEntry> frames;

  std::filesystem::path manifest_path() const { return dir / "manifest.json"; }
  std::filesystem::path path_of(const std::string& relative) const { return dir / relative; }
};

struct LoadOptions {
  bool check_images = false;  // also decode every frame and mask and compare their sizes
};

// Throws DatasetError naming the manifest (and the frame) and the reason.
Dataset load_dataset(const std::filesystem::path& dir, const LoadOptions& options = {});
void write_manifest(const Dataset& dataset);

struct ImportOptions {
  std::filesystem::path frames_dir;
  std::optional<std::filesystem::path> masks_dir;  // masks matched to frames by file stem
  bool smoke_is_black = false;                     // masks where black marks smoke (1-bit BMP...)
  double fps = 1.0;
  std::filesystem::path out_dir;
  std::string sequence_id;  // default: the frames directory's name
};
// Copies frames, converts masks to 8-bit PNG (255 = smoke) and writes the manifest.
Dataset import_dataset(const ImportOptions& options);

}  // namespace vigil::eval
