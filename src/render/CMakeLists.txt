penumbra_add_library(render SOURCES image.cpp tonemap.cpp camera.cpp renderer.cpp direct.cpp
                                    solution_view.cpp ply.cpp compare.cpp
                     DEPS penumbra_radiosity penumbra_raycast
                     PRIVATE_DEPS PkgConfig::STB OpenEXR::OpenEXR TBB::tbb)
