# One GoogleTest binary per module: tests/<module>/*.cpp → test_<module>, linked against penumbra_<module>.
include(GoogleTest)
set(PENUMBRA_TEST_DATA ${PROJECT_SOURCE_DIR})

function(penumbra_add_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE penumbra_${module} GTest::gtest_main GTest::gmock penumbra_options)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   PENUMBRA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(test_${module} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       TEST_PREFIX "${module}.")
endfunction()

foreach(module core geometry scene raycast visibility dm hierarchy radiosity render reference study cli)
  penumbra_add_module_tests(${module})
endforeach()

# The layering: src/layering.txt against every #include and every module's link libraries.
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/layering_links.txt)

# Tests of the command-line program itself (exit codes, no output on bad input, files read back by
# independent readers) are shell and Python scripts (Debian's /usr/bin/python3, standard library only).
file(GLOB cli_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.py)
foreach(script ${cli_scripts})
  get_filename_component(name ${script} NAME_WE)
  get_filename_component(ext ${script} EXT)
  if(ext STREQUAL ".py")
    set(interpreter /usr/bin/python3)
  else()
    set(interpreter bash)
  endif()
  add_test(NAME cli.${name} COMMAND ${interpreter} ${script} $<TARGET_FILE:penumbra> ${PROJECT_SOURCE_DIR}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  # A script exits with 77 when test data it needs is absent (a Debian package install-deps.sh installs).
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
