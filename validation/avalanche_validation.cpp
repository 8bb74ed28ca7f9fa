// Validation (label validation, minutes): the demo avalanche (cases/avalanche_demo.toml) run to
// rest gives an angle of repose in the range reported for monodisperse frictional spheres.
#include <gtest/gtest.h>

#include "analysis/repose.hpp"
#include "cases/granular.hpp"
#include "config/config.hpp"
#include "driver/memory_budget.hpp"
#include "driver/schedule.hpp"

using namespace sandflow;

TEST(AvalancheValidation, DemoHeapReposeAngle) {
  auto cfg = Config::from_file(std::string(SANDFLOW_SOURCE_DIR) + "/cases/avalanche_demo.toml");
  cfg.section("case").string("type", "granular");
  auto sim = cases::make_granular(cfg);
  // The driver's sections ([run], [output], [memory]) are read as `sandflow run` reads them, so
  // that finish() still rejects a misspelt key of the case.
  (void)Schedule::from_config(cfg);
  (void)MemoryBudget::from_config(cfg);
  cfg.finish();
  sim->prepare();
  // The stages as the driver runs them (settling behind the gate, then the release), each to its
  // own criterion. The heap is at rest well before 1 s (the demo stops at |u| < 1e-4 m/s, at
  // t = 0.36 s on 2026-12-24).
  const int stages = static_cast<int>(sim->stages().size());
  for (int k = 0; k < stages; ++k) {
    sim->begin_stage(k);
    const bool last = k + 1 == stages;
    while (sim->time() < 1.0 && !(last ? sim->finished() : sim->stage_done(k))) sim->advance();
  }
  ASSERT_TRUE(sim->finished());
  auto& g = dynamic_cast<cases::GranularSimulation&>(*sim);
  const auto r = analysis::repose_angle(g.system().particles(), analysis::ReposeParams{});
  std::printf("demo avalanche: repose angle %.2f deg at t = %.3f s\n", r.steepest_deg,
              sim->time());
  // Dry monodisperse spheres with mu = 0.4: 20.0 deg (Goniva et al. 2012), 22.6 deg (Zhao et
  // al. 2013), 19.8 deg in the paper (wet). The band 16-26 deg allows for the small heap (its
  // flank is only 35 d_p long) and the spread between studies.
  EXPECT_GT(r.steepest_deg, 16.0);
  EXPECT_LT(r.steepest_deg, 26.0);
  // One flank only: the heap leans on the left wall.
  EXPECT_LT(r.rising_deg, 5.0);
}
