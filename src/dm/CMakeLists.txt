# CGAL (header-only) is used by arrangement.cpp only; keep it out of this module's headers.
find_package(CGAL 5.5 REQUIRED)
penumbra_add_library(dm SOURCES light_geometry.cpp culling.cpp events.cpp eee.cpp arrangement.cpp backprojection.cpp discontinuity_mesh.cpp check.cpp
                     DEPS penumbra_visibility
                     PRIVATE_DEPS CGAL::CGAL TBB::tbb)
