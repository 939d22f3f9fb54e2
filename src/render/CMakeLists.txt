penumbra_add_library(render SOURCES image.cpp tonemap.cpp camera.cpp renderer.cpp direct.cpp
                                    solution_view.cpp ply.cpp glb.cpp compare.cpp dm_view.cpp dm_svg.cpp
                                    photometric.cpp cairo_png.cpp leaf_triangles.cpp leaf_mesh.cpp plot.cpp
                     DEPS penumbra_radiosity penumbra_raycast penumbra_dm
                     PRIVATE_DEPS PkgConfig::STB OpenEXR::OpenEXR TBB::tbb PkgConfig::CAIRO nlohmann_json::nlohmann_json)
