#include "openssl.hpp"

#include <openssl/err.h>

#include <limits>
#include <stdexcept>

namespace maglev::security::ossl {

std::string take_errors() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    if (!text.empty()) text += "; ";
    text += buffer;
  }
  return text.empty() ? "no OpenSSL error" : text;
}

Bio memory_reader(const std::string& text) {
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::length_error("document too large for OpenSSL");
  Bio bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!bio) throw std::runtime_error("OpenSSL: cannot allocate a memory BIO: " + take_errors());
  return bio;
}

Bio memory_writer() {
  Bio bio(BIO_new(BIO_s_mem()));
  if (!bio) throw std::runtime_error("OpenSSL: cannot allocate a memory BIO: " + take_errors());
  return bio;
}

std::string contents(BIO* memory) {
  BUF_MEM* buffer = nullptr;
  BIO_get_mem_ptr(memory, &buffer);
  return buffer == nullptr ? std::string() : std::string(buffer->data, buffer->length);
}

}  // namespace maglev::security::ossl
