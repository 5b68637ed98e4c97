#include "minor/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace minor {

namespace {

std::string folderOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
}

std::string nameOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  // A hidden name in the same folder: rename() is atomic only within one file system.
  std::string pattern = folderOf(path) + "/." + nameOf(path) + ".tmp-XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const int fd = mkstemp(buf.data());
  if (fd < 0) {
    error_ = "cannot write " + path + ": " + std::strerror(errno);
    return;
  }
  fchmod(fd, 0644);  // mkstemp's 0600 would make the final file private
  ::close(fd);
  temp_ = buf.data();
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_)
    error_ = "cannot write " + path;
}

AtomicFile::~AtomicFile() {
  if (out_.is_open())
    out_.close();
  if (!committed_ && !temp_.empty())
    std::remove(temp_.c_str());
}

bool AtomicFile::commit(std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error)
      *error = what;
    return false;
  };
  if (!ok())
    return fail(error_);
  out_.flush();
  const bool written = out_.good();
  out_.close();
  if (!written || out_.fail())
    return fail("write error on " + path_ + " (disk full?)");
  // The data must be on disk before the name points at it.
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0)
      ::close(fd);
    return fail("cannot sync " + path_ + ": " + why);
  }
  ::close(fd);
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    return fail("cannot rename into " + path_ + ": " + std::strerror(errno));
  committed_ = true;
  return true;
}

bool writeFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  AtomicFile f(path);
  if (f.ok())
    f.stream() << text;
  return f.commit(error);
}

}  // namespace minor
