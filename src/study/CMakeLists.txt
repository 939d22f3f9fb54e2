penumbra_add_library(study SOURCES study.cpp report.cpp truth.cpp direct_image.cpp
                     DEPS penumbra_pipeline penumbra_reference penumbra_render penumbra_visibility penumbra_dm
                     PRIVATE_DEPS nlohmann_json::nlohmann_json TBB::tbb)

# penumbra_source_hash(VAR GLOBS...): the first 16 hex digits of the SHA1 of the files the globs match
# (sorted, concatenated), in VAR; CMake re-configures when one of them changes.
function(penumbra_source_hash var)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${ARGN})
  list(SORT sources)
  set(text "")
  foreach(f ${sources})
    file(READ ${f} content)
    string(APPEND text "${content}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f})
  endforeach()
  string(SHA1 hash "${text}")
  string(SUBSTRING ${hash} 0 16 hash)
  set(${var} ${hash} PARENT_SCOPE)
endfunction()

set(src ${PROJECT_SOURCE_DIR}/src)
# The reference cache key includes a hash of every source file that can change a solution, so that a
# changed solver never reuses a stale reference.
penumbra_source_hash(solution_hash
     ${src}/geometry/*.cpp ${src}/geometry/*.h ${src}/scene/*.cpp ${src}/raycast/*.cpp ${src}/visibility/*.cpp
     ${src}/dm/*.cpp ${src}/hierarchy/*.cpp ${src}/radiosity/*.cpp ${src}/radiosity/*.h ${src}/render/*.cpp
     ${src}/pipeline/*.cpp ${src}/study/study.cpp ${src}/study/truth.cpp ${src}/study/direct_image.cpp)
# The exact direct image's key: what can change it (the scene, the discontinuity mesh and its
# backprojections, the renderer), not the solver, the final gather or the study's own code, so that
# experiments on those keep the (expensive, on books) direct image.
penumbra_source_hash(direct_hash
     ${src}/core/rng.h ${src}/geometry/*.cpp ${src}/geometry/*.h ${src}/scene/*.cpp ${src}/raycast/*.cpp
     ${src}/visibility/*.cpp ${src}/visibility/*.h ${src}/dm/*.cpp ${src}/dm/*.h ${src}/render/*.cpp
     ${src}/pipeline/configuration.cpp ${src}/study/direct_image.cpp)
# The path-traced truth's key: only what can change the path tracer's image (not the solver).
penumbra_source_hash(truth_hash
     ${src}/core/rng.h ${src}/geometry/*.cpp ${src}/geometry/*.h ${src}/scene/*.cpp ${src}/raycast/*.cpp
     ${src}/render/camera.cpp ${src}/reference/*.cpp ${src}/reference/*.h)
set_source_files_properties(study.cpp PROPERTIES COMPILE_DEFINITIONS
                            "PENUMBRA_SOLUTION_HASH=\"${solution_hash}\";PENUMBRA_TRUTH_HASH=\"${truth_hash}\";PENUMBRA_DIRECT_HASH=\"${direct_hash}\"")
