// Replays every file of tests/fuzz/regressions/<harness>/ through that harness (fuzz/targets.hpp): it must
// end in acceptance or a laserseq::Error, never another exception, a crash or (in the sanitizer build) a
// sanitizer report. A file whose name starts with "reject_" must be refused with a laserseq::Error, one
// starting with "accept_" accepted.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "targets.hpp"

namespace {

namespace fs = std::filesystem;
using laserseq::fuzz::Target;

std::size_t replay(const std::string& folder, Target target) {
  const fs::path dir = fs::path(LASERSEQ_SOURCE_DIR) / "tests" / "fuzz" / "regressions" / folder;
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const std::string name = entry.path().filename().string();
    bool accepted = false;
    EXPECT_NO_THROW(accepted = laserseq::fuzz::run(target, bytes)) << entry.path();
    if (name.rfind("reject_", 0) == 0) {
      EXPECT_FALSE(accepted) << entry.path();
    } else if (name.rfind("accept_", 0) == 0) {
      EXPECT_TRUE(accepted) << entry.path();
    }
    ++n;
  }
  return n;
}

TEST(FuzzRegressions, Contours) { EXPECT_GT(replay("contours", Target::kContours), 0u); }
TEST(FuzzRegressions, Cell) { EXPECT_GT(replay("cell", Target::kCell), 0u); }
TEST(FuzzRegressions, Plan) { EXPECT_GT(replay("plan", Target::kPlan), 0u); }
TEST(FuzzRegressions, Tsplib) { EXPECT_GT(replay("tsplib", Target::kTsplib), 0u); }
TEST(FuzzRegressions, Stl) { EXPECT_GT(replay("stl", Target::kStl), 0u); }

}  // namespace
