penumbra_add_library(geometry SOURCES polygon.cpp form_factor.cpp sampling.cpp predicates.cpp DEPS penumbra_core)
