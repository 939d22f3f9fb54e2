penumbra_add_library(study SOURCES study.cpp report.cpp truth.cpp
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
     ${PROJECT_SOURCE_DIR}/src/study/study.cpp ${PROJECT_SOURCE_DIR}/src/study/truth.cpp)
list(SORT solution_sources)
set(solution_text "")
foreach(f ${solution_sources})
  file(READ ${f} content)
  string(APPEND solution_text "${content}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
endforeach()
string(SHA1 solution_hash "${solution_text}")
string(SUBSTRING ${solution_hash} 0 16 solution_hash)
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
                            "PENUMBRA_SOLUTION_HASH=\"${solution_hash}\";PENUMBRA_TRUTH_HASH=\"${truth_hash}\"")
