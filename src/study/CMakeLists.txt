penumbra_add_library(study SOURCES study.cpp report.cpp truth.cpp direct_image.cpp
                     DEPS penumbra_pipeline penumbra_reference penumbra_render penumbra_visibility penumbra_dm
                     PRIVATE_DEPS nlohmann_json::nlohmann_json TBB::tbb)

# The reference cache key includes a hash of every source file that can change a solution, so that a
# changed solver never reuses a stale reference. CMake re-configures when one of them changes.
file(GLOB_RECURSE solution_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/geometry/*.cpp ${PROJECT_SOURCE_DIR}/src/geometry/*.h
     ${PROJECT_SOURCE_DIR}/src/scene/*.cpp ${PROJECT_SOURCE_DIR}/src/raycast/*.cpp
     ${PROJECT_SOURCE_DIR}/src/visibility/*.cpp ${PROJECT_SOURCE_DIR}/src/dm/*.cpp
     ${PROJECT_SOURCE_DIR}/src/hierarchy/*.cpp ${PROJECT_SOURCE_DIR}/src/radiosity/*.cpp
     ${PROJECT_SOURCE_DIR}/src/radiosity/*.h ${PROJECT_SOURCE_DIR}/src/render/*.cpp
     ${PROJECT_SOURCE_DIR}/src/pipeline/*.cpp ${PROJECT_SOURCE_DIR}/src/study/study.cpp
     ${PROJECT_SOURCE_DIR}/src/study/truth.cpp ${PROJECT_SOURCE_DIR}/src/study/direct_image.cpp)
list(SORT solution_sources)
set(solution_text "")
foreach(f ${solution_sources})
  file(READ ${f} content)
  string(APPEND solution_text "${content}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
string(SHA1 solution_hash "${solution_text}")
string(SUBSTRING ${solution_hash} 0 16 solution_hash)
# The exact direct image's key: what can change it (the scene, the discontinuity mesh and its
# backprojections, the renderer), not the solver, the final gather or the study's own code, so that
# experiments on those keep the (expensive, on books) direct image.
file(GLOB_RECURSE direct_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/core/rng.h ${PROJECT_SOURCE_DIR}/src/geometry/*.cpp ${PROJECT_SOURCE_DIR}/src/geometry/*.h
     ${PROJECT_SOURCE_DIR}/src/scene/*.cpp ${PROJECT_SOURCE_DIR}/src/raycast/*.cpp
     ${PROJECT_SOURCE_DIR}/src/visibility/*.cpp ${PROJECT_SOURCE_DIR}/src/visibility/*.h
     ${PROJECT_SOURCE_DIR}/src/dm/*.cpp ${PROJECT_SOURCE_DIR}/src/dm/*.h ${PROJECT_SOURCE_DIR}/src/render/*.cpp
     ${PROJECT_SOURCE_DIR}/src/pipeline/configuration.cpp ${PROJECT_SOURCE_DIR}/src/study/direct_image.cpp)
list(SORT direct_sources)
set(direct_text "")
foreach(f ${direct_sources})
  file(READ ${f} content)
  string(APPEND direct_text "${content}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
string(SHA1 direct_hash "${direct_text}")
string(SUBSTRING ${direct_hash} 0 16 direct_hash)
# The path-traced truth's key: only what can change the path tracer's image (not the solver).
file(GLOB_RECURSE truth_sources CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/core/rng.h ${PROJECT_SOURCE_DIR}/src/geometry/*.cpp ${PROJECT_SOURCE_DIR}/src/geometry/*.h
     ${PROJECT_SOURCE_DIR}/src/scene/*.cpp ${PROJECT_SOURCE_DIR}/src/raycast/*.cpp
     ${PROJECT_SOURCE_DIR}/src/render/camera.cpp ${PROJECT_SOURCE_DIR}/src/reference/*.cpp
     ${PROJECT_SOURCE_DIR}/src/reference/*.h)
list(SORT truth_sources)
set(truth_text "")
foreach(f ${truth_sources})
  file(READ ${f} content)
  string(APPEND truth_text "${content}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
string(SHA1 truth_hash "${truth_text}")
string(SUBSTRING ${truth_hash} 0 16 truth_hash)
set_source_files_properties(study.cpp PROPERTIES COMPILE_DEFINITIONS
                            "PENUMBRA_SOLUTION_HASH=\"${solution_hash}\";PENUMBRA_TRUTH_HASH=\"${truth_hash}\";PENUMBRA_DIRECT_HASH=\"${direct_hash}\"")
