#pragma once
// Wall-clock time for the records the host writes (the libraries below never read a clock).

#include <chrono>
#include <ctime>
#include <string>

namespace vigil::host {

inline std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace vigil::host
