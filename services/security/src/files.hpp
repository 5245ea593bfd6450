#pragma once
// Reading and writing the security files, with errors that name them.

#include <sys/types.h>

#include <filesystem>
#include <string>

namespace maglev::security {

// The whole file. Throws SecurityError(file, "missing") or (file, "cannot read: …").
std::string read_file(const std::filesystem::path& file);

// Replaces `file` with `content`, created with `mode` (0600 for keys): written to a temporary
// next to it and renamed, so a reader never sees half a file.
void write_file(const std::filesystem::path& file, const std::string& content, mode_t mode);

}  // namespace maglev::security
