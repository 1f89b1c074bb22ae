# The parts and their dependency directions (docs/architecture.md), checked on the sources.
hexplorer_test(test_part_dependencies SOURCES test_part_dependencies.cpp LABELS unit)
