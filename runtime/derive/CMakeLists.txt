add_library(lsys_derive src/derive.cpp src/output.cpp src/cpfg.cpp src/cpfg_random.cpp src/cpfg_files.cpp
            src/cpfg_lsystems.cpp src/cpfg_modules.cpp)
add_library(lsys::derive ALIAS lsys_derive)
target_include_directories(lsys_derive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_derive PUBLIC lsys::ir PRIVATE fmt::fmt Threads::Threads lsys_warnings)
