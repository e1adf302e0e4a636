#pragma once
// Private: what a reader does with the standard library's failures. Memory exhaustion, a length beyond
// what a container can hold and a stream failure while a file is parsed are consequences of the input, so
// they become laserseq::Error naming the file; anything else is a bug and is left to escape.

#include <ios>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "laserseq/core/error.hpp"

namespace laserseq::detail {

/// Runs `read()` and returns its result, turning std::bad_alloc, std::length_error and
/// std::ios_base::failure into laserseq::Error "<source>: …".
template <class Read>
decltype(auto) guard_input(std::string_view source, Read&& read) {
  try {
    return std::forward<Read>(read)();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error(std::string(source) + ": not enough memory to read it (is it far larger than it should be?)");
  } catch (const std::length_error& e) {
    throw Error(std::string(source) + ": too large to read (" + e.what() + ")");
  } catch (const std::ios_base::failure& e) {
    throw Error(std::string(source) + ": read error (" + e.what() + ")");
  }
}

}  // namespace laserseq::detail
