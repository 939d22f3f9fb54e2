# Each bench/*.cpp is one Google Benchmark program, linked against the whole library stack.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE penumbra_all benchmark::benchmark penumbra_options)
  target_compile_definitions(${name} PRIVATE PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# penumbra_all does not include the visibility module yet
if(TARGET visibility_bench)
  target_link_libraries(visibility_bench PRIVATE penumbra_visibility)
endif()
# penumbra_all does not include the discontinuity-mesh module yet
if(TARGET dm_bench)
  target_link_libraries(dm_bench PRIVATE penumbra_dm)
endif()
