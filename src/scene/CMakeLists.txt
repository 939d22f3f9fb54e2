penumbra_add_library(scene SOURCES scene.cpp load.cpp DEPS penumbra_geometry
                     PRIVATE_DEPS tinyobjloader::tinyobjloader_double nlohmann_json::nlohmann_json)
