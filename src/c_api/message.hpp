// adrcsm C API: the caller's message buffer, internal to src/c_api. Formats in place, never
// allocates, and keeps the buffer terminated whatever its length.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstring>

#include "adrcsm/describe.hpp"

namespace adrcsm::c_api {

/// The caller's message buffer; every write keeps it terminated.
class Message {
 public:
  Message(char* buf, std::size_t len) : buf_(buf), len_(len) {
    if (buf_ && len_ > 0) buf_[0] = '\0';
  }
  [[gnu::format(printf, 2, 3)]] void set(const char* format, ...) {
    if (!buf_ || len_ == 0) return;
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf_, len_, format, args);
    va_end(args);
  }
  /// Appends the names of P's fields, comma-separated ("none" when it has none).
  template <class P>
  void append_fields() {
    bool first = true;
    for_each_field<P>([&](const auto& f) {
      append(first ? "%s" : ", %s", f.name);
      first = false;
    });
    if (first) append("none");
  }
  /// Appends to the message (cut at the buffer's end).
  [[gnu::format(printf, 2, 3)]] void append(const char* format, ...) {
    if (!buf_ || len_ == 0) return;
    const std::size_t used = std::strlen(buf_);
    if (used + 1 >= len_) return;
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf_ + used, len_ - used, format, args);
    va_end(args);
  }

 private:
  char* buf_;
  std::size_t len_;
};

}  // namespace adrcsm::c_api
