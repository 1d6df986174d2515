#include "command_support.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "tausynth/contract/errors.h"

namespace tausynth::cli {

std::function<void(int, int)> ProgressPrinter(const std::string& label, bool quiet) {
  if (quiet) return nullptr;
  // On a terminal one line rewritten in place (\r) every 0.5 s; in a log (stderr not a terminal)
  // plain lines, at most one every 5 s, so that a CI log stays readable.
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const double every_s = tty ? 0.5 : 5.0;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  auto start = std::make_shared<std::chrono::steady_clock::time_point>(*last);
  return [label, last, start, tty, every_s](int done, int total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && std::chrono::duration<double>(now - *last).count() < every_s) return;
    *last = now;
    const double el = std::chrono::duration<double>(now - *start).count();
    std::fprintf(stderr, "%s: %d/%d (%.1f s)%s", label.c_str(), done, total, el, done >= total || !tty ? "\n" : "\r");
    std::fflush(stderr);
  };
}

}  // namespace tausynth::cli
