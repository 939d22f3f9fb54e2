# placeholder until the render module lands
add_library(penumbra_render INTERFACE)
target_link_libraries(penumbra_render INTERFACE penumbra_raycast)
