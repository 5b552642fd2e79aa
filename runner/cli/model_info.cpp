#include <fmt/format.h>

#include <iostream>

#include "core/model/osim_reader.h"
#include "runner/cli/commands.h"
#include "runner/cli/exit_codes.h"

namespace stancesweep::cli {

void add_model_info_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("model-info", "What was imported: bodies, joints, coordinates, muscles, mass, skipped parts");
  auto model_file = std::make_shared<std::string>();
  cmd->add_option("MODEL", *model_file, "OpenSim 4 model file (.osim)")->required();
  cmd->callback([&action, model_file] {
    action = [model_file] {
      model::Model m = model::read_osim_file(*model_file);
      std::cout << fmt::format("{}: {} bodies, {} coordinates, {} muscles, mass {:.6f} kg\n", m.name, m.bodies.size() - 1,
                               m.coordinates.size(), m.muscles.size(), m.total_mass());
      return kExitSuccess;
    };
  });
}

}  // namespace stancesweep::cli
