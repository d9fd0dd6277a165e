add_executable(derive_bench derive_bench.cpp)
target_link_libraries(derive_bench PRIVATE lsys::compiler lsys::derive lsys::grow fmt::fmt lsys_warnings)
target_compile_definitions(derive_bench PRIVATE
  LSYS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  LSYS_PEER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/peer")

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE lsys::render lsys::compiler lsys::grow fmt::fmt lsys_warnings)
target_compile_definitions(render_bench PRIVATE LSYS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

add_executable(mesh_bench mesh_bench.cpp)
target_link_libraries(mesh_bench PRIVATE lsys::mesh lsys::compiler lsys::grow fmt::fmt lsys_warnings)
target_compile_definitions(mesh_bench PRIVATE LSYS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

add_executable(scan_bench scan_bench.cpp)
target_link_libraries(scan_bench PRIVATE lsys::scan lsys::mesh lsys::compiler lsys::grow fmt::fmt lsys_warnings)
target_compile_definitions(scan_bench PRIVATE LSYS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

add_executable(read_bench read_bench.cpp)
target_link_libraries(read_bench PRIVATE lsys::core fmt::fmt lsys_warnings)
# The LAS 1.4 LAZ row is written with core's LASzip coder (its private headers).
target_include_directories(read_bench PRIVATE ${PROJECT_SOURCE_DIR}/core/src/io)

add_executable(measure_bench measure_bench.cpp)
target_link_libraries(measure_bench PRIVATE lsys::extractor lsys::scan lsys::mesh lsys::compiler
  lsys::grow lsys::core fmt::fmt lsys_warnings)
target_compile_definitions(measure_bench PRIVATE LSYS_TREES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/trees")

add_executable(cpfg_conformance cpfg/conformance.cpp)
target_link_libraries(cpfg_conformance PRIVATE lsys::compiler lsys::grow fmt::fmt lsys_warnings)
add_executable(cpfg_sheet cpfg/sheet.cpp)
target_link_libraries(cpfg_sheet PRIVATE lsys::render lsys_warnings)
