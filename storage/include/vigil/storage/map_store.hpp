#pragma once
// The map store: one SQLite file with sites, cameras, presets (with their calibration and its
// hash) and, per preset, versioned sets of compressed, checksummed layers. A set is written in
// one transaction, so a reader sees the previous set or the new one, never half of one.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vigil/storage/layer_codec.hpp"
#include "vigil/storage/sqlite.hpp"

namespace vigil::storage {

inline constexpr int kSchemaVersion = 2;

struct SiteRecord {
  std::string site_id;
  double lat_deg = 0, lon_deg = 0, ground_elevation_m = 0, mast_height_m = 0;
  double refraction_k = 0.13, max_range_m = 40000;
};

struct CameraRecord {
  std::string camera_id;
  std::string site_id;
  int width_px = 0, height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3
};

struct PresetRecord {
  std::string camera_id;
  std::string preset_id;
  double pan_deg = 0, tilt_deg = 0, roll_deg = 0;
  double fx_px = 0, fy_px = 0;  // effective (zoom override or the camera's)
  std::string calibration_hash;
};

struct LayerSetInfo {
  std::int64_t set_id = 0;
  std::int64_t version = 0;
  std::string kind;  // "geometry" now; "fri" is versioned separately
  std::string created_at_utc;
  std::string dem_source;
  std::string calibration_hash;
  int width_px = 0, height_px = 0;
  std::size_t stored_bytes = 0;
  std::string info = "{}";  // JSON note of the writer (e.g. the day's FWI for a fire-risk set)
};

// A raster of a whole site on a latitude/longitude grid (cell (0, 0) centred at lat0, lon0, the
// north-west corner), versioned like layer sets.
struct SiteRasterInfo {
  std::string site_id, name;
  std::int64_t version = 0;
  std::string created_at_utc, source;
  double lat0_deg = 0, lon0_deg = 0, dlat_deg = 0, dlon_deg = 0;
};

struct WriteOptions {
  std::string created_at_utc;  // ISO 8601; the caller owns the clock
  std::string dem_source;
  std::string info = "{}";
  int keep_versions = 3;  // older sets of the same kind are pruned in the same transaction
  int zstd_level = 9;
  // Test hook: called after each layer row is written, inside the open transaction.
  std::function<void(const std::string& layer_name)> after_layer_written;
};

class MapStore {
 public:
  // Creates the schema or migrates an older one; refuses a newer one.
  static MapStore open(const std::string& path);
  static MapStore open_read_only(const std::string& path);

  int schema_version();

  // Upserts the site, camera and preset and adds a new layer set of `kind`; returns its version.
  std::int64_t write_layer_set(const SiteRecord& site, const CameraRecord& camera,
                               const PresetRecord& preset, const std::string& kind,
                               const std::vector<Layer>& layers, const WriteOptions& options);

  std::optional<PresetRecord> preset(const std::string& camera_id, const std::string& preset_id);
  std::optional<CameraRecord> camera(const std::string& camera_id);
  std::optional<SiteRecord> site(const std::string& site_id);
  std::vector<PresetRecord> presets();
  std::optional<LayerSetInfo> latest_set(const std::string& camera_id, const std::string& preset_id,
                                         const std::string& kind);
  // Layers of the latest set (all, or those named), checksums verified. Throws StorageError
  // naming the layer when one is corrupt: nothing partial is returned.
  std::vector<Layer> read_layers(const std::string& camera_id, const std::string& preset_id,
                                 const std::string& kind,
                                 const std::vector<std::string>& names = {});
  // The same into `layers`, reusing the memory of the layers of the same name already there.
  // On error `layers` holds no half-read set: it is cleared.
  void read_layers_into(const std::string& camera_id, const std::string& preset_id,
                        const std::string& kind, const std::vector<std::string>& names,
                        std::vector<Layer>& layers);

  // Adds a version of a site raster (its layers in one transaction); returns the version.
  std::int64_t write_site_raster(const SiteRasterInfo& info, const std::vector<Layer>& layers,
                                 const WriteOptions& options);
  // The newest version, checksums verified; nullopt when there is none.
  std::optional<std::pair<SiteRasterInfo, std::vector<Layer>>> read_site_raster(
      const std::string& site_id, const std::string& name);

  Database& database() { return db_; }

 private:
  explicit MapStore(Database db) : db_(std::move(db)) {}
  void migrate();
  void insert_layer_rows(const std::string& table, const char* id_column, std::int64_t id,
                         const std::vector<Layer>& layers,
                         const std::vector<std::vector<std::uint8_t>>& blobs,
                         const WriteOptions& options);
  void read_layer_rows(const std::string& table, const char* id_column, std::int64_t id,
                       const std::vector<std::string>& names, const std::string& owner,
                       std::vector<Layer>& layers);
  Database db_;
};

// Hex BLAKE2b-256 of bytes (libsodium).
std::string checksum_hex(const std::uint8_t* data, std::size_t size);

}  // namespace vigil::storage
