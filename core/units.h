#pragma once
// Unit conversions the tools and the plant share.

namespace heli {

/// Metres per second in a knot (a nautical mile, 1852 m, an hour).
inline constexpr double kMpsPerKt = 1852.0 / 3600.0;

}  // namespace heli
