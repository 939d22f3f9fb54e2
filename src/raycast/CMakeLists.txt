penumbra_add_library(raycast SOURCES ray_caster.cpp DEPS penumbra_scene PRIVATE_DEPS embree TBB::tbb)
