# blast_common: config, coupling, grid, io, log (docs/DESIGN.md §9). Each concept folder adds its
# own sources to this one library.
add_library(blast_common STATIC)
target_include_directories(blast_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(blast_common
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen Boost::headers fmt::fmt spdlog::spdlog
         Threads::Threads rt
  PRIVATE blast_warnings)
target_compile_definitions(blast_common PUBLIC SPDLOG_FMT_EXTERNAL)
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/common/version.hpp @ONLY)

foreach(concept config coupling grid io)
  add_subdirectory(${concept})
endforeach()
