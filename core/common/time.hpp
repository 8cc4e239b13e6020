#pragma once
// Time in Plumbline: one type, integer nanoseconds of sensor time (never double seconds in an interface).
// Conversions to seconds exist for the arithmetic inside a model, at its edge only.

#include <cmath>
#include <cstdint>

namespace plumbline {

/// A time stamp or duration [ns] of sensor time.
using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;
constexpr TimeNs kNsPerMillisecond = 1'000'000;

/// Seconds of a duration or stamp, for use inside numerical code.
constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }

/// The nearest nanosecond of a duration in seconds.
inline TimeNs from_seconds(double seconds) { return static_cast<TimeNs>(std::llround(seconds * 1e9)); }

}  // namespace plumbline
