find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)
add_library(lsys_scan src/scan.cpp src/foliage.cpp src/truth.cpp src/write.cpp src/compare.cpp
  src/fidelity.cpp)
add_library(lsys::scan ALIAS lsys_scan)
target_include_directories(lsys_scan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_scan PUBLIC lsys::grow lsys::mesh lsys::turtle Eigen3::Eigen
  PRIVATE fmt::fmt embree nlohmann_json::nlohmann_json Threads::Threads lsys_warnings)
