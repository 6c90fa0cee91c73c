# Four layers (docs/CONTRIBUTING.md rule 11): unit/, verification/, coupling/, regression/; and bench/,
# which holds benchmarks (never timed tests).
include(GoogleTest)
add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(coupling)
foreach(layer verification regression)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
if(BLAST_BUILD_BENCH)
  add_subdirectory(bench)
endif()
