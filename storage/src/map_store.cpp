#include "vigil/storage/map_store.hpp"

#include <sodium.h>

#include <algorithm>
#include <exception>

#include "schema.sql.hpp"

namespace vigil::storage {

std::string checksum_hex(const std::uint8_t* data, std::size_t size) {
  if (sodium_init() < 0) throw StorageError("libsodium failed to initialise");
  unsigned char digest[32];
  crypto_generichash(digest, sizeof digest, data, size, nullptr, 0);
  char hex[65];
  sodium_bin2hex(hex, sizeof hex, digest, sizeof digest);
  return hex;
}

namespace {

// Compresses a set's layers (before any transaction: the write lock is held only for inserts).
std::vector<std::vector<std::uint8_t>> encode_all(const std::vector<Layer>& layers,
                                                  int zstd_level) {
  if (layers.empty()) throw StorageError("a layer set needs at least one layer");
  std::vector<std::vector<std::uint8_t>> blobs;
  for (const Layer& l : layers) {
    if (l.width_px != layers.front().width_px || l.height_px != layers.front().height_px)
      throw StorageError("layer '" + l.name + "' differs in size from the other layers of its set");
    blobs.push_back(encode_layer(l, zstd_level));
  }
  return blobs;
}

}  // namespace

MapStore MapStore::open(const std::string& path) {
  MapStore store(Database(path, Database::Mode::read_write_create));
  // WAL: readers keep their snapshot while a writer adds a set; FULL sync survives power cuts.
  store.db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
  store.migrate();
  return store;
}

MapStore MapStore::open_read_only(const std::string& path) {
  MapStore store(Database(path, Database::Mode::read_only));
  const int version = store.schema_version();
  if (version == 0) throw StorageError(path + ": not a Vigil map store (no schema)");
  if (version > kSchemaVersion)
    throw StorageError(path + ": schema version " + std::to_string(version) +
                       " is newer than this Vigil understands (" + std::to_string(kSchemaVersion) +
                       ")");
  return store;
}

int MapStore::schema_version() {
  auto s = db_.prepare("PRAGMA user_version");
  return s.step() ? int(s.column_int(0)) : 0;
}

void MapStore::migrate() {
  const int version = schema_version();
  if (version > int(detail::kMigrations.size()))
    throw StorageError(db_.path() + ": schema version " + std::to_string(version) +
                       " is newer than this Vigil understands (" + std::to_string(kSchemaVersion) +
                       ")");
  for (int step = version; step < int(detail::kMigrations.size()); ++step) {
    Transaction t(db_);
    db_.exec(detail::kMigrations[std::size_t(step)]);
    db_.exec("PRAGMA user_version = " + std::to_string(step + 1));
    t.commit();
  }
}

std::int64_t MapStore::write_layer_set(const SiteRecord& site, const CameraRecord& camera,
                                       const PresetRecord& preset, const std::string& kind,
                                       const std::vector<Layer>& layers,
                                       const WriteOptions& options) {
  const auto blobs = encode_all(layers, options.zstd_level);
  Transaction t(db_);
  db_.prepare(
         "INSERT INTO sites VALUES (?1,?2,?3,?4,?5,?6,?7) ON CONFLICT(site_id) DO UPDATE SET "
         "lat_deg=?2, lon_deg=?3, ground_elevation_m=?4, mast_height_m=?5, refraction_k=?6, "
         "max_range_m=?7")
      .bind_all(site.site_id, site.lat_deg, site.lon_deg, site.ground_elevation_m,
                site.mast_height_m, site.refraction_k, site.max_range_m)
      .run();
  db_.prepare(
         "INSERT INTO cameras VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13) ON "
         "CONFLICT(camera_id) DO "
         "UPDATE SET site_id=?2, width_px=?3, height_px=?4, fx_px=?5, fy_px=?6, cx_px=?7, "
         "cy_px=?8, "
         "k1=?9, k2=?10, p1=?11, p2=?12, k3=?13")
      .bind_all(camera.camera_id, camera.site_id, camera.width_px, camera.height_px, camera.fx_px,
                camera.fy_px, camera.cx_px, camera.cy_px, camera.distortion[0],
                camera.distortion[1], camera.distortion[2], camera.distortion[3],
                camera.distortion[4])
      .run();
  db_.prepare(
         "INSERT INTO presets VALUES (?1,?2,?3,?4,?5,?6,?7,?8) ON CONFLICT(camera_id, preset_id) "
         "DO UPDATE "
         "SET pan_deg=?3, tilt_deg=?4, roll_deg=?5, fx_px=?6, fy_px=?7, calibration_hash=?8")
      .bind_all(preset.camera_id, preset.preset_id, preset.pan_deg, preset.tilt_deg,
                preset.roll_deg, preset.fx_px, preset.fy_px, preset.calibration_hash)
      .run();

  auto next = db_.prepare(
      "SELECT COALESCE(MAX(version), 0) + 1 FROM layer_sets WHERE camera_id=?1 AND preset_id=?2 "
      "AND kind=?3");
  next.bind_all(preset.camera_id, preset.preset_id, kind);
  next.step();
  const std::int64_t version = next.column_int(0);
  db_.prepare(
         "INSERT INTO layer_sets (camera_id, preset_id, kind, version, created_at, dem_source, "
         "calibration_hash, width_px, height_px, info) VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9,?10)")
      .bind_all(preset.camera_id, preset.preset_id, kind, version, options.created_at_utc,
                options.dem_source, preset.calibration_hash, layers.front().width_px,
                layers.front().height_px, options.info)
      .run();
  const std::int64_t set_id = sqlite3_last_insert_rowid(db_.handle());

  insert_layer_rows("layers", "set_id", set_id, layers, blobs, options);
  db_.prepare(
         "DELETE FROM layer_sets WHERE camera_id=?1 AND preset_id=?2 AND kind=?3 AND version <= ?4")
      .bind_all(preset.camera_id, preset.preset_id, kind,
                version - std::max(options.keep_versions, 1))
      .run();
  t.commit();
  return version;
}

void MapStore::insert_layer_rows(const std::string& table, const char* id_column, std::int64_t id,
                                 const std::vector<Layer>& layers,
                                 const std::vector<std::vector<std::uint8_t>>& blobs,
                                 const WriteOptions& options) {
  auto insert =
      db_.prepare("INSERT INTO " + table + " (" + id_column +
                  ", name, encoding, stored_bytes, checksum, data) VALUES (?1,?2,?3,?4,?5,?6)");
  for (std::size_t k = 0; k < layers.size(); ++k) {
    insert.reset();
    insert
        .bind_all(id, layers[k].name, layers[k].encoding.describe(), std::int64_t(blobs[k].size()),
                  checksum_hex(blobs[k].data(), blobs[k].size()))
        .bind_blob(6, blobs[k])
        .run();
    if (options.after_layer_written) options.after_layer_written(layers[k].name);
  }
}

std::int64_t MapStore::write_site_raster(const SiteRasterInfo& info,
                                         const std::vector<Layer>& layers,
                                         const WriteOptions& options) {
  const auto blobs = encode_all(layers, options.zstd_level);
  Transaction t(db_);
  auto next = db_.prepare(
      "SELECT COALESCE(MAX(version), 0) + 1 FROM site_rasters WHERE site_id=?1 AND name=?2");
  next.bind_all(info.site_id, info.name);
  next.step();
  const std::int64_t version = next.column_int(0);
  db_.prepare(
         "INSERT INTO site_rasters (site_id, name, version, created_at, source, lat0_deg, "
         "lon0_deg, "
         "dlat_deg, dlon_deg) VALUES (?1,?2,?3,?4,?5,?6,?7,?8,?9)")
      .bind_all(info.site_id, info.name, version, options.created_at_utc, info.source,
                info.lat0_deg, info.lon0_deg, info.dlat_deg, info.dlon_deg)
      .run();
  insert_layer_rows("site_raster_layers", "raster_id", sqlite3_last_insert_rowid(db_.handle()),
                    layers, blobs, options);
  db_.prepare("DELETE FROM site_rasters WHERE site_id=?1 AND name=?2 AND version <= ?3")
      .bind_all(info.site_id, info.name, version - std::max(options.keep_versions, 1))
      .run();
  t.commit();
  return version;
}

std::optional<std::pair<SiteRasterInfo, std::vector<Layer>>> MapStore::read_site_raster(
    const std::string& site_id, const std::string& name) {
  Transaction snapshot(db_, false);
  auto s = db_.prepare(
      "SELECT raster_id, version, created_at, source, lat0_deg, lon0_deg, dlat_deg, dlon_deg "
      "FROM site_rasters WHERE site_id=?1 AND name=?2 ORDER BY version DESC LIMIT 1");
  s.bind_all(site_id, name);
  if (!s.step()) return std::nullopt;
  SiteRasterInfo info{site_id,
                      name,
                      s.column_int(1),
                      s.column_text(2),
                      s.column_text(3),
                      s.column_double(4),
                      s.column_double(5),
                      s.column_double(6),
                      s.column_double(7)};
  std::vector<Layer> layers;
  read_layer_rows("site_raster_layers", "raster_id", s.column_int(0), {},
                  "site raster '" + name + "' of site '" + site_id + "'", layers);
  snapshot.commit();
  return std::pair{info, std::move(layers)};
}

std::optional<PresetRecord> MapStore::preset(const std::string& camera_id,
                                             const std::string& preset_id) {
  auto s = db_.prepare(
      "SELECT pan_deg, tilt_deg, roll_deg, fx_px, fy_px, calibration_hash FROM presets "
      "WHERE camera_id=?1 AND preset_id=?2");
  s.bind_all(camera_id, preset_id);
  if (!s.step()) return std::nullopt;
  return PresetRecord{camera_id,          preset_id,          s.column_double(0),
                      s.column_double(1), s.column_double(2), s.column_double(3),
                      s.column_double(4), s.column_text(5)};
}

std::optional<CameraRecord> MapStore::camera(const std::string& camera_id) {
  auto s = db_.prepare(
      "SELECT site_id, width_px, height_px, fx_px, fy_px, cx_px, cy_px, k1, k2, p1, p2, k3 FROM "
      "cameras "
      "WHERE camera_id=?1");
  s.bind(1, camera_id);
  if (!s.step()) return std::nullopt;
  CameraRecord c{camera_id,
                 s.column_text(0),
                 int(s.column_int(1)),
                 int(s.column_int(2)),
                 s.column_double(3),
                 s.column_double(4),
                 s.column_double(5),
                 s.column_double(6),
                 {}};
  for (int k = 0; k < 5; ++k)
    c.distortion[std::size_t(k)] = s.column_double(7 + k);
  return c;
}

std::optional<SiteRecord> MapStore::site(const std::string& site_id) {
  auto s = db_.prepare(
      "SELECT lat_deg, lon_deg, ground_elevation_m, mast_height_m, refraction_k, max_range_m FROM "
      "sites "
      "WHERE site_id=?1");
  s.bind(1, site_id);
  if (!s.step()) return std::nullopt;
  return SiteRecord{site_id,
                    s.column_double(0),
                    s.column_double(1),
                    s.column_double(2),
                    s.column_double(3),
                    s.column_double(4),
                    s.column_double(5)};
}

std::vector<PresetRecord> MapStore::presets() {
  std::vector<PresetRecord> out;
  auto s = db_.prepare("SELECT camera_id, preset_id FROM presets ORDER BY camera_id, preset_id");
  while (s.step())
    out.push_back(*preset(s.column_text(0), s.column_text(1)));
  return out;
}

std::optional<LayerSetInfo> MapStore::latest_set(const std::string& camera_id,
                                                 const std::string& preset_id,
                                                 const std::string& kind) {
  auto s = db_.prepare(
      "SELECT s.set_id, s.version, s.created_at, s.dem_source, s.calibration_hash, s.width_px, "
      "s.height_px, s.info, "
      "(SELECT COALESCE(SUM(stored_bytes), 0) FROM layers l WHERE l.set_id = s.set_id) "
      "FROM layer_sets s WHERE camera_id=?1 AND preset_id=?2 AND kind=?3 ORDER BY version DESC "
      "LIMIT 1");
  s.bind_all(camera_id, preset_id, kind);
  if (!s.step()) return std::nullopt;
  return LayerSetInfo{s.column_int(0),      s.column_int(1),      kind,
                      s.column_text(2),     s.column_text(3),     s.column_text(4),
                      int(s.column_int(5)), int(s.column_int(6)), std::size_t(s.column_int(8)),
                      s.column_text(7)};
}

std::vector<Layer> MapStore::read_layers(const std::string& camera_id, const std::string& preset_id,
                                         const std::string& kind,
                                         const std::vector<std::string>& names) {
  std::vector<Layer> layers;
  read_layers_into(camera_id, preset_id, kind, names, layers);
  return layers;
}

void MapStore::read_layers_into(const std::string& camera_id, const std::string& preset_id,
                                const std::string& kind, const std::vector<std::string>& names,
                                std::vector<Layer>& layers) {
  // One read transaction: the set and its layers come from the same snapshot.
  Transaction snapshot(db_, false);
  const auto set = latest_set(camera_id, preset_id, kind);
  if (!set)
    throw StorageError("no " + kind + " layers for camera '" + camera_id + "' preset '" +
                       preset_id + "'");
  read_layer_rows("layers", "set_id", set->set_id, names,
                  "camera '" + camera_id + "' preset '" + preset_id + "'", layers);
  snapshot.commit();
}

void MapStore::read_layer_rows(const std::string& table, const char* id_column, std::int64_t id,
                               const std::vector<std::string>& names, const std::string& owner,
                               std::vector<Layer>& layers) {
  std::vector<Layer> previous = std::move(layers);
  layers.clear();
  auto take_previous = [&](const std::string& name) {
    for (Layer& l : previous)
      if (l.name == name) return std::move(l);
    return Layer{};
  };
  auto s = db_.prepare("SELECT name, checksum, data FROM " + table + " WHERE " + id_column +
                       "=?1 ORDER BY name");
  s.bind(1, id);
  try {
    // Blobs are verified and copied out inside the caller's snapshot, then decoded in parallel.
    std::vector<std::vector<std::uint8_t>> blobs;
    while (s.step()) {
      const std::string name = s.column_text(0);
      if (!names.empty() && std::find(names.begin(), names.end(), name) == names.end()) continue;
      const auto blob = s.column_blob(2);
      if (checksum_hex(blob.data(), blob.size()) != s.column_text(1))
        throw StorageError("layer '" + name + "' of " + owner + " is corrupt: checksum mismatch");
      layers.push_back(take_previous(name));
      layers.back().name = name;
      blobs.emplace_back(blob.begin(), blob.end());
    }
    for (const auto& wanted : names) {
      const bool found = std::any_of(layers.begin(), layers.end(),
                                     [&](const Layer& l) { return l.name == wanted; });
      if (!found) throw StorageError("layer '" + wanted + "' not stored for " + owner);
    }
    std::vector<std::exception_ptr> errors(layers.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t k = 0; k < layers.size(); ++k) {
      try {
        decode_layer_into(layers[k].name, blobs[k].data(), blobs[k].size(), layers[k]);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  } catch (...) {
    layers.clear();
    throw;
  }
}

}  // namespace vigil::storage
