// `tabv world FILE [--seed S] --json`: the obstacles a world file instantiates (its boxes and
// cylinders, and its forest drawn with the seed), as the simulator and the benchmarks build them,
// in the JSON that `tabv bench planning --dump` writes for each trial.
#include "world.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "tabv/bench/planning.hpp"
#include "tabv/runtime/error.hpp"
#include "tabv/sim/world_file.hpp"

namespace tabv::cli {

void register_world_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("world", "Print a world file's instantiated obstacles");
  auto file = std::make_shared<std::string>();
  auto seed = std::make_shared<std::optional<std::uint64_t>>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("file", *file, "world file (config/worlds/*.yaml)")->required();
  cmd->add_option("--seed", *seed, "seed of the forest (default: the file's)");
  cmd->add_flag("--json", *json, "print JSON (the only format for now)");
  cmd->callback([=] {
    *exit_code = 0;
    if (!*json) throw Error("world: give --json (the only output format)");
    const sim::WorldFile parsed = sim::parse_world_file(*file);
    const sim::World world = sim::build_world(parsed, *seed);
    const std::uint64_t used = seed->has_value() ? **seed : (parsed.forest ? parsed.forest->seed : 0);
    std::printf("%s\n", bench::world_to_json(world, used).dump(2).c_str());
  });
}

}  // namespace tabv::cli
