#include "case_factory.hpp"

#include <fmt/format.h>

#include "command.hpp"
#include "cases/granular.hpp"
#include "cases/channel.hpp"
#include "cases/coupled.hpp"

namespace sandflow::app {

std::unique_ptr<Simulation> make_simulation(Config& cfg) {
  auto c = cfg.section("case");
  const std::string type = c.choice("type", "granular", {"granular", "channel", "coupled"});
  if (type == "channel") return cases::make_channel(cfg);
  if (type == "granular") return cases::make_granular(cfg);
  return cases::make_coupled(cfg);
}

}  // namespace sandflow::app
