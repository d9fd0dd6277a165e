add_library(lsys_turtle src/turtle.cpp src/cpfg.cpp src/cpfg_shapes.cpp src/query.cpp src/frame.cpp src/geometry.cpp src/skeleton.cpp)
add_library(lsys::turtle ALIAS lsys_turtle)
target_include_directories(lsys_turtle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_turtle PUBLIC lsys::ir lsys::derive Eigen3::Eigen PRIVATE fmt::fmt lsys_warnings)
