// Whole-file reading and atomic writing.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace tdoa::io {

// The file's bytes. Throws InputError (file-level) if it cannot be opened or read, is a
// folder, or is larger than `max_bytes`.
std::string read_text_file(const std::string& path, std::size_t max_bytes = std::size_t{1} << 30);

// Writes `content` to a temporary file beside `path`, flushes it to disk and renames it over
// `path`, so that readers see the old file or the new one, never a part. On failure the
// temporary file is removed and OutputError says why.
void write_file_atomically(const std::string& path, const std::string& content);

// The same for several files at once: all are written to temporary files first and renamed only
// when every one is complete, so a failure leaves every destination as it was.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace tdoa::io
