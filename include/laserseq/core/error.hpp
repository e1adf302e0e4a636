#pragma once
/// @file
/// The exception type of laserseq, thrown for invalid input only (see docs/design.md, Errors).

#include <stdexcept>
#include <string>

namespace laserseq {

/// Invalid input: a malformed file, a NaN pose, a limit with lower > upper. The message names what and
/// where (file, line, field, value) so that a user can act on it. Expected outcomes that are not errors
/// (an unreachable point, an infeasible instance) are returned as status instead.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace laserseq
