#pragma once
// Writing a file so that a crash, a kill or a full disk never leaves a
// half-written file under its final name (docs/formats.md: Writing files):
// the bytes go to "<path>.tmp.<pid>" in the same folder, are flushed to the
// disk (fsync), and the temporary is then renamed over `path`, which POSIX
// makes atomic. Until the rename `path` keeps its old content (or stays
// absent); on any failure the temporary is removed. Only a process killed
// between open and rename (SIGKILL, power loss) can leave the temporary
// behind, never a damaged `path`.

#include <cstddef>
#include <string>
#include <string_view>

namespace hgpt {

// One atomic write in progress: open, Write() any number of times, Commit().
// Destroying it uncommitted (an exception in the writer) removes the
// temporary and leaves `path` untouched. Every failure is an InputError
// naming `path` and the reason (errno's text).
class AtomicFileWriter {
 public:
  // Creates "<path>.tmp.<pid>" (mode 0666 less the umask, as std::ofstream
  // would). The folder must exist.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  // Appends bytes to the temporary (retrying short writes and EINTR).
  void Write(const void* data, size_t size);
  void Write(std::string_view bytes) { Write(bytes.data(), bytes.size()); }
  // fsync, close, rename over the final path, then fsync the folder so the
  // rename itself is on the disk. After it the writer holds nothing.
  void Commit();

  // "<path>.tmp.<pid>".
  const std::string& temp_path() const { return temp_path_; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(const std::string& what, int error_number);
  void Discard() noexcept;

  std::string path_;
  std::string temp_path_;
  int fd_ = -1;
  bool committed_ = false;
};

// The name of the temporary a writer for `path` uses in this process.
std::string AtomicTempPath(const std::string& path);

// Writes `bytes` to `path` atomically (AtomicFileWriter); InputError naming
// `path` on failure, with `path` as it was before.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace hgpt
