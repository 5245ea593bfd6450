#include "maglev/security/validity.hpp"

#include <fmt/format.h>

#include <charconv>
#include <stdexcept>

namespace maglev::security {
namespace {

// The digits text[pos, pos + length), or nullopt.
std::optional<int> digits(std::string_view text, std::size_t pos, std::size_t length) {
  int value = 0;
  const char* begin = text.data() + pos;
  const char* end = begin + length;
  for (const char* c = begin; c != end; ++c)
    if (*c < '0' || *c > '9') return std::nullopt;
  const auto [ptr, error] = std::from_chars(begin, end, value);
  if (error != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::string format(TimePoint t, const char* suffix) {
  using namespace std::chrono;
  const auto day = floor<days>(t);
  const year_month_day date(day);
  const hh_mm_ss time(t - day);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}{}", static_cast<int>(date.year()),
                     static_cast<unsigned>(date.month()), static_cast<unsigned>(date.day()),
                     time.hours().count(), time.minutes().count(), time.seconds().count(), suffix);
}

}  // namespace

TimePoint now_utc() {
  return std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
}

Validity resolve_validity(const ValidityRequest& request, TimePoint now) {
  const TimePoint start = request.not_before.value_or(now);
  if (!request.not_after && request.days < 1)
    throw std::invalid_argument("a validity of " + std::to_string(request.days) +
                                " days: expected at least 1");
  const TimePoint end = request.not_after.value_or(start + std::chrono::days(request.days));
  if (end <= start)
    throw std::invalid_argument("the validity ends (" + format_utc(end) + ") before it begins (" +
                                format_utc(start) + (request.not_before ? ")" : ", now)"));
  return {start, end};
}

std::optional<TimePoint> parse_utc(std::string_view text) {
  using namespace std::chrono;
  if (!text.empty() && text.back() == 'Z') text.remove_suffix(1);
  if (text.size() != 10 && text.size() != 19) return std::nullopt;
  if (text[4] != '-' || text[7] != '-') return std::nullopt;
  const auto y = digits(text, 0, 4);
  const auto mo = digits(text, 5, 2);
  const auto d = digits(text, 8, 2);
  if (!y || !mo || !d) return std::nullopt;
  const year_month_day date{year(*y), month(static_cast<unsigned>(*mo)),
                            day(static_cast<unsigned>(*d))};
  if (!date.ok()) return std::nullopt;
  int h = 0, mi = 0, s = 0;
  if (text.size() == 19) {
    if (text[10] != 'T' || text[13] != ':' || text[16] != ':') return std::nullopt;
    const auto hh = digits(text, 11, 2);
    const auto mm = digits(text, 14, 2);
    const auto ss = digits(text, 17, 2);
    if (!hh || !mm || !ss || *hh > 23 || *mm > 59 || *ss > 59) return std::nullopt;
    h = *hh;
    mi = *mm;
    s = *ss;
  }
  return TimePoint(sys_days(date)) + hours(h) + minutes(mi) + seconds(s);
}

std::string format_utc(TimePoint t) {
  return format(t, "Z");
}

std::string format_permissions_time(TimePoint t) {
  return format(t, "");
}

}  // namespace maglev::security
