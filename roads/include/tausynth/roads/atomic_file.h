#pragma once
/// \file atomic_file.h
/// Writing a result file so that a killed run never leaves it half-written (DESIGN.md: single
/// results are written atomically, temp file + rename).

#include <string>

namespace tausynth::roads {

/// Writes `content` to `path` atomically: a temp file in the same folder (path + ".tmp.<pid>"),
/// flushed and fsync'ed, then renamed onto path (readers see the old file or the new one, never a
/// part). Throws std::runtime_error naming path (and the system's reason) on failure, after
/// removing the temp file.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace tausynth::roads
