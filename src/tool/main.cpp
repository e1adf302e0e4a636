// laserseq: the command-line tool; run `laserseq --help` for its subcommands.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <laserseq/core/error.hpp>
#include <vector>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"laserseq: processing-order planning for remote laser cutting and welding cells"};
  app.require_subcommand(1);
  const std::vector<laserseq::tool::Command> commands{laserseq::tool::add_gtsp_command(app),
                                                      laserseq::tool::add_draw_command(app),
                                                      laserseq::tool::add_workpiece_command(app),
                                                      laserseq::tool::add_check_command(app),
                                                      laserseq::tool::add_plan_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const laserseq::Error& e) {
    std::fprintf(stderr, "laserseq: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "laserseq: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
