# The pipeline: the configurations of the 2×2 (the one factory of a mesh and a visibility), one run of a
# configuration, and the standard outputs of the commands that run them (solve, probe; study's runs).
penumbra_add_library(pipeline SOURCES configuration.cpp solve.cpp probe.cpp dm_outputs.cpp
                     DEPS penumbra_render penumbra_radiosity penumbra_hierarchy penumbra_dm penumbra_visibility
                          penumbra_raycast penumbra_scene
                     PRIVATE_DEPS nlohmann_json::nlohmann_json)
