# bench_contact: contact cost per participating triangle per step (search + forces, with and
# without rebuilding the candidate list) for loose fragments of 1e3..1e6 triangles
# (docs/CONTACT.md).
add_executable(bench_contact ${CMAKE_CURRENT_LIST_DIR}/bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE blast_solid blast_common blast_warnings)
