# hexplorer::cli — what every command-line tool of the project shares: output files written
# whole or not at all without replacing what the user pointed at, and the SIGINT/SIGTERM
# rule (stop at the next tick and close the outputs whole; a second signal removes the
# partial files and ends the process).  Needs only the C++ and POSIX libraries.
hexplorer_add_part(cli SOURCES output_file.cpp stop_signals.cpp)
