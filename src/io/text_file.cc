#include "io/text_file.h"

#include <tdoa/errors.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tdoa::io {

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  const InputLocation where{path};
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(where, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(where, "read failed");
  std::string content = std::move(buffer).str();
  if (content.size() > max_bytes) {
    throw InputError(where, "file is larger than " + std::to_string(max_bytes) + " bytes");
  }
  return content;
}

namespace {

// Writes `content` to a new temporary file beside `path`, flushed to disk; returns its name.
std::string write_temporary(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string temp = (folder / ("." + target.filename().string() + ".tmp.XXXXXX")).string();

  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw OutputError("cannot write " + path + ": " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw OutputError("cannot write " + path + ": " + what + ": " + std::strerror(error));
  };
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  // mkstemp creates mode 0600; our outputs are ordinary files, readable as any other.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) fail("chmod");
  if (::fsync(fd) != 0) fail("fsync");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    throw OutputError("cannot write " + path + ": close: " + std::strerror(error));
  }
  return temp;
}

}  // namespace

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temps;
  try {
    for (const auto& [path, content] : files) temps.push_back(write_temporary(path, content));
  } catch (...) {
    for (const auto& temp : temps) ::unlink(temp.c_str());
    throw;
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (std::rename(temps[k].c_str(), files[k].first.c_str()) != 0) {
      const int error = errno;
      for (std::size_t r = k; r < temps.size(); ++r) ::unlink(temps[r].c_str());
      throw OutputError("cannot write " + files[k].first + ": rename: " + std::strerror(error));
    }
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_files_atomically({{path, content}});
}

}  // namespace tdoa::io
