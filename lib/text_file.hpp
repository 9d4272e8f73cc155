// Opening a text file for the readers in lib/: one check of existence, directory and
// readability, so every file format reports the same three failures. Not RT.
#pragma once

#include <filesystem>
#include <fstream>
#include <system_error>

namespace concerto::io {

enum class OpenFailure { kNone, kNotFound, kDirectory, kUnreadable };

// Opens `path` into `in`; the reason it could not, or kNone.
inline OpenFailure open_text_file(const std::filesystem::path& path, std::ifstream& in) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) return OpenFailure::kNotFound;
  if (std::filesystem::is_directory(st)) return OpenFailure::kDirectory;
  in.open(path);
  return in ? OpenFailure::kNone : OpenFailure::kUnreadable;
}

inline const char* to_string(OpenFailure f) {
  switch (f) {
    case OpenFailure::kNone: return "opened";
    case OpenFailure::kNotFound: return "no such file";
    case OpenFailure::kDirectory: return "is a directory";
    case OpenFailure::kUnreadable: return "cannot open the file for reading";
  }
  return "unknown";
}

}  // namespace concerto::io
