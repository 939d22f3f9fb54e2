# The path-traced ground truth. It shares only the scene, the ray caster and render's camera, images and
# metrics with the rest; it does not use the radiosity solver, the element mesh or the visibility oracle.
penumbra_add_library(reference SOURCES path_tracer.cpp reference.cpp
                     DEPS penumbra_render penumbra_raycast penumbra_scene
                     PRIVATE_DEPS TBB::tbb)
