# The command-line tools' shared rules (include/hexplorer/cli/): output files and signals.
hexplorer_test(test_output_file SOURCES test_output_file.cpp LIBS hexplorer::cli LABELS unit robustness)
hexplorer_test(test_stop_signals SOURCES test_stop_signals.cpp LIBS hexplorer::cli LABELS unit robustness)
