#include "openssl.hpp"

#include <openssl/err.h>

#include <climits>
#include <new>

namespace msk::security::detail {

std::string openssl_error() {
  std::string message;
  const char* data = nullptr;
  int flags = 0;
  while (const unsigned long code = ERR_get_error_all(nullptr, nullptr, nullptr, &data, &flags)) {
    if (!message.empty()) message += "; ";
    if (const char* reason = ERR_reason_error_string(code)) {
      message += reason;
    } else {
      char buffer[256];
      ERR_error_string_n(code, buffer, sizeof buffer);
      message += buffer;
    }
    if ((flags & ERR_TXT_STRING) != 0 && data != nullptr && *data != '\0') message += std::string(" (") + data + ")";
  }
  return message.empty() ? "unknown OpenSSL error" : message;
}

void clear_openssl_errors() noexcept { ERR_clear_error(); }

BioPtr memory_bio(std::string_view data) {
  if (data.size() > static_cast<std::size_t>(INT_MAX)) throw std::bad_alloc();
  BioPtr bio(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
  if (!bio) throw std::bad_alloc();
  return bio;
}

BioPtr memory_bio() {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (!bio) throw std::bad_alloc();
  return bio;
}

std::string bio_contents(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

}  // namespace msk::security::detail
