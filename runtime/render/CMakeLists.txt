find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
add_library(lsys_render src/render.cpp src/osmesa.cpp src/camera.cpp src/image.cpp src/font.cpp)
add_library(lsys::render ALIAS lsys_render)
target_include_directories(lsys_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OSMesa's headers only: render opens the library when it draws (src/osmesa.hpp says why).
target_include_directories(lsys_render PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(lsys_render PUBLIC lsys::mesh PRIVATE lsys::ir PNG::PNG fmt::fmt ${CMAKE_DL_LIBS}
  lsys_warnings)
