add_executable(lsys main.cpp common.cpp derive.cpp check.cpp fmt.cpp mesh.cpp render.cpp
  scan.cpp extract.cpp compare.cpp demo.cpp convert.cpp)
target_link_libraries(lsys PRIVATE lsys::compiler lsys::derive lsys::turtle lsys::grow lsys::mesh
  lsys::export lsys::render lsys::skeleton lsys::scan lsys::extractor CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json lsys_warnings)
target_compile_definitions(lsys PRIVATE LSYS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  LSYS_TREES_DIR="${PROJECT_SOURCE_DIR}/bench/trees")
set_target_properties(lsys PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
