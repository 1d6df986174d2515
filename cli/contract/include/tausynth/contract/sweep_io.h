#pragma once
// The JSON Lines file of a sweep: reading it back (a killed writer leaves at most one partial last
// line, which is dropped), appending one flushed and fsync'ed line per finished point, auditing a
// set of lines against the grid of a config (missing, duplicated and foreign points), and the
// progress line of a running sweep.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tausynth/contract/sweep_plan.h"

namespace tausynth::contract {

/// j[key] if it is a string (or a bool), else the fallback: a malformed line is then foreign or
/// not certified, never an exception.
std::string StringOr(const nlohmann::json& j, const char* key, const std::string& fallback = "");
bool BoolOr(const nlohmann::json& j, const char* key, bool fallback = false);

/// One parsed line and where it came from.
struct JsonlLine {
  nlohmann::json value;
  std::string file;
  int line = 0;
  std::string where() const { return file + ":" + std::to_string(line); }
};

struct JsonlFile {
  std::vector<JsonlLine> lines;
  /// The last line was cut off (no newline) or is not JSON: a writer was killed while writing
  /// it. It is not in `lines`.
  bool dropped_partial_line = false;
  int partial_line = 0;
  /// Bytes up to the end of the last complete line (where appending continues).
  std::uint64_t complete_bytes = 0;
  /// The last line is whole but has no newline (an edited file): append one before more lines.
  bool missing_newline = false;
};

/// Read a JSON Lines file. Blank lines are skipped; a last line that is cut off or not JSON is
/// dropped (see JsonlFile); any other line that is not a JSON object is an InputError naming
/// file:line.
JsonlFile ReadJsonl(const std::string& path);

/// Appends lines to a file, each with one write() and an fsync, so that a kill -9 leaves every
/// appended line whole. The file is locked (flock) while open: a second sweep on the same file is
/// refused instead of interleaving.
class JsonlAppender {
 public:
  /// Opens (creating if needed) and locks `path`. Throws InputError if it cannot be opened or
  /// another process holds the lock. Read the file after this, so that no other sweep can add
  /// to it in between.
  explicit JsonlAppender(const std::string& path);
  ~JsonlAppender();
  JsonlAppender(const JsonlAppender&) = delete;
  JsonlAppender& operator=(const JsonlAppender&) = delete;
  /// Cut the file to `bytes` (dropping a partial last line) and fsync.
  void Truncate(std::uint64_t bytes);
  /// Append `text` (one or more whole lines) and fsync. Throws std::runtime_error on failure.
  void Append(const std::string& text);

 private:
  std::string path_;
  int fd_ = -1;
};

/// A set of sweep lines checked against the grid of a config.
struct SweepAudit {
  /// Index -> the accepted line (the first one for a duplicated point).
  std::map<long, const JsonlLine*> points;
  std::vector<long> missing;  ///< grid indices without a line (in the shard, if one is given)
  struct Duplicate {
    long index;
    std::vector<std::string> where;  ///< every line of the point, the accepted one first
  };
  std::vector<Duplicate> duplicated;
  struct Foreign {
    std::string where;
    std::string reason;
  };
  std::vector<Foreign> foreign;
  bool ok() const { return missing.empty() && duplicated.empty() && foreign.empty(); }
  /// Several lines: the missing, duplicated and foreign points, with their coordinates.
  std::string Report(const SweepGrid& grid) const;
};

/// Audit sweep lines against `grid`: a line is foreign when it is not a sweep line of this
/// version, its grid_hash is not the grid's (another grid or config), its point is not in the
/// grid (index out of range, coordinates that differ, another shard), or its options_hash is not
/// the one most lines share (made with other command-line options).
SweepAudit AuditSweep(const SweepGrid& grid, const std::vector<JsonlLine>& lines, const Shard& shard = {});

/// Progress of a sweep on stderr: "sweep: 9/24 points, 0.84 points/s, ETA 18 s" — updated in
/// place on a terminal, plain lines (at most one every few seconds, and the last) otherwise.
class SweepProgress {
 public:
  /// total points of the run (resumed ones included), already_done of them finished earlier
  /// (--resume), already_certified of those certified: the counts printed are of all points.
  SweepProgress(long total, long already_done, long already_certified, bool quiet);
  /// A point finished (call under the writer's lock).
  void Point(bool certified);
  void Finish();
  /// Certified points, resumed ones included (what the last progress line says).
  long certified() const { return certified_; }
  long run() const { return run_; }
  double elapsed_s() const;

 private:
  void Print(bool last);
  long total_, done_, run_ = 0, certified_ = 0;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace tausynth::contract
