penumbra_add_library(geometry SOURCES polygon.cpp form_factor.cpp sampling.cpp DEPS penumbra_core)
