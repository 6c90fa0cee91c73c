# The tracer test participant: a model in a folder of its own. Its keys (schema.cpp), its
# model (tracer.hpp), its main and its test are all here; tests/coupling/CMakeLists.txt picks
# the folder up by its CMakeLists.txt.
add_library(blast_test_tracer_schema STATIC schema.cpp)
target_link_libraries(blast_test_tracer_schema PUBLIC blast_common PRIVATE blast_warnings)

add_executable(blast_test_tracer main.cpp)
target_link_libraries(blast_test_tracer PRIVATE blast_test_tracer_schema blast_warnings)

add_executable(test_tracer test_tracer.cpp)
target_link_libraries(test_tracer PRIVATE blast_test_tracer_schema GTest::gtest_main
                                          blast_warnings)
gtest_discover_tests(test_tracer)

set(BLAST_TEST_PARTICIPANTS ${BLAST_TEST_PARTICIPANTS} blast_test_tracer PARENT_SCOPE)
