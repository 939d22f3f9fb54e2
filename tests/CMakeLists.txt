# One GoogleTest binary per module: tests/<module>/*.cpp → test_<module>, linked against penumbra_<module>.
include(GoogleTest)
set(PENUMBRA_TEST_DATA ${PROJECT_SOURCE_DIR})

# ctest labels: every test is `fast` or `slow` (`ctest -L fast`, about a minute on two cores; `make test`
# runs both). Slow: the tests named here, each over 10 s under `ctest -j2` on the shared two-core machine
# (measured for issue 13: together 9 of the suite's 11 minutes of test time).
set(PENUMBRA_SLOW_TESTS
    cli.stress_slice cli.study_end_to_end cli.assimp_obj_suite cli.viewer_chromium cli.gltf_validator
    cli.clustering_office cli.study_curves
    dm.DmComplete.Books dm.DmComplete.DeskChair dm.DmScenes.EeeTest
    hierarchy.DmHierarchy.BooksLocatesEveryLeaf hierarchy.DmHierarchy.DeskChairPartitionsEveryReceiver
    hierarchy.DmHierarchy.ContactFootprintsOnDeskChairAndBooks
    study.BpExact.DeskChairBackprojectionsAnswerAsTheOracleWhereTheSolverAsks
    study.FinalGather.ShortHitsInASlitAgreeWithThePathTracer
    visibility.ExactVisibilityRandom.AgreesWithMonteCarloRayCaster)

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

foreach(module core geometry scene raycast visibility dm hierarchy radiosity render reference pipeline study cli)
  penumbra_add_module_tests(${module})
endforeach()
# The exact predicates' oracle: GMP rationals (a dependency of CGAL, so present)
target_link_libraries(test_geometry PRIVATE gmp)
# GoogleTest cases are discovered when ctest runs: label them then, after the discovered tests' own files
# (each binary's test names are in test_<module>_TESTS there); a slow name that is no longer a test warns.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/labels.cmake [=[
set(slow @PENUMBRA_SLOW_TESTS@)
set(found "")
foreach(list test_core_TESTS test_geometry_TESTS test_scene_TESTS test_raycast_TESTS test_visibility_TESTS
        test_dm_TESTS test_hierarchy_TESTS test_radiosity_TESTS test_render_TESTS test_reference_TESTS
        test_pipeline_TESTS test_study_TESTS test_cli_TESTS)
  foreach(t IN LISTS ${list})
    list(FIND slow "${t}" i)
    if(i GREATER -1)
      set_tests_properties(${t} PROPERTIES LABELS slow)
      list(APPEND found ${t})
    else()
      set_tests_properties(${t} PROPERTIES LABELS fast)
    endif()
  endforeach()
endforeach()
foreach(t IN LISTS slow)
  list(FIND found "${t}" i)
  if(NOT t MATCHES "^cli\\." AND i EQUAL -1)
    message(WARNING "tests/CMakeLists.txt: PENUMBRA_SLOW_TESTS names ${t}, which is not a test")
  endif()
endforeach()
]=])
configure_file(${CMAKE_CURRENT_BINARY_DIR}/labels.cmake ${CMAKE_CURRENT_BINARY_DIR}/labels.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/labels.cmake)

# The layering: src/layering.txt against every #include and every module's link libraries.
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/layering_links.txt)
set_tests_properties(layering PROPERTIES LABELS fast)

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
  set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS fast)
  if(cli.${name} IN_LIST PENUMBRA_SLOW_TESTS)
    set_tests_properties(cli.${name} PROPERTIES LABELS slow)
  endif()
endforeach()

# No raw epsilon in geometry/, visibility/, dm/, hierarchy/: each is named in src/geometry/tolerances.h.
add_test(NAME tolerance_lint COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lint/check_tolerances.py ${PROJECT_SOURCE_DIR})
add_test(NAME tolerance_lint_self_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lint/check_tolerances.py --self-test)
set_tests_properties(tolerance_lint tolerance_lint_self_test PROPERTIES LABELS fast)
