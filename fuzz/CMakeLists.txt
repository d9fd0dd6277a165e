# Fuzz targets. Each is built as a replay program (replay.cpp: runs files through the target,
# for the regression corpus in the test suite) and, with LSYS_FUZZ and clang, as a libFuzzer
# program (scripts/fuzz.sh runs it).
set(LSYS_FUZZ_TARGETS lsys cloud extract)
set(lsys_fuzz_libs lsys::compiler lsys::grow lsys::mesh)
set(cloud_fuzz_libs lsys::core)
set(extract_fuzz_libs lsys::extractor lsys::compiler)

foreach(t IN LISTS LSYS_FUZZ_TARGETS)
  add_library(${t}_fuzz_target OBJECT ${t}_fuzz.cpp)
  target_link_libraries(${t}_fuzz_target PUBLIC ${${t}_fuzz_libs} PRIVATE lsys_warnings)
  target_compile_definitions(${t}_fuzz_target PRIVATE LSYS_STDLIB_DIR="${PROJECT_SOURCE_DIR}/stdlib")
  add_executable(${t}_replay replay.cpp)
  target_link_libraries(${t}_replay PRIVATE ${t}_fuzz_target lsys_warnings)
  if(LSYS_FUZZ)
    add_executable(${t}_fuzz $<TARGET_OBJECTS:${t}_fuzz_target>)
    target_link_libraries(${t}_fuzz PRIVATE ${${t}_fuzz_libs})
    target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

if(LSYS_TESTS)
  # Every input that ever broke a target, the seeds, and for the front end the examples too.
  set(lsys_fuzz_replay ${PROJECT_SOURCE_DIR}/examples)
  foreach(t IN LISTS LSYS_FUZZ_TARGETS)
    file(GLOB inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}/*
      ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${t}/*)
    add_test(NAME fuzz_replay_${t} COMMAND ${t}_replay ${${t}_fuzz_replay} ${inputs})
  endforeach()
endif()
