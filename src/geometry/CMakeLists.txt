penumbra_add_library(geometry SOURCES polygon.cpp DEPS penumbra_core)
