# The parts and their dependency directions (docs/architecture.md), checked on the sources.
hexplorer_test(test_part_dependencies SOURCES test_part_dependencies.cpp LABELS unit)
# Prose states what is: no commit hashes, no words about issues, the main line or former values.
hexplorer_test(test_no_history SOURCES test_no_history.cpp LABELS unit)
