// Writes the plan checker's fixture (check_fixture.hpp) as files for the `laserseq check` CLI tests:
//   DIR/cell.json, DIR/contours.json       the cell and its contours
//   DIR/plan.json                          valid; refers to both files by path and digest
//   DIR/plan_embedded.json                 valid; the cell embedded, no contour file recorded
//   DIR/plan_stale_digest.json             valid, but it records another digest of cell.json
//   DIR/plan_off_contour.json              sample 20 of task 1 ("rect") 2 mm off the contour
//   DIR/plan_missing_contour.json          the last task dropped: "line" is neither processed nor skipped
//   DIR/plan_empty.json                    every contour skipped: a plan that processes nothing

#include <cstdio>
#include <exception>
#include <filesystem>
#include <laserseq/io.hpp>

#include "tool/check_fixture.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  try {
    namespace io = laserseq::io;
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    const laserseq::test::CheckFixture f = laserseq::test::make_check_fixture();
    io::write_cell(dir / "cell.json", f.cell);
    io::write_contours(dir / "contours.json", f.contours);

    io::PlanDescription embedded = f.plan;
    io::write_plan(dir / "plan_embedded.json", embedded);

    io::PlanDescription p = f.plan;
    p.cell.cell.reset();
    p.cell.path = "cell.json";
    p.cell.digest = io::file_digest(dir / "cell.json");
    p.contours_path = "contours.json";
    p.contours_digest = io::file_digest(dir / "contours.json");
    io::write_plan(dir / "plan.json", p);

    io::PlanDescription stale = p;  // valid, but the cell file is not the one it was planned with
    stale.cell.digest = "fnv1a64:0000000000000000";
    io::write_plan(dir / "plan_stale_digest.json", stale);

    io::PlanDescription off = p;
    off.sequence[1].trajectory[20].q[6] += 0.002;
    io::write_plan(dir / "plan_off_contour.json", off);

    io::PlanDescription missing = p;
    missing.sequence.pop_back();
    missing.intertask.pop_back();
    missing.metrics = {};
    io::write_plan(dir / "plan_missing_contour.json", missing);

    io::PlanDescription empty = p;
    for (const auto& t : empty.sequence) empty.skipped.push_back({t.contour, "unreachable (test)"});
    empty.sequence.clear();
    empty.intertask.clear();
    empty.metrics = {};
    io::write_plan(dir / "plan_empty.json", empty);
    std::printf("wrote the check fixture to %s\n", dir.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "check_fixture_writer: %s\n", e.what());
    return 1;
  }
}
