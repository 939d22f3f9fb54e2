penumbra_add_library(render SOURCES image.cpp tonemap.cpp camera.cpp renderer.cpp direct.cpp
                     DEPS penumbra_raycast
                     PRIVATE_DEPS PkgConfig::STB OpenEXR::OpenEXR TBB::tbb)
