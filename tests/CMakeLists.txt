find_package(doctest REQUIRED)
find_package(Python3 COMPONENTS Interpreter)

add_executable(lsys_tests
  main.cpp
  grammar/grammar_test.cpp
  grammar/expression_test.cpp
  grammar/tables_test.cpp
  compiler/diagnostics_test.cpp
  compiler/source_diagnostics_test.cpp
  compiler/printer_test.cpp
  cpfg/preprocess_test.cpp
  cpfg/read_test.cpp
  cpfg/derive_test.cpp
  cpfg/draw_test.cpp
  cpfg/files_test.cpp
  cpfg/sub_lsystems_test.cpp
  derive/derive_test.cpp
  derive/context_test.cpp
  derive/stochastic_test.cpp
  examples_test.cpp
  turtle/turtle_test.cpp
  turtle/query_test.cpp
  mesh/mesh_test.cpp
  mesh/polygon_test.cpp
  mesh/measure_test.cpp
  export/export_test.cpp
  export/export_malformed_test.cpp
  render/render_test.cpp
  skeleton/skeleton_test.cpp
  scan/scan_test.cpp
  scan/leaf_test.cpp
  scan/compare_test.cpp
  scan/fidelity_test.cpp
  core/io_test.cpp
  core/e57_test.cpp
  core/attributes_test.cpp
  core/laz14_test.cpp
  core/colour_test.cpp
  core/files_test.cpp
  extractor/topology_test.cpp
  extractor/emit_test.cpp
  extractor/compact_test.cpp
  extractor/measure_test.cpp
  extractor/dbh_test.cpp
  extractor/skeletonize_test.cpp
  extractor/refine_test.cpp
  extractor/taper_test.cpp
  extractor/leaves_test.cpp
  extractor/section_test.cpp)
target_link_libraries(lsys_tests PRIVATE lsys::compiler lsys::derive lsys::grammar lsys::turtle lsys::grow
  lsys::core lsys::mesh lsys::export lsys::render lsys::skeleton lsys::scan lsys::extractor doctest::doctest fmt::fmt nlohmann_json::nlohmann_json lsys_warnings)
# refine_test, section_test and taper_test reach the extractor's internal steps.
target_include_directories(lsys_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/extractor/src)
target_compile_definitions(lsys_tests PRIVATE
  LSYS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LSYS_BINARY="$<TARGET_FILE:lsys>")
add_dependencies(lsys_tests lsys)
# The suite in three parts of about the same time, so that ctest runs them side by side: the
# extractor's skeletonisation, the rest of the extractor with the exporters, and the others.
set(unit_skeletonize "*extractor/skeletonize_test.cpp")
set(unit_extractor "*extractor/*,*export/*")
add_test(NAME unit_skeletonize COMMAND lsys_tests -sf=${unit_skeletonize})
add_test(NAME unit_extractor COMMAND lsys_tests -sf=${unit_extractor} -sfe=${unit_skeletonize})
add_test(NAME unit COMMAND lsys_tests -sfe=${unit_skeletonize},${unit_extractor})

if(Python3_FOUND)
  # The independent counter re-derives every golden count (and its own small tests).
  add_test(NAME golden_counts_independent
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/count_modules.py
            --check ${CMAKE_CURRENT_SOURCE_DIR}/golden/counts.txt
            --examples ${PROJECT_SOURCE_DIR}/examples)
  add_test(NAME golden_counter_self_test
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/count_modules.py --self-test)
endif()
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/run.sh $<TARGET_FILE:lsys> ${PROJECT_SOURCE_DIR})
add_test(NAME bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad/run.sh $<TARGET_FILE:lsys>)
add_test(NAME layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers/run.sh ${PROJECT_SOURCE_DIR})
add_executable(make_laz laz/make_laz.cpp)
target_link_libraries(make_laz PRIVATE lsys::core)
target_include_directories(make_laz PRIVATE ${PROJECT_SOURCE_DIR}/core/src/io)
add_test(NAME laz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/laz/run.sh $<TARGET_FILE:lsys>
                          $<TARGET_FILE:make_laz> ${PROJECT_SOURCE_DIR}/build-npm/node_modules
                          ${PROJECT_SOURCE_DIR}/../shared/data)
set_tests_properties(laz PROPERTIES SKIP_RETURN_CODE 77)
