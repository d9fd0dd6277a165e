add_library(lsys_extractor src/reconstruct.cpp src/topology.cpp src/tables.cpp src/emit_exact.cpp
  src/axes.cpp src/compact_fit.cpp src/emit_compact.cpp src/emit_text.cpp src/measure.cpp
  src/dbh.cpp src/section.cpp src/refine.cpp src/taper.cpp src/leaves.cpp
  src/stretches.cpp src/voxelize.cpp src/graph.cpp src/denoise.cpp src/ground.cpp src/distances.cpp
  src/layers.cpp src/link.cpp src/sections.cpp src/skeletonize.cpp)
add_library(lsys::extractor ALIAS lsys_extractor)
target_include_directories(lsys_extractor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_extractor PUBLIC lsys::compiler lsys::ir lsys::core Eigen3::Eigen
  nlohmann_json::nlohmann_json PRIVATE lsys::grow lsys::turtle lsys::skeleton lsys::scan fmt::fmt lsys_warnings)
