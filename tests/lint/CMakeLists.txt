# Checks of the source tree itself (no build products): one add_test per script.
# Every file, section (§N) and rule a comment or document cites exists (scripts/check_doc_refs.py).
add_test(NAME DocReferences COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_doc_refs.py ${PROJECT_SOURCE_DIR})
# No function over 80 lines unless it says why (// long-function: <why>; docs/CONTRIBUTING.md
# rule 3), scripts/check_function_length.py; and the checker's own tests on made-up sources.
add_test(NAME FunctionLength COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py ${PROJECT_SOURCE_DIR})
add_test(NAME FunctionLengthChecker COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/lint/test_check_function_length.py)
# The reference checker's own tests on made-up repositories.
add_test(NAME DocReferencesChecker COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/lint/test_check_doc_refs.py)
# The work-precision report's analysis (exact references, orders, headline, failed runs kept)
# and its quick gas and solid sweeps run end to end on the built coupler (scripts/work_precision.py).
# Debian's interpreter, which has python3-matplotlib and python3-h5py (scripts/install-deps.sh);
# a python3 earlier on PATH may not.
add_test(NAME WorkPrecisionReport COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/lint/test_work_precision.py $<TARGET_FILE:coupler>)
