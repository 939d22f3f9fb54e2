# Dependencies only point downwards:
# cli → study → reference → render → radiosity → hierarchy → dm → visibility → raycast → scene → geometry → core
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(scene)
add_subdirectory(raycast)
add_subdirectory(visibility)
add_subdirectory(dm)
add_subdirectory(hierarchy)
add_subdirectory(radiosity)
add_subdirectory(render)
add_subdirectory(reference)
add_subdirectory(study)
add_subdirectory(cli)

# The layering test (tests/layering) checks every module's link libraries against src/layering.txt, the
# one declaration of who may use whom: record them (evaluated at generate time) for it.
file(STRINGS layering.txt layering_modules REGEX "^[a-z_]+:")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS layering.txt)
set(layering_links "")
foreach(line ${layering_modules})
  string(REGEX REPLACE ":.*" "" module "${line}")
  set(target penumbra_${module})
  if(module STREQUAL "cli")
    set(target penumbra)
  endif()
  string(APPEND layering_links "${module}: $<JOIN:$<TARGET_PROPERTY:${target},LINK_LIBRARIES>, >\n")
endforeach()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/layering_links.txt CONTENT "${layering_links}")
