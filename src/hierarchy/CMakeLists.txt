# CGAL (header-only) is used by dm_hierarchy.cpp only (the shadow region's constrained triangulation);
# keep it out of this module's headers.
find_package(CGAL 5.5 REQUIRED)
penumbra_add_library(hierarchy SOURCES mesh.cpp dm_hierarchy.cpp contact.cpp DEPS penumbra_scene penumbra_dm
                     PRIVATE_DEPS CGAL::CGAL)
