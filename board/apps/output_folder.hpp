// The demo's output folder: one run at a time writes it (an exclusive flock on a lock file
// in it, held for the run), and each file is written beside its final name and renamed onto
// it only once whole, so a reader finds the previous complete file or the new one. Not RT.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace concerto::board {

enum class OutputStatus : std::uint8_t {
  kOk,
  kNoFolder,      // the folder does not exist and could not be created
  kNoLock,        // its lock file could not be opened or locked
  kInUse,         // another process holds the folder's lock
  kNotOpened,     // a file's partial could not be created
  kWriteFailed,   // a write or the flush failed (EFBIG past RLIMIT_FSIZE, ENOSPC, EIO)
  kSyncFailed,    // fsync failed: the data may not be on the device
  kCloseFailed,   // close failed (NFS and some file systems report write errors only here)
  kMissing,       // a file another program was to write is absent or empty
  kRenameFailed,  // the whole file could not replace the final name
};

[[nodiscard]] const char* to_string(OutputStatus status) noexcept;

// What failed, where and why: "<what> <path>: <strerror(error_number)>" ("" for kOk).
[[nodiscard]] std::string describe(OutputStatus status, const std::filesystem::path& path, int error_number);

// The folder of one run. The lock is advisory (flock(2) on `kLockName` inside the folder):
// it keeps out a second concerto-demo, not other programs, and the kernel releases it when
// the process ends, however it ends, so a crashed run never leaves the folder locked. The
// lock file stays in the folder (removing it would let a third run lock a new file while a
// second still holds the old one).
class OutputFolder {
 public:
  static constexpr const char* kLockName = "concerto-demo.lock";

  OutputFolder() = default;
  ~OutputFolder();  // releases the lock
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Creates `folder` (and its parents) if needed and takes its lock without waiting:
  // kInUse when another process holds it.
  [[nodiscard]] OutputStatus acquire(const std::filesystem::path& folder);

  [[nodiscard]] const std::filesystem::path& folder() const noexcept { return folder_; }
  [[nodiscard]] std::filesystem::path lock_path() const { return folder_ / kLockName; }
  [[nodiscard]] int error_number() const noexcept { return error_number_; }  // of the last failure

 private:
  std::filesystem::path folder_;
  int fd_ = -1;
  int error_number_ = 0;
};

// A file written as `<final>.partial` and renamed onto `<final>` by commit() only once every
// write, the flush, fsync and the close succeeded. Until then, and for ever when anything
// failed, `<final>` stays what it was; a failed or abandoned partial is removed.
class StagedFile {
 public:
  explicit StagedFile(std::filesystem::path final_path);
  ~StagedFile();  // abandons a file not committed
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  // Creates (or truncates) the partial.
  [[nodiscard]] OutputStatus open();
  // Appends `text`. False once any write has failed: the first failure is kept (status(),
  // error_number()) and later writes are dropped. Not thread-safe: one writer at a time.
  bool write(std::string_view text) noexcept;
  // Flush, fsync, close, rename. kOk: `<final>` is the whole new file.
  [[nodiscard]] OutputStatus commit();
  // Closes and removes the partial; `<final>` untouched.
  void abandon() noexcept;

  [[nodiscard]] OutputStatus status() const noexcept { return status_; }
  [[nodiscard]] int error_number() const noexcept { return error_number_; }
  [[nodiscard]] bool committed() const noexcept { return committed_; }
  [[nodiscard]] const std::filesystem::path& final_path() const noexcept { return final_path_; }
  [[nodiscard]] const std::filesystem::path& partial_path() const noexcept { return partial_path_; }
  // The failure, as describe() gives it ("" while there is none).
  [[nodiscard]] std::string describe() const;

 private:
  OutputStatus fail(OutputStatus status, int error_number) noexcept;

  std::filesystem::path final_path_;
  std::filesystem::path partial_path_;
  std::FILE* file_ = nullptr;
  OutputStatus status_ = OutputStatus::kOk;
  int error_number_ = 0;
  bool committed_ = false;
};

// The partial name of `final_path`: "<final>.partial", in the same folder (so the rename
// is atomic: one file system).
[[nodiscard]] std::filesystem::path partial_path_of(const std::filesystem::path& final_path);

// Renames `partial`, a whole file another program wrote (gnuplot's figure), onto
// `final_path`: kMissing when it is absent or empty, kRenameFailed (error_number set) when
// the rename fails. The partial is removed on failure.
[[nodiscard]] OutputStatus publish(const std::filesystem::path& partial, const std::filesystem::path& final_path,
                                   int& error_number);

}  // namespace concerto::board
