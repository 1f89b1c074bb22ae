#pragma once
/// \file command_line.hpp
/// The hexplorer-sim command line a manifest run determines (docs/campaigns.md, "From a
/// run to a command line"), and the files of a run's folder (not real-time; compiled:
/// target hexplorer::campaign, src/campaign/command_line.cpp).
///
/// The process runs in its run's folder (<out>/<id>/) and names its files relative to it, so
/// the same run gives the same arguments wherever the campaign's folder is and whichever
/// engine (the local runner, a Slurm task) starts it.  Every option with a value is written
/// `--name=value`: a negative number is then never taken for an option.
#include <string>
#include <vector>

#include "hexplorer/campaign/manifest.hpp"

namespace hexplorer::campaign {

/// The files of a run's folder.
namespace files {
inline constexpr const char* kCommand = "command.txt";    ///< the command line, one shell line
inline constexpr const char* kCommands = "commands.csv";  ///< a schedule as --commands reads it
inline constexpr const char* kReport = "report.json";
inline constexpr const char* kTelemetry = "telemetry.csv";
inline constexpr const char* kStdout = "stdout.txt";
inline constexpr const char* kStderr = "stderr.txt";
}  // namespace files

/// The arguments after the program: backend, duration, commands, seed, start, world, faults,
/// the report, and the telemetry when `telemetry`.
std::vector<std::string> sim_arguments(const Run& run, bool telemetry);

/// A schedule as the CSV `--commands` reads (header t,vx,vz,wy,heave; numbers that read back
/// exactly); "" for a constant command.
std::string commands_csv(const Run& run);

/// `s` quoted for a POSIX shell when it needs it ('...' with ' written '\'').
std::string shell_quote(const std::string& s);
/// `program` and `args` as one shell line.
std::string shell_line(const std::string& program, const std::vector<std::string>& args);

}  // namespace hexplorer::campaign
