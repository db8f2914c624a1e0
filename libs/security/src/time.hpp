#pragma once
/// \file Time conversions for certificates and permissions grants. Private to msk_security.
#include <chrono>
#include <optional>
#include <string>

struct asn1_string_st;

namespace msk::security::detail {

/// \p time (an ASN1_TIME: UTCTime or GeneralizedTime) as a time point; nullopt if malformed.
std::optional<std::chrono::system_clock::time_point> from_asn1(const asn1_string_st* time);

/// Sets \p time (an ASN1_TIME) to \p t, truncated to whole seconds; false when OpenSSL fails.
bool set_asn1(asn1_string_st* time, std::chrono::system_clock::time_point t);

/// \p t as "2026-01-02 10:00:00 UTC".
std::string format_utc(std::chrono::system_clock::time_point t);

/// An ISO 8601 / xs:dateTime in UTC, "2026-12-24T00:00:00", optionally with fractional seconds
/// (dropped) and a trailing 'Z'; nullopt when \p text is not of that form.
std::optional<std::chrono::system_clock::time_point> parse_iso8601_utc(const std::string& text);

}  // namespace msk::security::detail
