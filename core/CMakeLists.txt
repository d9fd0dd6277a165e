add_library(lsys_core src/files.cpp src/io/read.cpp src/io/text.cpp src/io/ply.cpp src/io/las.cpp
            src/io/laz.cpp src/io/laz_codec.cpp src/io/laz_items.cpp
            src/io/laz_point14.cpp src/io/laz_items14.cpp
            src/io/e57.cpp src/io/e57_file.cpp src/io/e57_points.cpp src/io/e57_xml.cpp
            src/io/write.cpp src/io/laz_write.cpp)
add_library(lsys::core ALIAS lsys_core)
target_include_directories(lsys_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fmt::fmt EXPAT::EXPAT lsys_warnings)
