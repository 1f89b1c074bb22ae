#include "hexplorer/cli/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "hexplorer/cli/stop_signals.hpp"

namespace hexplorer::cli {

namespace {

namespace fs = std::filesystem;

bool fail(std::string* why, const std::string& option, const std::string& path, const std::string& reason) {
  if (why) {
    // Appended piece by piece: GCC 12 misreads chained string + at -O3 (-Wrestrict).
    why->clear();
    why->append(option).append(" '").append(path).append("': ").append(reason);
  }
  return false;
}

enum class Kind { kRefused, kReplace, kDirect };

/// What `path` names, and (for kReplace) the file to write beside and over.
Kind classify(const std::string& path, const std::string& option, std::string& target, std::string* why) {
  if (path.empty()) return fail(why, option, path, "an empty path names no file"), Kind::kRefused;
  if (path == "-") {
    target.assign(1, '-');  // not = "-": GCC 12 misreads that at -O3 (-Wrestrict)
    return Kind::kDirect;
  }
  std::error_code ec;
  fs::path p(path);
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    // A link: what it resolves to decides; a dangling link's target is created.
    const fs::path resolved = fs::weakly_canonical(p, ec);
    if (ec) return fail(why, option, path, "cannot resolve the link: " + ec.message()), Kind::kRefused;
    p = resolved;
  }
  const fs::path abs = fs::absolute(p, ec);
  if (ec) return fail(why, option, path, ec.message()), Kind::kRefused;
  const fs::path parent = abs.parent_path();
  if (abs == abs.root_path() || parent == abs.root_path())
    return fail(why, option, path, "refusing to write at the root of the file system"), Kind::kRefused;
  if (stat(p.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail(why, option, path, "is a directory"), Kind::kRefused;
    if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode) || S_ISSOCK(st.st_mode)) {
      target = p.string();
      return Kind::kDirect;
    }
    if (!S_ISREG(st.st_mode)) return fail(why, option, path, "is not a regular file, FIFO or device"), Kind::kRefused;
  } else if (errno != ENOENT) {
    return fail(why, option, path, std::strerror(errno)), Kind::kRefused;
  }
  if (!fs::is_directory(parent, ec))
    return fail(why, option, path, "the folder " + parent.string() + " does not exist"), Kind::kRefused;
  target = p.string();
  return Kind::kReplace;
}

}  // namespace

bool check_output_path(const std::string& path, const std::string& option, std::string* why) {
  std::string target;
  return classify(path, option, target, why) != Kind::kRefused;
}

OutputFile::~OutputFile() { abandon(); }

bool OutputFile::open(const std::string& path, const std::string& option, std::string* why, bool stream) {
  abandon();
  option_ = option;
  const Kind k = classify(path, option, target_, why);
  if (k == Kind::kRefused) return false;
  direct_ = k == Kind::kDirect;
  writing_ = target_ == "-" ? std::string("/dev/stdout") : direct_ ? target_ : target_ + ".partial";
  if (!direct_) registration_ = StopSignals::register_temporary(writing_);
  if (stream) {
    if (target_ == "-") {
      file_ = stdout;
      own_stream_ = false;
    } else {
      file_ = std::fopen(writing_.c_str(), "wb");
      own_stream_ = true;
      if (!file_) {
        const std::string reason = std::strerror(errno);
        StopSignals::release_temporary(registration_);
        registration_ = -1;
        return fail(why, option, path, "cannot open " + writing_ + ": " + reason);
      }
    }
  }
  open_ = true;
  return true;
}

bool OutputFile::write(std::string_view data, std::string* why) {
  if (!file_) return fail(why, option_, target_, "not open for writing");
  if (std::fwrite(data.data(), 1, data.size(), file_) != data.size())
    return fail(why, option_, target_, std::string("write failed: ") + std::strerror(errno));
  return true;
}

bool OutputFile::commit(std::string* why) {
  if (!open_) return true;
  bool ok = true;
  std::string reason;
  if (file_) {
    if (std::fflush(file_) != 0) ok = false, reason = std::strerror(errno);
    if (own_stream_ && std::fclose(file_) != 0 && ok) ok = false, reason = std::strerror(errno);
    file_ = nullptr;
  }
  if (ok && !direct_ && std::rename(writing_.c_str(), target_.c_str()) != 0)
    ok = false, reason = "cannot rename " + writing_ + " to " + target_ + ": " + std::strerror(errno);
  if (!ok) {
    if (!direct_) std::remove(writing_.c_str());
    StopSignals::release_temporary(registration_);
    registration_ = -1;
    open_ = false;
    return fail(why, option_, target_, reason);
  }
  StopSignals::release_temporary(registration_);
  registration_ = -1;
  open_ = false;
  return true;
}

void OutputFile::abandon() {
  if (file_) {
    if (own_stream_) std::fclose(file_);
    else std::fflush(file_);
    file_ = nullptr;
  }
  if (open_ && !direct_) std::remove(writing_.c_str());
  StopSignals::release_temporary(registration_);
  registration_ = -1;
  open_ = false;
}

}  // namespace hexplorer::cli
