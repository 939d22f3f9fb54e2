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
