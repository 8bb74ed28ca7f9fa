#include "case_factory.hpp"

#include "cases/granular.hpp"
#include "cases/channel.hpp"
#include "cases/coupled.hpp"

namespace sandflow::app {

std::unique_ptr<Simulation> make_simulation(Config& cfg) {
  auto c = cfg.section("case");
  const std::string type = c.choice("type", "granular", {"granular", "channel", "coupled"});
  if (type == "channel") return cases::make_channel(cfg);
  if (type == "coupled") return cases::make_coupled(cfg);
  return cases::make_granular(cfg);
}

}  // namespace sandflow::app
