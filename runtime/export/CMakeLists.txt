
add_library(lsys_export src/export.cpp src/common.cpp src/obj_write.cpp src/obj_read.cpp
  src/ply.cpp src/stl.cpp src/gltf_write.cpp src/gltf_read.cpp)
add_library(lsys::export ALIAS lsys_export)
target_include_directories(lsys_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_export PUBLIC lsys::mesh
  PRIVATE lsys::ir fmt::fmt nlohmann_json::nlohmann_json lsys_warnings)
