add_library(lsys_extractor
  io/read.cpp
  io/text.cpp
  io/ply.cpp
  io/las.cpp
  src/topology.cpp
  src/tables.cpp
  src/emit_exact.cpp
  src/emit_compact.cpp
  src/emit_text.cpp
  src/section.cpp
  src/refine.cpp
  src/graph.cpp
  src/skeletonize.cpp)
add_library(lsys::extractor ALIAS lsys_extractor)
target_include_directories(lsys_extractor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_extractor PUBLIC lsys::compiler lsys::ir Eigen3::Eigen
  PRIVATE lsys::turtle fmt::fmt Threads::Threads lsys_warnings)
