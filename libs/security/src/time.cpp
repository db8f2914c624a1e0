#include "time.hpp"

#include <openssl/asn1.h>

#include <cctype>
#include <ctime>

namespace msk::security::detail {

namespace {

using Clock = std::chrono::system_clock;

/// Digits text[at, at + n) as a number; -1 when any is not a digit.
int digits(const std::string& text, std::size_t at, std::size_t n) {
  if (at + n > text.size()) return -1;
  int value = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return -1;
    value = value * 10 + (text[i] - '0');
  }
  return value;
}

bool separators_ok(const std::string& text) {
  return text.size() >= 19 && text[4] == '-' && text[7] == '-' && (text[10] == 'T' || text[10] == 't') &&
         text[13] == ':' && text[16] == ':';
}

/// The part after the seconds: empty, 'Z', or '.' digits with an optional 'Z'.
bool suffix_ok(const std::string& text) {
  std::size_t i = 19;
  if (i < text.size() && text[i] == '.') {
    const std::size_t first = ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    if (i == first) return false;
  }
  if (i < text.size() && (text[i] == 'Z' || text[i] == 'z')) ++i;
  return i == text.size();
}

}  // namespace

std::optional<Clock::time_point> from_asn1(const asn1_string_st* time) {
  std::tm tm{};
  if (time == nullptr || ASN1_TIME_to_tm(time, &tm) != 1) return std::nullopt;
  return Clock::from_time_t(timegm(&tm));
}

bool set_asn1(asn1_string_st* time, Clock::time_point t) {
  return ASN1_TIME_set(time, Clock::to_time_t(std::chrono::floor<std::chrono::seconds>(t))) != nullptr;
}

std::string format_utc(Clock::time_point t) {
  const std::time_t seconds = Clock::to_time_t(std::chrono::floor<std::chrono::seconds>(t));
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[64];
  const std::size_t n = std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return std::string(buffer, n);
}

std::optional<Clock::time_point> parse_iso8601_utc(const std::string& text) {
  if (!separators_ok(text) || !suffix_ok(text)) return std::nullopt;
  std::tm tm{};
  tm.tm_year = digits(text, 0, 4) - 1900;
  tm.tm_mon = digits(text, 5, 2) - 1;
  tm.tm_mday = digits(text, 8, 2);
  tm.tm_hour = digits(text, 11, 2);
  tm.tm_min = digits(text, 14, 2);
  tm.tm_sec = digits(text, 17, 2);
  if (tm.tm_year < -1900 || tm.tm_mon < 0 || tm.tm_mon > 11 || tm.tm_mday < 1 || tm.tm_mday > 31 ||
      tm.tm_hour < 0 || tm.tm_hour > 23 || tm.tm_min < 0 || tm.tm_min > 59 || tm.tm_sec < 0 || tm.tm_sec > 60)
    return std::nullopt;
  return Clock::from_time_t(timegm(&tm));
}

}  // namespace msk::security::detail
