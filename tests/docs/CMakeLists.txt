# docs.paths: every repository path the README, CONTRIBUTING.md and docs/ name exists, and no
# tracked file refers to a folder outside the clone (docs/design.md decision 12). A grep, cheap.
add_test(NAME docs.paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_paths.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.paths PROPERTIES LABELS "docs")
