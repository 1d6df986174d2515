// The output file of a running sweep (sweep_file.h).

#include "tausynth/contract/sweep_file.h"

#include <sys/stat.h>

#include "tausynth/contract/errors.h"

namespace tausynth::contract {
namespace {

bool FileHasBytes(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && st.st_size > 0;
}

}  // namespace

SweepFile OpenSweepFile(const std::string& out, bool resume, const SweepGrid& grid, const nlohmann::json& header,
                        const Shard& shard, const std::string& shard_text) {
  SweepFile sf;
  std::set<long>& finished = sf.finished;
  long& finished_certified = sf.finished_certified;
  JsonlFile& previous = sf.previous;
  std::unique_ptr<JsonlAppender>& file = sf.file;
  if (!out.empty() && FileHasBytes(out)) {
    if (!resume)
      throw UsageError("-o " + out + ": the file exists; give --resume to continue that sweep, or remove the file");
    file = std::make_unique<JsonlAppender>(out);  // locked before it is read: nobody appends in between
    previous = ReadJsonl(out);
    for (const JsonlLine& l : previous.lines) {
      const nlohmann::json& j = l.value;
      if (!j.contains("grid_hash") || !j.contains("point"))
        throw InputError(out, l.line, "grid_hash", "not a line of a tausynth.sweep/2 sweep: cannot resume it");
      if (j["grid_hash"] != grid.grid_hash())
        throw InputError(out, l.line, "grid_hash",
                         "the file belongs to another sweep (" + j["grid_hash"].dump() + ", this config's grid is " +
                             grid.grid_hash() + ": another grid, plant, method, mode or [gain]); cannot resume it");
      if (StringOr(j, "options_hash") != header["options_hash"].get<std::string>())
        throw InputError(out, l.line, "options_hash",
                         "the file was made with other options (" + (j.contains("options") ? j["options"].dump() : "?") +
                             ", now " + header["options"].dump() + "); resume with the same --solver, --seed, "
                             "--random-starts, --max-iter, --no-paper-seeds, --no-validate");
      const nlohmann::json& p = j["point"];
      const long index = p.is_object() && p.contains("index") && p["index"].is_number_integer() ? p["index"].get<long>() : -1;
      if (index < 0 || index >= grid.size() || p != grid.Point(index))
        throw InputError(out, l.line, "point", "point " + p.dump() + " is not in this grid");
      if (!shard.Contains(index))
        throw InputError(out, l.line, "point", "point " + std::to_string(index) + " is not in shard " + shard_text);
      if (!finished.insert(index).second)
        throw InputError(out, l.line, "point", "point " + std::to_string(index) + " is in the file twice");
      finished_certified += BoolOr(j, "certified");
    }
  }
  if (!out.empty()) {
    if (!file) file = std::make_unique<JsonlAppender>(out);
    file->Truncate(previous.complete_bytes);
    if (previous.missing_newline) file->Append("\n");
  }
  return sf;
}

}  // namespace tausynth::contract
