#include "tausynth/contract/sweep_io.h"

#include <sys/stat.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"

namespace tausynth::contract {

std::string StringOr(const nlohmann::json& j, const char* key, const std::string& fallback) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
}

bool BoolOr(const nlohmann::json& j, const char* key, bool fallback) {
  return j.is_object() && j.contains(key) && j[key].is_boolean() ? j[key].get<bool>() : fallback;
}

JsonlFile ReadJsonl(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw InputError(path, 0, "", "is a directory, not a JSON Lines file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  JsonlFile f;
  size_t pos = 0;
  int no = 0;
  while (pos < text.size()) {
    ++no;
    const size_t nl = text.find('\n', pos);
    const bool complete = nl != std::string::npos;
    const size_t end = complete ? nl : text.size();
    const std::string line = text.substr(pos, end - pos);
    const bool last = !complete || nl + 1 >= text.size();
    pos = complete ? nl + 1 : text.size();
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      if (complete) f.complete_bytes = pos;
      continue;
    }
    nlohmann::json j;
    bool parsed = false;
    std::string why;
    try {
      j = nlohmann::json::parse(line);
      parsed = j.is_object();
      if (!parsed) why = "a line must be a JSON object";
    } catch (const nlohmann::json::exception& e) {
      why = std::string("not valid JSON: ") + e.what();
    }
    if (!parsed && last) {
      // A writer killed in the middle of its last line. (A prefix of a JSON object is never a
      // JSON object, so a last line that parses is whole, even without its newline.)
      f.dropped_partial_line = true;
      f.partial_line = no;
      break;
    }
    if (!parsed) throw InputError(path, no, "", why);
    f.lines.push_back({std::move(j), path, no});
    f.complete_bytes = pos;
    f.missing_newline = !complete;
  }
  return f;
}

JsonlAppender::JsonlAppender(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path, 0, "", std::string("cannot open for appending: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(path, 0, "",
                     e == EWOULDBLOCK ? "is being written by another sweep (the file is locked)"
                                      : std::string("cannot lock: ") + std::strerror(e));
  }
  // The new file's directory entry, so that the lines survive a crash of the machine too.
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

JsonlAppender::~JsonlAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void JsonlAppender::Truncate(std::uint64_t bytes) {
  if (::ftruncate(fd_, static_cast<off_t>(bytes)) != 0 || ::fsync(fd_) != 0)
    throw std::runtime_error("cannot truncate " + path_ + ": " + std::strerror(errno));
}

void JsonlAppender::Append(const std::string& text) {
  size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot append to " + path_ + ": " + std::strerror(errno));
    }
    off += static_cast<size_t>(n);
  }
  if (::fsync(fd_) != 0) throw std::runtime_error("cannot fsync " + path_ + ": " + std::strerror(errno));
}

SweepAudit AuditSweep(const SweepGrid& grid, const std::vector<JsonlLine>& lines, const Shard& shard) {
  SweepAudit a;
  // The options most lines share (ties: the first seen) are this sweep's.
  std::map<std::string, int> votes;
  std::vector<std::string> order;
  for (const JsonlLine& l : lines)
    if (l.value.contains("options_hash") && l.value["options_hash"].is_string() &&
        StringOr(l.value, "grid_hash") == grid.grid_hash()) {
      const std::string h = l.value["options_hash"].get<std::string>();
      if (!votes[h]++) order.push_back(h);
    }
  std::string options;
  int best = 0;
  for (const std::string& h : order)
    if (votes[h] > best) best = votes[h], options = h;

  std::map<long, std::vector<const JsonlLine*>> seen;
  for (const JsonlLine& l : lines) {
    const nlohmann::json& j = l.value;
    auto foreign = [&](const std::string& why) { a.foreign.push_back({l.where(), why}); };
    if (!j.contains("point") || !j["point"].is_object() || !j["point"].contains("index") ||
        !j["point"]["index"].is_number_integer() || !j.contains("grid_hash")) {
      foreign("not a line of a tausynth.sweep/2 sweep (no point or grid_hash)");
      continue;
    }
    if (!j["grid_hash"].is_string() || j["grid_hash"].get<std::string>() != grid.grid_hash()) {
      foreign("from another sweep: its grid_hash " + j["grid_hash"].dump() + " is not this config's " + grid.grid_hash() +
              " (another grid, plant, method, mode or [gain])");
      continue;
    }
    const long index = j["point"]["index"].get<long>();
    if (index < 0 || index >= grid.size()) {
      foreign("point index " + std::to_string(index) + " is outside the grid (0.." + std::to_string(grid.size() - 1) + ")");
      continue;
    }
    if (j["point"] != grid.Point(index)) {
      foreign("point " + std::to_string(index) + " has coordinates " + j["point"].dump() + ", the grid's are " +
              grid.Point(index).dump());
      continue;
    }
    // The plant the line was solved for must be the one the config gives at this point.
    if (j.contains("plant")) {
      double dist = INFINITY;
      try {
        dist = PlantDistance(ToSynthPlant(PlantFromJson(j["plant"], l.where())), ToSynthPlant(grid.PointConfig(index).plant));
      } catch (const std::exception&) {
      }
      if (!(dist <= 1e-9)) {
        foreign("point " + std::to_string(index) + ": its plant is not the one the config gives at this point");
        continue;
      }
    }
    if (!shard.Contains(index)) {
      foreign("point " + std::to_string(index) + " is not in shard " + std::to_string(shard.index) + "/" +
              std::to_string(shard.count));
      continue;
    }
    if (StringOr(j, "options_hash") != options) {
      foreign("made with other command-line options (options " + (j.contains("options") ? j["options"].dump() : "?") +
              "; most lines have options_hash " + options + ")");
      continue;
    }
    seen[index].push_back(&l);
  }
  for (long i = 0; i < grid.size(); ++i) {
    if (!shard.Contains(i)) continue;
    auto it = seen.find(i);
    if (it == seen.end()) {
      a.missing.push_back(i);
      continue;
    }
    a.points[i] = it->second.front();
    if (it->second.size() > 1) {
      SweepAudit::Duplicate d{i, {}};
      for (const JsonlLine* l : it->second) d.where.push_back(l->where());
      a.duplicated.push_back(d);
    }
  }
  return a;
}

std::string SweepAudit::Report(const SweepGrid& grid) const {
  std::ostringstream s;
  if (!missing.empty()) {
    s << missing.size() << " missing point" << (missing.size() > 1 ? "s" : "") << ":\n";
    for (long i : missing) s << "  missing point " << i << " (" << grid.Describe(i) << ")\n";
  }
  for (const Duplicate& d : duplicated) {
    s << "  duplicated point " << d.index << " (" << grid.Describe(d.index) << "):";
    for (const std::string& w : d.where) s << " " << w;
    s << "\n";
  }
  for (const Foreign& f : foreign) s << "  foreign line " << f.where << ": " << f.reason << "\n";
  return s.str();
}

SweepProgress::SweepProgress(long total, long already_done, long already_certified, bool quiet)
    : total_(total), done_(already_done), certified_(already_certified), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

double SweepProgress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void SweepProgress::Point(bool certified) {
  ++done_;
  ++run_;
  certified_ += certified;
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  // A terminal line is redrawn twice a second; a log (Slurm, CI) gets a line every 5 s.
  if (done_ < total_ && since < (tty_ ? 0.5 : 5.0)) return;
  last_print_ = now;
  Print(done_ >= total_);
}

void SweepProgress::Finish() {
  if (quiet_ || run_ == 0) return;
  if (done_ < total_) Print(true);  // stopped early: end the terminal line
}

void SweepProgress::Print(bool last) {
  const double el = elapsed_s();
  const double rate = el > 0 ? run_ / el : 0.0;
  const long left = total_ - done_;
  char eta[32];
  if (left == 0) std::snprintf(eta, sizeof eta, "done");
  else if (rate > 0) std::snprintf(eta, sizeof eta, "ETA %.0f s", left / rate);
  else std::snprintf(eta, sizeof eta, "ETA ?");
  std::fprintf(stderr, "sweep: %ld/%ld points (%.0f%%), %ld certified, %.3g points/s, %.1f s, %s%s", done_, total_,
               total_ > 0 ? 100.0 * done_ / total_ : 100.0, certified_, rate, el, eta,
               tty_ && !last ? "   \r" : "\n");
  std::fflush(stderr);
}

}  // namespace tausynth::contract
