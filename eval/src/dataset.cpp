#include "vigil/eval/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vigil::eval {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::filesystem::path& manifest, const std::string& why) {
  throw DatasetError(manifest.string() + ": " + why);
}

bool is_image(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"})
    if (ext == known) return true;
  return false;
}

}  // namespace

Dataset load_dataset(const std::filesystem::path& dir, const LoadOptions& options) {
  Dataset d;
  d.dir = dir;
  const auto manifest = d.manifest_path();
  std::ifstream in(manifest);
  if (!in) throw DatasetError(manifest.string() + ": cannot open the manifest");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    fail(manifest, std::string("not JSON: ") + e.what());
  }
  try {
    if (!j.contains("schema")) fail(manifest, "no 'schema' field");
    if (j.at("schema").get<int>() != kDatasetSchema)
      fail(manifest, "unknown schema " + j.at("schema").dump() + " (this Vigil reads schema " +
                         std::to_string(kDatasetSchema) + ")");
    d.sequence_id = j.at("sequence").get<std::string>();
    d.fps = j.at("fps").get<double>();
    if (!(d.fps > 0)) fail(manifest, "fps must be positive");
    if (j.contains("source") && !j.at("source").is_null()) {
      const json& s = j.at("source");
      SequenceSource src{s.at("site").get<std::string>(), s.at("camera").get<std::string>(),
                         s.at("preset").get<std::string>(), std::nullopt};
      if (s.contains("maps") && !s.at("maps").is_null())
        src.maps_db = s.at("maps").get<std::string>();
      d.source = src;
    }
    const json& frames = j.at("frames");
    if (!frames.is_array() || frames.empty()) fail(manifest, "'frames' must be a non-empty list");
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const json& f = frames[k];
      const std::string where = "frames[" + std::to_string(k) + "]";
      FrameEntry e;
      e.image = f.at("image").get<std::string>();
      e.t_s = f.at("t_s").get<double>();
      e.smoke = f.at("smoke").get<bool>();
      if (f.contains("mask") && !f.at("mask").is_null()) e.mask = f.at("mask").get<std::string>();
      if (f.contains("smoke_distance_m") && !f.at("smoke_distance_m").is_null())
        e.smoke_distance_m = f.at("smoke_distance_m").get<double>();
      if (f.contains("smoke_contrast") && !f.at("smoke_contrast").is_null())
        e.smoke_contrast = f.at("smoke_contrast").get<double>();
      if (f.contains("shake_px") && !f.at("shake_px").is_null()) {
        const json& shake = f.at("shake_px");
        if (!shake.is_array() || shake.size() != 2 || !shake[0].is_number() ||
            !shake[1].is_number() || !std::isfinite(shake[0].get<double>()) ||
            !std::isfinite(shake[1].get<double>()))
          fail(manifest, where + ": 'shake_px' must be [dx, dy], two finite numbers");
        e.shake_px = cv::Point2d(shake[0].get<double>(), shake[1].get<double>());
      }
      if (!std::filesystem::exists(d.path_of(e.image)))
        fail(manifest, where + ": image '" + e.image + "' is missing");
      if (e.mask && !std::filesystem::exists(d.path_of(*e.mask)))
        fail(manifest, where + ": mask '" + *e.mask + "' is missing");
      if (!d.frames.empty() && !(e.t_s > d.frames.back().t_s))
        fail(manifest, where + ": t_s does not increase");
      d.frames.push_back(e);
    }
  } catch (const json::exception& e) {
    fail(manifest, std::string("malformed: ") + e.what());
  }
  if (options.check_images) {
    cv::Size size;
    for (std::size_t k = 0; k < d.frames.size(); ++k) {
      const auto& f = d.frames[k];
      const std::string where = "frames[" + std::to_string(k) + "]";
      const cv::Mat image = cv::imread(d.path_of(f.image).string(), cv::IMREAD_COLOR);
      if (image.empty()) fail(manifest, where + ": image '" + f.image + "' cannot be decoded");
      if (k == 0) size = image.size();
      if (image.size() != size)
        fail(manifest, where + ": image '" + f.image + "' differs in size from the first");
      if (!f.mask) continue;
      const cv::Mat mask = cv::imread(d.path_of(*f.mask).string(), cv::IMREAD_UNCHANGED);
      if (mask.empty() || mask.type() != CV_8UC1)
        fail(manifest, where + ": mask '" + *f.mask + "' is not an 8-bit grey image");
      if (mask.size() != image.size())
        fail(manifest, where + ": mask '" + *f.mask + "' is " + std::to_string(mask.cols) + "x" +
                           std::to_string(mask.rows) + ", the image " + std::to_string(image.cols) +
                           "x" + std::to_string(image.rows));
    }
  }
  return d;
}

void write_manifest(const Dataset& d) {
  json frames = json::array();
  for (const auto& f : d.frames) {
    json frame = {
        {"image", f.image},
        {"t_s", f.t_s},
        {"smoke", f.smoke},
        {"mask", f.mask ? json(*f.mask) : json(nullptr)},
        {"smoke_distance_m", f.smoke_distance_m ? json(*f.smoke_distance_m) : json(nullptr)}};
    if (f.smoke_contrast) frame["smoke_contrast"] = *f.smoke_contrast;
    if (f.shake_px) frame["shake_px"] = {f.shake_px->x, f.shake_px->y};
    frames.push_back(frame);
  }
  json source = nullptr;
  if (d.source)
    source = {{"site", d.source->site},
              {"camera", d.source->camera},
              {"preset", d.source->preset},
              {"maps", d.source->maps_db ? json(*d.source->maps_db) : json(nullptr)}};
  const json j = {{"schema", kDatasetSchema},
                  {"sequence", d.sequence_id},
                  {"fps", d.fps},
                  {"source", source},
                  {"frames", frames}};
  std::filesystem::create_directories(d.dir);
  std::ofstream out(d.manifest_path());
  out << j.dump(1) << "\n";
  if (!out) throw DatasetError(d.manifest_path().string() + ": cannot write");
}

Dataset import_dataset(const ImportOptions& o) {
  if (!std::filesystem::is_directory(o.frames_dir))
    throw DatasetError(o.frames_dir.string() + ": not a directory");
  if (!(o.fps > 0)) throw DatasetError("--fps must be positive");
  std::vector<std::filesystem::path> frames;
  for (const auto& entry : std::filesystem::directory_iterator(o.frames_dir))
    if (entry.is_regular_file() && is_image(entry.path())) frames.push_back(entry.path());
  std::sort(frames.begin(), frames.end());
  if (frames.empty()) throw DatasetError(o.frames_dir.string() + ": no image files");
  std::map<std::string, std::filesystem::path> masks;
  if (o.masks_dir) {
    if (!std::filesystem::is_directory(*o.masks_dir))
      throw DatasetError(o.masks_dir->string() + ": not a directory");
    for (const auto& entry : std::filesystem::directory_iterator(*o.masks_dir))
      if (entry.is_regular_file() && is_image(entry.path()))
        masks[entry.path().stem().string()] = entry.path();
  }
  Dataset d;
  d.dir = o.out_dir;
  d.sequence_id = o.sequence_id.empty()
                      ? std::filesystem::absolute(o.frames_dir).filename().string()
                      : o.sequence_id;
  d.fps = o.fps;
  std::filesystem::create_directories(o.out_dir / "frames");
  if (o.masks_dir) std::filesystem::create_directories(o.out_dir / "masks");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameEntry e;
    e.image = "frames/" + frames[k].filename().string();
    e.t_s = double(k) / o.fps;
    std::filesystem::copy_file(frames[k], o.out_dir / e.image,
                               std::filesystem::copy_options::overwrite_existing);
    const auto m = masks.find(frames[k].stem().string());
    if (m != masks.end()) {
      cv::Mat mask = cv::imread(m->second.string(), cv::IMREAD_GRAYSCALE);
      if (mask.empty()) throw DatasetError(m->second.string() + ": cannot decode the mask");
      const cv::Mat frame = cv::imread(frames[k].string(), cv::IMREAD_COLOR);
      if (mask.size() != frame.size())
        throw DatasetError(m->second.string() + ": the mask is " + std::to_string(mask.cols) + "x" +
                           std::to_string(mask.rows) + ", its frame " + std::to_string(frame.cols) +
                           "x" + std::to_string(frame.rows));
      if (o.smoke_is_black) mask = 255 - mask;
      e.mask = "masks/" + frames[k].stem().string() + ".png";
      cv::imwrite((o.out_dir / *e.mask).string(), mask);
      e.smoke = cv::countNonZero(mask >= 128) > 0;
    }
    d.frames.push_back(e);
  }
  write_manifest(d);
  return d;
}

}  // namespace vigil::eval
