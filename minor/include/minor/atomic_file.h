// A file written beside its final path and renamed over it once complete, so
// that no reader, and no crash in the middle of a write, ever sees half a file.
#pragma once

#include <fstream>
#include <string>

namespace minor {

class AtomicFile {
 public:
  /// Opens a temporary file in the folder of `path` (which must exist).
  explicit AtomicFile(const std::string& path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// False when the temporary file could not be created (see error()).
  bool ok() const { return out_.is_open() && error_.empty(); }
  std::ofstream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& error() const { return error_; }

  /// Flushes the data to disk and renames the file over `path`. Returns false
  /// with a message naming the file when any write, the sync or the rename
  /// failed (a full disk among them); `path` is then left as it was.
  bool commit(std::string* error);

 private:
  std::string path_, temp_;
  std::ofstream out_;
  std::string error_;
  bool committed_ = false;
};

/// Writes `text` to `path` atomically. Returns false with a message on failure.
bool writeFileAtomically(const std::string& path, const std::string& text, std::string* error);

}  // namespace minor
