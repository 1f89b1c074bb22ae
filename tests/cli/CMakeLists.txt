# The command-line tools' shared rules (include/hexplorer/cli/): output files and signals.
hexplorer_test(test_output_file SOURCES test_output_file.cpp LIBS hexplorer::cli LABELS unit robustness)
hexplorer_test(test_stop_signals SOURCES test_stop_signals.cpp LIBS hexplorer::cli LABELS unit robustness)
find_package(CLI11 CONFIG REQUIRED)
hexplorer_test(test_options SOURCES test_options.cpp LIBS CLI11::CLI11 LABELS unit robustness)
