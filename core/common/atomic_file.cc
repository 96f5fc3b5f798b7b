#include "core/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "core/common/error.h"

namespace hgpt {
namespace {

// The folder holding `path` ("." for a bare file name), for its fsync.
std::string FolderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

std::string AtomicTempPath(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
}

AtomicFileWriter::AtomicFileWriter(std::string path)
    : path_(std::move(path)), temp_path_(AtomicTempPath(path_)) {
  if (path_.empty()) throw InputError(path_, "cannot write a file with an empty name");
  // O_TRUNC, not O_EXCL: a temporary of this name is only ever ours, left by
  // an earlier process with the same pid that was killed mid-write.
  fd_ = ::open(temp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) {
    const int e = errno;
    throw InputError(path_, std::string("cannot create the temporary file ") + temp_path_ + ": " +
                                std::strerror(e));
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) Discard();
}

void AtomicFileWriter::Discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!committed_) ::unlink(temp_path_.c_str());
}

void AtomicFileWriter::Fail(const std::string& what, int error_number) {
  Discard();
  committed_ = true;  // nothing left to clean up
  throw InputError(path_, what + ": " + std::strerror(error_number) + " (the file was not changed)");
}

void AtomicFileWriter::Write(const void* data, size_t size) {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter::Write after Commit or failure");
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      Fail("cannot write " + temp_path_, e);
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
}

void AtomicFileWriter::Commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter::Commit twice or after failure");
  if (::fsync(fd_) != 0) {
    const int e = errno;
    Fail("cannot flush " + temp_path_ + " to the disk", e);
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    Fail("cannot close " + temp_path_, e);
  }
  if (::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    Fail("cannot rename " + temp_path_ + " to the file", e);
  }
  committed_ = true;
  // Make the rename durable. A folder that cannot be opened for reading is
  // not an error: the file is complete and in place either way.
  const int dir = ::open(FolderOf(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFileWriter out(path);
  out.Write(bytes);
  out.Commit();
}

}  // namespace hgpt
