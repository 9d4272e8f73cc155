// The output folder's lock and its files written beside and renamed (not RT).
#include "apps/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace concerto::board {

const char* to_string(OutputStatus status) noexcept {
  switch (status) {
    case OutputStatus::kOk: return "ok";
    case OutputStatus::kNoFolder: return "the folder could not be created";
    case OutputStatus::kNoLock: return "the folder's lock could not be taken";
    case OutputStatus::kInUse: return "the folder is in use by another process";
    case OutputStatus::kNotOpened: return "the file could not be created";
    case OutputStatus::kWriteFailed: return "a write failed";
    case OutputStatus::kSyncFailed: return "syncing to the device failed";
    case OutputStatus::kCloseFailed: return "closing failed";
    case OutputStatus::kMissing: return "the file was not written";
    case OutputStatus::kRenameFailed: return "the file could not be renamed into place";
  }
  return "unknown";
}

std::string describe(OutputStatus status, const std::filesystem::path& path, int error_number) {
  const char* what = "";
  switch (status) {
    case OutputStatus::kOk: return "";
    case OutputStatus::kNoFolder: what = "creating the folder"; break;
    case OutputStatus::kNoLock: what = "locking"; break;
    case OutputStatus::kInUse: what = "locking (held by another process)"; break;
    case OutputStatus::kNotOpened: what = "creating"; break;
    case OutputStatus::kWriteFailed: what = "writing"; break;
    case OutputStatus::kSyncFailed: what = "syncing"; break;
    case OutputStatus::kCloseFailed: what = "closing"; break;
    case OutputStatus::kMissing: what = "nothing written to"; break;
    case OutputStatus::kRenameFailed: what = "renaming"; break;
  }
  std::string text = what;
  text += ' ';
  text += path.string();
  if (error_number != 0) {
    text += ": ";
    text += std::strerror(error_number);
  }
  return text;
}

OutputFolder::~OutputFolder() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

OutputStatus OutputFolder::acquire(const std::filesystem::path& folder) {
  folder_ = folder;
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) {
    error_number_ = ec.value();
    return OutputStatus::kNoFolder;
  }
  // Close-on-exec: gnuplot, started from this process, must not inherit the lock.
  const int fd = ::open(lock_path().c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    error_number_ = errno;
    return OutputStatus::kNoLock;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    error_number_ = errno;
    ::close(fd);
    return error_number_ == EWOULDBLOCK ? OutputStatus::kInUse : OutputStatus::kNoLock;
  }
  fd_ = fd;
  return OutputStatus::kOk;
}

std::filesystem::path partial_path_of(const std::filesystem::path& final_path) {
  std::filesystem::path partial = final_path;
  partial += ".partial";
  return partial;
}

StagedFile::StagedFile(std::filesystem::path final_path)
    : final_path_(std::move(final_path)), partial_path_(partial_path_of(final_path_)) {}

StagedFile::~StagedFile() {
  if (!committed_) abandon();
}

OutputStatus StagedFile::fail(OutputStatus status, int error_number) noexcept {
  if (status_ == OutputStatus::kOk) {  // the first failure is the one that tells
    status_ = status;
    error_number_ = error_number;
  }
  return status_;
}

OutputStatus StagedFile::open() {
  file_ = std::fopen(partial_path_.c_str(), "we");  // e: O_CLOEXEC
  if (file_ == nullptr) return fail(OutputStatus::kNotOpened, errno);
  return OutputStatus::kOk;
}

bool StagedFile::write(std::string_view text) noexcept {
  if (status_ != OutputStatus::kOk || file_ == nullptr) return false;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    fail(OutputStatus::kWriteFailed, errno);
    return false;
  }
  return true;
}

OutputStatus StagedFile::commit() {
  if (status_ == OutputStatus::kOk && file_ == nullptr) fail(OutputStatus::kNotOpened, 0);
  if (status_ == OutputStatus::kOk && std::fflush(file_) != 0) fail(OutputStatus::kWriteFailed, errno);
  if (status_ == OutputStatus::kOk && ::fsync(::fileno(file_)) != 0) fail(OutputStatus::kSyncFailed, errno);
  if (file_ != nullptr) {
    const int closed = std::fclose(file_);
    const int close_error = errno;
    file_ = nullptr;
    if (closed != 0) fail(OutputStatus::kCloseFailed, close_error);
  }
  if (status_ == OutputStatus::kOk && std::rename(partial_path_.c_str(), final_path_.c_str()) != 0)
    fail(OutputStatus::kRenameFailed, errno);
  if (status_ != OutputStatus::kOk) {
    abandon();
    return status_;
  }
  committed_ = true;
  return status_;
}

void StagedFile::abandon() noexcept {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
  }
  std::error_code ec;
  std::filesystem::remove(partial_path_, ec);
}

std::string StagedFile::describe() const {
  const std::filesystem::path& where = status_ == OutputStatus::kRenameFailed ? final_path_ : partial_path_;
  std::string text = board::describe(status_, where, error_number_);
  if (status_ == OutputStatus::kRenameFailed) {
    text += " (from ";
    text += partial_path_.string();
    text += ')';
  }
  return text;
}

OutputStatus publish(const std::filesystem::path& partial, const std::filesystem::path& final_path, int& error_number) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(partial, ec);
  if (ec || size == 0) {
    error_number = ec ? ec.value() : 0;
    std::filesystem::remove(partial, ec);
    return OutputStatus::kMissing;
  }
  if (std::rename(partial.c_str(), final_path.c_str()) != 0) {
    error_number = errno;
    std::filesystem::remove(partial, ec);
    return OutputStatus::kRenameFailed;
  }
  error_number = 0;
  return OutputStatus::kOk;
}

}  // namespace concerto::board
