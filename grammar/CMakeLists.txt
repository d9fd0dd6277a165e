add_library(lsys_grammar INTERFACE)
add_library(lsys::grammar ALIAS lsys_grammar)
target_include_directories(lsys_grammar INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lsys_grammar INTERFACE lsys::core taocpp::pegtl)
