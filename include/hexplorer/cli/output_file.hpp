#pragma once
/// \file output_file.hpp
/// An output file written whole or not at all, without replacing what the user pointed at
/// (not real-time; compiled: target hexplorer::cli, src/cli/output_file.cpp).
///
/// Where the bytes go depends on what the path names:
///  - a regular file, or nothing yet: a temporary file beside it (`<name>.partial`),
///    renamed over it by `commit()`; until then the old file is untouched, and a run that
///    ends without `commit()` removes the temporary (`abandon()`, the destructor);
///  - a symbolic link: the same, beside and over the file it resolves to (the link stays);
///  - a FIFO, a character device (through a link too, e.g. /dev/stdout) or "-" (standard
///    output): written directly; there is nothing to rename and nothing to remove;
///  - "", "/", a path directly under "/", a directory, a path whose folder does not exist:
///    refused by `open()`, naming the option and the reason.
///
/// Libraries that write by path (FFmpeg, Cairo) write to `writing_path()`.
/// The temporaries of open files are registered with cli::StopSignals so a second signal
/// can remove them before the process ends (stop_signals.hpp).
#include <cstdio>
#include <string>
#include <string_view>

namespace hexplorer::cli {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Prepares `path` for writing (`option` names it in messages, e.g. "--report").  Opens
  /// the stream unless `stream` is false (a library then writes `writing_path()` itself).
  /// False with the reason; nothing is created then.
  bool open(const std::string& path, const std::string& option, std::string* why, bool stream = true);

  /// The open stream (null when opened without one).
  std::FILE* stream() const { return file_; }
  /// Appends `data`; false with the reason (the disk full, a closed pipe).
  bool write(std::string_view data, std::string* why);
  /// Flushes and closes the stream, then renames the temporary into place; false with the
  /// reason (the temporary is removed then).  Idempotent once it succeeded.
  bool commit(std::string* why);
  /// Removes the temporary (if any) and closes the stream; the target stays as it was.
  void abandon();

  bool is_open() const { return open_; }
  /// True when the path is written directly (FIFO, device, "-"), not through a temporary.
  bool direct() const { return direct_; }
  /// Where the bytes go: the temporary, the device/FIFO path, or "/dev/stdout" for "-".
  const std::string& writing_path() const { return writing_; }
  /// The file the output becomes ("-" for standard output).
  const std::string& target_path() const { return target_; }

 private:
  std::FILE* file_ = nullptr;
  bool open_ = false, direct_ = false, own_stream_ = false;
  int registration_ = -1;
  std::string target_, writing_, option_;
};

/// Checks an output path without creating anything: the refusals of OutputFile::open.
bool check_output_path(const std::string& path, const std::string& option, std::string* why);

}  // namespace hexplorer::cli
