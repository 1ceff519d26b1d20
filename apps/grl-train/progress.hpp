#pragma once
// Progress of a run: on a terminal one line rewritten in place (episode, reward, ε, steps/s,
// ETA); into a pipe or file one plain line per episode (logs stay readable); nothing with
// --quiet.

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>

namespace grl::train {

class Progress {
 public:
  enum class Style { line, plain, quiet };

  static Style detect(bool quiet) {
    if (quiet) return Style::quiet;
    return ::isatty(::fileno(stdout)) ? Style::line : Style::plain;
  }

  Progress(Style style, std::int64_t total_episodes) : style_(style), total_(total_episodes) {}

  /// After each episode: `episode` of `phase_total` in this phase; `done_episodes` counts
  /// train and test episodes of the whole run; `seconds` is the wall time since this process
  /// started the phase's first episode, `episodes_this_process` how many it ran since.
  void episode(const char* phase, std::int64_t episode, std::int64_t phase_total,
               std::int64_t done_episodes, double reward, double epsilon, std::int64_t steps,
               double steps_per_second, double seconds, std::int64_t episodes_this_process) {
    if (style_ == Style::quiet) return;
    const std::int64_t left = std::max<std::int64_t>(0, total_ - done_episodes);
    const double eta = episodes_this_process > 0 ? seconds / static_cast<double>(episodes_this_process) *
                                                       static_cast<double>(left)
                                                 : 0.0;
    if (style_ == Style::line) {
      std::printf("\r\033[K%s %lld/%lld  reward %.2f  eps %.3f  %.0f steps/s  ETA %s", phase,
                  static_cast<long long>(episode), static_cast<long long>(phase_total), reward, epsilon,
                  steps_per_second, duration(eta).c_str());
    } else {
      std::printf("%s episode %lld/%lld reward %.4f epsilon %.3f steps %lld steps/s %.0f eta %s\n",
                  phase, static_cast<long long>(episode), static_cast<long long>(phase_total), reward,
                  epsilon, static_cast<long long>(steps), steps_per_second, duration(eta).c_str());
    }
    std::fflush(stdout);
  }

  /// A message between episodes (resume, checkpoint errors): ends the in-place line first.
  void note(const std::string& text) {
    if (style_ == Style::quiet) return;
    if (style_ == Style::line) std::printf("\r\033[K");
    std::printf("%s\n", text.c_str());
    std::fflush(stdout);
  }

  void finish() {
    if (style_ == Style::line) {
      std::printf("\n");
      std::fflush(stdout);
    }
  }

 private:
  static std::string duration(double s) {
    const auto t = static_cast<long long>(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, t / 60 % 60, t % 60);
    return buf;
  }

  Style style_;
  std::int64_t total_;
};

}  // namespace grl::train
