add_library(lsys_mesh src/mesh.cpp src/branches.cpp src/polygons.cpp src/spheres.cpp
  src/measure.cpp)
add_library(lsys::mesh ALIAS lsys_mesh)
target_include_directories(lsys_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_mesh PUBLIC lsys::turtle PRIVATE fmt::fmt lsys_warnings)
