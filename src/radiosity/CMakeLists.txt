penumbra_add_library(radiosity SOURCES solver.cpp clusters.cpp output.cpp DEPS penumbra_hierarchy penumbra_raycast penumbra_visibility
                     PRIVATE_DEPS TBB::tbb nlohmann_json::nlohmann_json)
