# CGAL (header-only) is used by exact_visibility.cpp only; keep it out of this module's headers.
find_package(CGAL 5.5 REQUIRED)
penumbra_add_library(visibility SOURCES visible_source.cpp exact_visibility.cpp ray_visibility.cpp shaft.cpp
                     DEPS penumbra_raycast PRIVATE_DEPS CGAL::CGAL)
