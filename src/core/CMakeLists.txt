penumbra_add_library(core SOURCES error.cpp log.cpp atomic_file.cpp memory.cpp DEPS TBB::tbb)
