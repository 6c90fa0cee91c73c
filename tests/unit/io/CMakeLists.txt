add_executable(test_io test_h5_xdmf.cpp test_state_file.cpp)
target_link_libraries(test_io PRIVATE blast_common GTest::gtest_main blast_warnings)
gtest_discover_tests(test_io)

# scene.xdmf opened by a real XDMF reader (VTK's, from Debian's python3-paraview, importable by
# Debian's /usr/bin/python3 only): skipped when it is not installed.
add_executable(xdmf_scene_fixture xdmf_scene_fixture.cpp)
target_link_libraries(xdmf_scene_fixture PRIVATE blast_common blast_warnings)
add_test(NAME XdmfRealReader
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/xdmf_reader_check.py
                 --fixture $<TARGET_FILE:xdmf_scene_fixture> ${CMAKE_CURRENT_BINARY_DIR}/xdmf_reader)
set_tests_properties(XdmfRealReader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
