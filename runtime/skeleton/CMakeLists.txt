
add_library(lsys_skeleton src/skeleton.cpp src/compare.cpp)
add_library(lsys::skeleton ALIAS lsys_skeleton)
target_include_directories(lsys_skeleton PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_skeleton PUBLIC lsys::ir Eigen3::Eigen fmt::fmt
  PRIVATE nlohmann_json::nlohmann_json lsys_warnings)
