#pragma once
// Broken invariants are programmer errors: throw with file and line, never exit.
#include <sstream>
#include <stdexcept>
#include <string>

namespace heli {

/// Thrown by HELI_CHECK: a programmer error, not bad input.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace heli

#define HELI_CHECK(cond, msg)                                                           \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::ostringstream heli_check_os_;                                                \
      heli_check_os_ << __FILE__ << ":" << __LINE__ << ": check failed: " #cond ": " << msg; \
      throw ::heli::InvariantError(heli_check_os_.str());                               \
    }                                                                                   \
  } while (false)
