add_executable(penumbra main.cpp cmd_info.cpp cmd_render.cpp cmd_solve.cpp cmd_compare.cpp cmd_probe.cpp cmd_study.cpp cmd_dm.cpp cmd_reference.cpp
                        cmd_view.cpp viewer_page.cpp)
# `view` copies three.js from the npm tools folder (scripts/install-npm-tools.sh) unless given --three
target_compile_definitions(penumbra PRIVATE PENUMBRA_THREE_DIR="${PROJECT_SOURCE_DIR}/build/npm/node_modules/three")
target_link_libraries(penumbra PRIVATE penumbra_study CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb penumbra_options)
# Everything, for benchmarks and tools.
add_library(penumbra_all INTERFACE)
target_link_libraries(penumbra_all INTERFACE penumbra_study)
