# vigil_storage: SQLite map store with compressed, checksummed, versioned layers, and the
# mapping of a preset's geometry maps onto stored layers.
add_library(vigil_storage
  src/sqlite.cpp
  src/layer_codec.cpp
  src/map_store.cpp
  src/preset_layers.cpp
)
target_include_directories(vigil_storage PUBLIC include PRIVATE src)
target_link_libraries(vigil_storage PUBLIC SQLite::SQLite3 vigil_maps PRIVATE zstd::libzstd_shared PkgConfig::SODIUM OpenMP::OpenMP_CXX)
# GCC 12 at -O3 reports a false "allocation size exceeds maximum" for a vector sized by a
# checked element count (the size is bounded to 2^28 just above the allocation).
set_source_files_properties(src/layer_codec.cpp PROPERTIES COMPILE_OPTIONS -Wno-alloc-size-larger-than)
