add_library(lsys_grow src/grow.cpp)
add_library(lsys::grow ALIAS lsys_grow)
target_include_directories(lsys_grow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_grow PUBLIC lsys::derive lsys::turtle PRIVATE lsys_warnings)
