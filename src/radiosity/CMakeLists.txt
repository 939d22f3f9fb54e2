penumbra_add_library(radiosity SOURCES solver.cpp output.cpp DEPS penumbra_hierarchy penumbra_raycast
                     PRIVATE_DEPS TBB::tbb nlohmann_json::nlohmann_json)
