#pragma once
// What hexplorer-campaign says while runs go: on a terminal one bar redrawn in place (done,
// running, outcomes so far, time left); otherwise one line a finished run, for logs.
#include <chrono>
#include <cstdio>
#include <string>

#include "hexplorer/campaign/runner.hpp"
#include "hexplorer/campaign/summary.hpp"

namespace campaign_app {

class Progress {
 public:
  Progress(bool tty, bool quiet) : tty_(tty && !quiet), quiet_(quiet) {}

  void planned(int to_run, int skipped) {
    total_ = to_run;
    if (skipped > 0 && !quiet_)
      std::fprintf(stderr, "hexplorer-campaign: %d runs already in the results, %d to run\n", skipped, to_run);
  }

  void started(const hexplorer::campaign::Run&) {
    ++running_;
    draw(true);
  }

  void finished(const hexplorer::campaign::Result& r) {
    using hexplorer::campaign::classify;
    --running_;
    ++done_;
    ++counts_[static_cast<int>(classify(r))];
    if (quiet_) return;
    if (!tty_) {
      std::string detail;
      const auto o = classify(r, &detail);
      std::fprintf(stderr, "[%d/%d] %s: %s%s%s%s, %.2f s\n", done_, total_, r.id.c_str(),
                   hexplorer::campaign::outcome_name(o), detail.empty() ? "" : " (", detail.c_str(),
                   detail.empty() ? "" : ")", r.wall_s);
      return;
    }
    draw(true);
  }

  /// A run stopped along with the campaign (no result: it runs again on resume).
  void interrupted(const hexplorer::campaign::Run& r) {
    --running_;
    if (quiet_) return;
    if (tty_) std::fprintf(stderr, "\r\x1b[K");
    std::fprintf(stderr, "hexplorer-campaign: %s: stopped with the campaign; no result (it runs again on resume)\n",
                 r.id.c_str());
    draw(true);
  }

  void tick() { draw(false); }

  /// A message on its own line (the bar is drawn again below it).
  void note(const std::string& text) {
    if (quiet_) return;
    if (tty_) std::fprintf(stderr, "\r\x1b[K");
    std::fprintf(stderr, "hexplorer-campaign: %s\n", text.c_str());
    draw(true);
  }

  void done(const hexplorer::campaign::RunnerSummary& s) {
    if (quiet_) return;
    if (tty_) {
      draw(true);
      std::fprintf(stderr, "\n");
    }
    std::fprintf(stderr, "hexplorer-campaign: %d runs done, %d already in the results%s%s\n", s.finished, s.skipped,
                 s.interrupted > 0 ? (", " + std::to_string(s.interrupted) + " stopped with the campaign").c_str() : "",
                 s.stopped ? ", the rest not started (stopped)" : "");
  }

 private:
  void draw(bool now) {
    if (!tty_) return;
    const auto t = std::chrono::steady_clock::now();
    if (!now && t - last_ < std::chrono::milliseconds(250)) return;
    last_ = t;
    const double elapsed = std::chrono::duration<double>(t - start_).count();
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? done_ * kWidth / total_ : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::string tally;
    for (int k = 0; k < 7; ++k)
      if (counts_[k] > 0)
        tally += std::string(tally.empty() ? "" : ", ") + std::to_string(counts_[k]) + " " +
                 hexplorer::campaign::outcome_name(static_cast<hexplorer::campaign::Outcome>(k));
    std::string left = "";
    if (done_ > 0 && done_ < total_) {
      const double eta = elapsed / done_ * (total_ - done_);
      left = ", ~" + clock_text(eta) + " left";
    }
    std::fprintf(stderr, "\r\x1b[K[%s] %d/%d, %d running%s%s  %s%s", bar.c_str(), done_, total_, running_,
                 tally.empty() ? "" : "  ", tally.c_str(), clock_text(elapsed).c_str(), left.c_str());
    std::fflush(stderr);
  }

  static std::string clock_text(double s) {
    const long n = static_cast<long>(s + 0.5);
    char buf[32];
    if (n >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", n / 3600, n / 60 % 60, n % 60);
    else std::snprintf(buf, sizeof buf, "%ld:%02ld", n / 60, n % 60);
    return buf;
  }

  int total_ = 0, done_ = 0, running_ = 0;
  int counts_[7] = {};
  bool tty_, quiet_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

}  // namespace campaign_app
