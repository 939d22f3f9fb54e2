# Diagnostics: programs that print figures for investigating a failure, not tests (no assertions, so
# they are not in the test binaries). Each tools/*.cpp is one program, linked against the whole library
# stack and the tests' support headers (tests/support: shipped scenes, a built discontinuity mesh).
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${tool_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE penumbra_all penumbra_options)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
