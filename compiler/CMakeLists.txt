add_library(lsys_ir INTERFACE)
add_library(lsys::ir ALIAS lsys_ir)
target_include_directories(lsys_ir INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/ir/include)
target_link_libraries(lsys_ir INTERFACE lsys::core)

add_library(lsys_compiler src/ast.cpp src/source.cpp src/diagnostics.cpp src/statements.cpp
  src/parse.cpp src/build.cpp src/load.cpp src/fold.cpp src/settings.cpp src/modules.cpp
  src/names.cpp src/probabilities.cpp src/lower.cpp src/contexts.cpp src/printer.cpp src/cpfg/preprocess.cpp
  src/cpfg/macros.cpp src/cpfg/cursor.cpp src/cpfg/read.cpp src/cpfg/lines.cpp src/cpfg/notes.cpp
  src/cpfg/view.cpp src/cpfg/view_settings.cpp src/cpfg/companions.cpp
  src/cpfg/convert.cpp)
add_library(lsys::compiler ALIAS lsys_compiler)
target_include_directories(lsys_compiler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_compiler PUBLIC lsys::ir fmt::fmt PRIVATE lsys::grammar lsys_warnings)
target_compile_definitions(lsys_compiler PRIVATE LSYS_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib")
