// Where the tests find ../shared (the CONCERTO_SHARED_DIR cache variable), and a skip
// with a message naming it where it is absent.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace concerto::test {

inline std::filesystem::path shared_dir() { return std::filesystem::path(CONCERTO_SHARED_DIR); }

// The path of a file under the shared folder, or an empty path when it is absent.
inline std::filesystem::path shared_file(const std::string& relative) {
  const std::filesystem::path p = shared_dir() / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

}  // namespace concerto::test

// Skips the current test when a shared file is missing, naming the cache variable.
#define CONCERTO_REQUIRE_SHARED_FILE(var, relative)                                                       \
  const std::filesystem::path var = ::concerto::test::shared_file(relative);                              \
  if (var.empty()) {                                                                                      \
    GTEST_SKIP() << "needs " << (relative) << " under CONCERTO_SHARED_DIR=" << CONCERTO_SHARED_DIR         \
                 << " (set -DCONCERTO_SHARED_DIR=... to the shared folder)";                              \
  }
