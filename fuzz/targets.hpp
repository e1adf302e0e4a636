#pragma once
// The bodies of the fuzz harnesses, shared by the libFuzzer programs (fuzz/fuzz_*.cpp) and the regression
// test that replays the inputs they found (tests/fuzz/test_fuzz_regressions.cpp). Each feeds bytes to one
// reader: a laserseq::Error is the expected answer to bad input; any other exception, a crash, a sanitizer
// report, a hang or a large allocation is a finding.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/collision/mesh.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/input_file.hpp"
#include "laserseq/gtsp/tsplib.hpp"
#include "laserseq/io/cell_file.hpp"
#include "laserseq/io/cell_system.hpp"
#include "laserseq/io/contours_file.hpp"
#include "laserseq/io/plan_file.hpp"

namespace laserseq::fuzz {

/// The harnesses, by name (the name of the fuzzer program is "fuzz_" + name).
enum class Target { kContours, kCell, kPlan, kTsplib, kStl };

/// The readers' limits under fuzzing: a dense GTSPLIB matrix of at most 64 MiB, so that an input may not
/// ask for more memory than the fuzzer allows (the defaults allow 4 GiB).
inline ReadLimits fuzz_limits() {
  ReadLimits l;
  l.dense_matrix = 64 * ReadLimits::kMiB;
  return l;
}

/// Reads `bytes` with the target's reader(s). Returns true when they were accepted, false for a
/// laserseq::Error; anything else escapes.
inline bool run(Target target, std::string_view bytes) {
  try {
    switch (target) {
      case Target::kContours: {
        io::Warnings warnings;
        const auto contours = io::parse_contours(bytes, "fuzz.json", &warnings);
        // What was read can be written and read back.
        (void)io::parse_contours(io::format_contours(contours), "fuzz-out.json");
        return true;
      }
      case Target::kCell: {
        io::Warnings warnings;
        const io::CellDescription cell = io::parse_cell(bytes, "fuzz.json", &warnings);
        (void)io::parse_cell(io::format_cell(cell), "fuzz-out.json");
        (void)io::make_system(cell);  // the models build from every cell the reader accepts
        return true;
      }
      case Target::kPlan: {
        io::Warnings warnings;
        (void)io::parse_plan(bytes, "fuzz.json", &warnings);
        return true;
      }
      case Target::kTsplib: {
        // The same bytes as an instance and as a tour.
        bool accepted = false;
        try {
          std::istringstream in{std::string(bytes)};
          (void)gtsp::read_gtsplib(in, "fuzz.gtsp", fuzz_limits());
          accepted = true;
        } catch (const Error&) {
        }
        try {
          std::istringstream in{std::string(bytes)};
          (void)gtsp::read_tour(in, "fuzz.tour", fuzz_limits());
          accepted = true;
        } catch (const Error&) {
        }
        return accepted;
      }
      case Target::kStl: {
        std::vector<std::string> warnings;
        (void)collision::parse_stl(bytes, "fuzz.stl", 1e-3, &warnings);
        return true;
      }
    }
  } catch (const Error&) {
    return false;
  }
  return false;
}

}  // namespace laserseq::fuzz
