// The DEM config sections: values read, and errors naming the key.
#include <gtest/gtest.h>

#include "dem_fixtures.hpp"

using namespace sandflow;
using namespace sandflow::dem;
using namespace sandflow::dem::testing;

namespace {

std::string error_of(const std::string& toml) {
  try {
    Config c = Config::from_string(toml);
    System s;
    s.set_from_config(c);
    c.finish();
    s.particles().add(1, Kind::mobile, 0, r_p, s.materials()[0].density, {5 * d_p, r_p, 5 * d_p});
    s.init();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string domain = "[domain]\nlo = [0, 0, 0]\nhi = [0.005, 0.005, 0.005]\n";

}  // namespace

TEST(DemConfig, ReadsSections) {
  Config c = Config::from_string(
      "[dem]\ndt = 5e-7\nskin = 0.3\nsort_interval = 10\ngravity = [0, -1, 0]\n"
      "[material]\ndensity = 2650\nk_n = 300\nrestitution = 0.5\nfriction = 0.5\n" + domain +
      "periodic_z = false\nwall_top = true\n");
  System s;
  s.set_from_config(c);
  EXPECT_NO_THROW(c.finish());
  EXPECT_EQ(s.dt(), 5e-7);
  EXPECT_EQ(s.gravity().y, -1);
  EXPECT_EQ(s.materials()[0].k_t, 2.0 / 7.0 * 300);  // default 2/7 k_n
  EXPECT_EQ(s.materials()[0].tangential_damping, 0.5);
  EXPECT_TRUE(s.domain().periodic_x);
  EXPECT_FALSE(s.domain().periodic_z);
  EXPECT_EQ(walls_of(s.domain()).size(), 4u);  // bottom, top, z lo and hi
}

TEST(DemConfig, TimeStepGuard) {
  // The paper's grains: t_c/50 = 1.38e-6 s.
  EXPECT_EQ(error_of("[dem]\ndt = 1e-6\n" + domain), "");
  const std::string e = error_of("[dem]\ndt = 2e-6\n" + domain);
  EXPECT_NE(e.find("[dem] dt = 2e-06"), std::string::npos) << e;
  EXPECT_NE(e.find("t_c"), std::string::npos) << e;
  EXPECT_NE(e.find("1.38"), std::string::npos) << e;  // the limit
  EXPECT_EQ(error_of("[dem]\ndt = 2e-6\nallow_large_dt = true\n" + domain), "");
}

TEST(DemConfig, RejectsBadMaterials) {
  EXPECT_NE(error_of("[material]\nk_n = -1\n" + domain).find("[material] k_n"), std::string::npos);
  EXPECT_NE(error_of("[material]\nrestitution = 0\n" + domain).find("[material] restitution"),
            std::string::npos);
  EXPECT_NE(error_of("[material]\nrestitution = 1.5\n" + domain).find("[material] restitution"),
            std::string::npos);
  EXPECT_NE(error_of("[material]\nfriction = -0.1\n" + domain).find("[material] friction"),
            std::string::npos);
  EXPECT_NE(error_of("[domain]\nlo = [0, 0, 0]\nhi = [0.005, 0, 0.005]\n").find("[domain] hi"),
            std::string::npos);
  EXPECT_NE(error_of("[dem]\nskin = 0\n" + domain).find("[dem] skin"), std::string::npos);
}

TEST(DemConfig, ContactModel) {
  auto model = [](const std::string& toml) {
    Config c = Config::from_string(toml + domain);
    System s;
    s.set_from_config(c);
    c.finish();
    return s.params().contact_model;
  };
  EXPECT_EQ(model(""), ContactModel::clamped);
  EXPECT_EQ(model("[dem]\ncontact_model = \"lammps_hooke_history\"\n"),
            ContactModel::lammps_hooke_history);
  // The error names the key, the value and what is allowed.
  const std::string e = error_of("[dem]\ncontact_model = \"lammps\"\n" + domain);
  EXPECT_NE(e.find("[dem] contact_model = \"lammps\""), std::string::npos) << e;
  EXPECT_NE(e.find("\"clamped\", \"lammps_hooke_history\""), std::string::npos) << e;
}

TEST(DemConfig, HertzMindlinKeys) {
  const std::string hertz = "[dem]\ncontact_model = \"hertz_mindlin\"\n";
  Config c = Config::from_string(hertz + "impact_speed = 0.5\n[material]\nyoungs_modulus = 5e6\n"
                                 "poisson_ratio = 0.3\n" + domain);
  System s;
  s.set_from_config(c);
  EXPECT_NO_THROW(c.finish());
  EXPECT_EQ(s.params().contact_model, ContactModel::hertz_mindlin);
  EXPECT_EQ(s.params().impact_speed, 0.5);
  EXPECT_EQ(s.materials()[0].youngs_modulus, 5e6);
  EXPECT_EQ(s.materials()[0].poisson_ratio, 0.3);
  // 4/3 Y* with Y* = Y / (2 (1 - nu^2)) for identical grains; 8 G*, G* = Y / (4 (2 - nu)(1 + nu)).
  EXPECT_NEAR(s.materials().pair(0, 0).k_hz, 4.0 / 3.0 * 5e6 / (2 * 0.91), 1e-6);
  EXPECT_NEAR(s.materials().pair(0, 0).kt_hz, 8 * 5e6 / (4 * 1.7 * 1.3), 1e-6);
  // Each error names the key; each model refuses the other's stiffness keys.
  const auto has = [](const std::string& e, const std::string& what) {
    return e.find(what) != std::string::npos;
  };
  EXPECT_TRUE(has(error_of(hertz + domain), "[material] youngs_modulus")) << error_of(hertz + domain);
  EXPECT_TRUE(has(error_of(hertz + "[material]\nyoungs_modulus = 5e6\nk_n = 200\n" + domain),
                  "[material] k_n"));
  EXPECT_TRUE(has(error_of(hertz + "[material]\nyoungs_modulus = 5e6\npoisson_ratio = 0.5\n" + domain),
                  "[material] poisson_ratio"));
  EXPECT_TRUE(has(error_of("[material]\nyoungs_modulus = 5e6\n" + domain), "[material] youngs_modulus"));
  EXPECT_TRUE(has(error_of("[dem]\nimpact_speed = 1\n" + domain), "[dem] impact_speed"));
  // The time-step guard at the impact speed: t_c(1 m/s) = 6.7e-5 s for these grains, so 1.2e-6 s
  // passes (t_c / 50 = 1.34e-6 s) and fails at 100 m/s, where t_c is 100^(1/5) = 2.5x shorter.
  const std::string grains = "[material]\nyoungs_modulus = 5e6\npoisson_ratio = 0.3\n";
  EXPECT_EQ(error_of(hertz + "dt = 1.2e-6\n" + grains + domain), "");
  const std::string e = error_of(hertz + "dt = 1.2e-6\nimpact_speed = 100\n" + grains + domain);
  EXPECT_TRUE(has(e, "impact_speed = 100")) << e;
}
