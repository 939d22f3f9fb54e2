penumbra_add_library(scene SOURCES scene.cpp load.cpp load_text.cpp obj_load.cpp gltf_load.cpp snap.cpp DEPS penumbra_geometry
                     PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::STB)
