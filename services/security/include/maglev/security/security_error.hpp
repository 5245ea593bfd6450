#pragma once
// The one error of the security files: which file (or directory) and what is wrong with it.
// Every check fails closed with one of these; nothing falls back to an unsecured participant.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace maglev::security {

class SecurityError : public std::runtime_error {
 public:
  // what() is "FILE: PROBLEM".
  SecurityError(std::filesystem::path file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem), file_(std::move(file)) {}
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

}  // namespace maglev::security
