penumbra_add_library(core SOURCES error.cpp log.cpp DEPS TBB::tbb)
