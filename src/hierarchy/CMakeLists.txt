penumbra_add_library(hierarchy SOURCES mesh.cpp DEPS penumbra_scene)
