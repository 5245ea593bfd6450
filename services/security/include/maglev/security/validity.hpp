#pragma once
// Validity periods of certificates and permissions, and their text form: ISO 8601 in UTC.

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace maglev::security {

using TimePoint = std::chrono::sys_seconds;

struct Validity {
  TimePoint not_before;
  TimePoint not_after;
  bool contains(TimePoint t) const { return not_before <= t && t <= not_after; }
};

// How a command asks for a validity: explicit ends, or `days` from the start (default now).
struct ValidityRequest {
  std::optional<TimePoint> not_before;
  std::optional<TimePoint> not_after;
  int days = 365;
};

TimePoint now_utc();

// The period a request means at `now`. Throws std::invalid_argument when it is empty or
// reversed, or days < 1 without an explicit end.
Validity resolve_validity(const ValidityRequest& request, TimePoint now);

// "YYYY-MM-DD" (midnight) or "YYYY-MM-DDTHH:MM:SS", optionally with a trailing "Z"; always
// UTC. nullopt for anything else (or an impossible date).
std::optional<TimePoint> parse_utc(std::string_view text);

// "2026-01-31T12:00:00Z".
std::string format_utc(TimePoint t);

// "2026-01-31T12:00:00", the form of a permissions document's <not_before>/<not_after>
// (Fast DDS 2.9.1 reads it with "%Y-%m-%dT%T" as local time: the machines run in UTC).
std::string format_permissions_time(TimePoint t);

}  // namespace maglev::security
