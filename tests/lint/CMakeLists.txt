# Checks of the source tree itself (no build products): one add_test per script.
# Every file, section (§N) and rule a comment or document cites exists (scripts/check_doc_refs.py).
add_test(NAME DocReferences COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_doc_refs.py ${PROJECT_SOURCE_DIR})
