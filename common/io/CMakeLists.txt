target_sources(blast_common PRIVATE h5_file.cpp state_file.cpp xdmf.cpp)
target_include_directories(blast_common SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(blast_common PUBLIC ${HDF5_C_LIBRARIES})
target_compile_definitions(blast_common PRIVATE ${HDF5_C_DEFINITIONS})
