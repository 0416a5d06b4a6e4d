// --set KEY=VALUE overrides, and the round trip parse_scene(resolved_toml()) == scene.
#include "scene_test_util.hpp"

using namespace sph;
using sph::test::kContractScene;
using sph::test::replaced;

namespace {

Scene parse(const std::vector<std::string>& ov, const std::string& text = kContractScene) {
  return parse_scene(text, "ov.toml", ov);
}

const std::string kFoamScene =
    replaced(kContractScene, "name = \"bumper1\"\nmaterial = \"Al2024-T3\"\n",
             "name = \"bumper2\"\nmaterial = \"Al2024-T3\"\nfoam = { pore_diameter = \"0.6 mm\", "
             "relative_density = 0.43, seed = 1 }\n") +
    "\n[[body]]\nname = \"bumper1\"\nmaterial = \"Al6061-T6\"\n"
    "shape = { type = \"box\", min = [-0.02, -0.02, -0.01], max = [0.02, 0.02, -0.008] }\n";

} // namespace

TEST(SceneOverrides, BodyFoamSeed) {
  Scene s = parse({"body.bumper2.foam.seed=4"}, kFoamScene);
  EXPECT_EQ(s.body("bumper2").foam->seed, 4u);
  EXPECT_DOUBLE_EQ(*s.body("bumper2").foam->relative_density, 0.43);
}

TEST(SceneOverrides, SpacingWithUnitQuotedOrNot) {
  for (const std::string ov :
       {"discretization.spacing=0.4 mm", "discretization.spacing=\"0.4 mm\"",
        " discretization.spacing = 0.4 mm ", "discretization.spacing=4e-4"}) {
    Scene s = parse({ov});
    EXPECT_DOUBLE_EQ(s.discretization.spacing, 0.4e-3) << ov;
    EXPECT_DOUBLE_EQ(s.body("projectile").spacing, 0.4e-3) << ov;
    EXPECT_DOUBLE_EQ(s.body("projectile").smoothing_length, 1.2 * 0.4e-3) << ov;
  }
}

TEST(SceneOverrides, ArraysTablesAndLaterWins) {
  Scene s = parse({"body.projectile.velocity=[0,0,-5000]", "run.end_time=5 us",
                   "run.end_time=\"7 us\"", "physics.strength=false", "discretization.lattice=hcp",
                   "body.bumper1.foam={ pore_diameter = \"1 mm\", alpha = 1.2 }",
                   "body.projectile.material=Al7075-T6"});
  EXPECT_DOUBLE_EQ(s.body("projectile").velocity[2], -5000.0);
  EXPECT_DOUBLE_EQ(s.run.end_time, 7e-6);
  EXPECT_FALSE(s.physics.strength);
  EXPECT_EQ(s.body("bumper1").lattice, "hcp");
  ASSERT_TRUE(s.body("bumper1").foam);
  EXPECT_DOUBLE_EQ(*s.body("bumper1").foam->alpha, 1.2);
  EXPECT_EQ(s.body("projectile").material, "Al7075-T6");
  EXPECT_TRUE(s.materials.count("Al7075-T6"));
  EXPECT_FALSE(s.materials.count("Al2017-T4"));
}

TEST(SceneOverrides, CreatesMissingKeysAndSections) {
  Scene s = parse({"body.bumper1.foam.pore_diameter=0.5 mm", "body.bumper1.foam.alpha=1.0",
                   "materials.Al2024-T3.jc_A=400 MPa", "post.snapshot=snap_000003.h5",
                   "physics.xsph=0.3"});
  ASSERT_TRUE(s.body("bumper1").foam);
  EXPECT_DOUBLE_EQ(s.body("bumper1").foam->pore_diameter, 0.5e-3);
  EXPECT_DOUBLE_EQ(s.materials.at("Al2024-T3").jc_A, 400e6);
  EXPECT_EQ(s.materials.at("Al2024-T3").sources.at("jc_A"), "scene ov.toml");
  EXPECT_EQ(s.post.snapshot, "snap_000003.h5");
  EXPECT_DOUBLE_EQ(*s.physics.xsph, 0.3);
}

TEST(SceneOverrides, MetricByIndex) {
  Scene s = parse({"post.metric.0.experiment=12 mm"});
  EXPECT_DOUBLE_EQ(*s.metrics[0].experiment, 12e-3);
  EXPECT_SCENE_ERROR(kContractScene, {"post.metric", "index 3 is out of range"},
                     {"post.metric.3.experiment=1"});
  EXPECT_SCENE_ERROR(kContractScene, {"'post.metric' is an array"}, {"post.metric.kind=balance"});
}

TEST(SceneOverrides, Errors) {
  EXPECT_SCENE_ERROR(kContractScene, {"test.toml: --set 'discretization.spacing'", "KEY=VALUE"},
                     {"discretization.spacing"});
  EXPECT_SCENE_ERROR(kContractScene,
                     {"--set 'body.bumper9.foam.seed=4'", "no body named 'bumper9'",
                      "bodies: projectile, bumper1"},
                     {"body.bumper9.foam.seed=4"});
  EXPECT_SCENE_ERROR(kContractScene, {"malformed key"}, {"run..end_time=1"});
  EXPECT_SCENE_ERROR(kContractScene, {"malformed key"}, {"=1"});
  EXPECT_SCENE_ERROR(kContractScene, {"name a key of body 'projectile'"}, {"body.projectile=1"});
  EXPECT_SCENE_ERROR(kContractScene, {"'run.end_time' is a string, not a table"},
                     {"run.end_time.value=1"});
  // A typo in an override is an unknown key, traced to the --set.
  EXPECT_SCENE_ERROR(kContractScene, {"unknown key 'run.end_tme'", "(from --set run.end_tme=5 us)"},
                     {"run.end_tme=5 us"});
  // A bad value names the key and the override.
  EXPECT_SCENE_ERROR(kContractScene,
                     {"key 'discretization.spacing'", "unknown unit 'mmm'", "(from --set "},
                     {"discretization.spacing=0.4 mmm"});
  EXPECT_SCENE_ERROR(kContractScene, {"key 'body.projectile.velocity'", "2 elements"},
                     {"body.projectile.velocity=[0, 1]"});
}

TEST(SceneRoundTrip, ContractScene) {
  Scene a = parse_scene(kContractScene, "a.toml");
  std::string text = a.resolved_toml();
  Scene b = parse_scene(text, "resolved.toml");
  test::expect_same_scene(a, b);
  // Written again it is the same text (but for the header naming the file).
  std::string again = b.resolved_toml();
  EXPECT_EQ(text.substr(text.find('\n')), again.substr(again.find('\n')));
  EXPECT_NE(text.find("[materials.\"Al2024-T3\"]"), std::string::npos);
  for (const auto& f : material_fields())
    EXPECT_NE(text.find("\n" + std::string(f.key) + " = "), std::string::npos) << f.key;
}

TEST(SceneRoundTrip, EverythingSet) {
  std::string t = kFoamScene + R"(
[[body]]
name = "rod"
material = "custom"
shape = { type = "cylinder", center = [0.001, 0.002, 0.003], axis = [1, 1, 1], radius = "0.7 mm", length = "3.3 mm" }
velocity = ["0.1 km/s", "-0.3 km/s", "-6.7 km/s"]
spacing = "0.07 mm"
lattice = "hcp"
smoothing_ratio = 1.31
temperature = "310 K"
cuts = ["bumper1", "bumper2"]
retire_time = "3.3 us"

[materials.custom]
base = "Al2024-T3"
description = "custom alloy"
rho0 = "2.71 g/cm3"
c0 = "5.33 km/s"
p_min = "-1.1 GPa"

[materials.Al6061-T6]
jc_A = "0.3 GPa"

[materials.spare]
base = "OFHC-Cu"
Y0 = "0.1 GPa"

[post]
snapshot = "snap_000123.h5"
)";
  t = replaced(t, "artificial_viscosity = { alpha = 1.0, beta = 2.0 }",
               "artificial_viscosity = { alpha = 1.5, beta = 2.5, eta = 0.05 }\n"
               "artificial_stress = { epsilon = 0.25, n = 4.5 }\nxsph = 0.1\nvariable_h = true\n"
               "h_min_factor = 0.3\nh_max_factor = 3.3\nvelocity_gradient_correction = true\n"
               "strength_model = \"elastic-perfectly-plastic\"\n"
               "interaction = [ { bodies = [\"rod\", \"bumper1\"], mode = \"pressure\" } ]");
  t = replaced(t, "end_time = \"20 us\"",
               "end_time = \"21.7 us\"\ncfl = 0.27\nmax_steps = 123456\ndt_floor = 3e-15\n"
               "dt_initial = \"0.3 ns\"\nsnapshot_interval = \"0.7 us\"\ncheckpoint_interval = "
               "\"1.1 us\"\ncheckpoint_wall = 123\nperiodic = [\"x\", \"y\"]\nperiodic_min = "
               "[-0.021, -0.021, 0]\nperiodic_max = [0.021, 0.021, 0]\ndomain_margin = \"13 mm\"\n"
               "quiet_skipping = false\nstore_pair_terms = false");
  t = replaced(t, "smoothing_ratio = 1.2", "smoothing_length = \"0.27 mm\"");
  t += R"(
[[post.metric]]
kind = "perforation"
body = "bumper1"
experiment = true
normal = [0.3, 0.1, -1]
impact_point = ["0.1 mm", 0, "-8 mm"]
[[post.metric]]
kind = "balance"
)";
  // Elastic-perfectly-plastic needs Y0.
  t = replaced(t, "p_min = \"-1.1 GPa\"", "p_min = \"-1.1 GPa\"\nY0 = \"0.35 GPa\"");
  for (const char* m : {"Al2017-T4", "Al2024-T3", "Al6061-T6"})
    t += std::string("\n[materials.") + m + "]\nY0 = \"0.3 GPa\"\n";
  // TOML forbids defining [materials.Al6061-T6] twice: merge the jc_A into the second.
  t = replaced(t, "[materials.Al6061-T6]\njc_A = \"0.3 GPa\"\n", "");
  t = replaced(t, "[materials.Al6061-T6]\nY0 = \"0.3 GPa\"\n",
               "[materials.Al6061-T6]\nY0 = \"0.3 GPa\"\njc_A = \"0.3 GPa\"\n");

  Scene a =
      parse_scene(t, "a.toml",
                  {"body.bumper2.foam.seed=9", "body.bumper2.foam.jitter=0.1",
                   "body.bumper2.foam.size_distribution=normal",
                   "body.bumper2.foam.size_spread=0.05", "body.bumper2.foam.row_offset=staggered"});
  ASSERT_EQ(a.bodies.size(), 4u);
  ASSERT_EQ(a.materials.size(), 4u);
  EXPECT_EQ(a.materials.at("Al6061-T6").strength_model, "elastic-perfectly-plastic");
  std::string text = a.resolved_toml();
  Scene b = parse_scene(text, "resolved.toml");
  test::expect_same_scene(a, b);
  std::string again = b.resolved_toml();
  EXPECT_EQ(text.substr(text.find('\n')), again.substr(again.find('\n')));
}

TEST(SceneRoundTrip, ViscosityOffAndNoOptionals) {
  std::string t = replaced(kContractScene, "artificial_viscosity = { alpha = 1.0, beta = 2.0 }",
                           "artificial_viscosity = false");
  Scene a = parse_scene(t, "a.toml");
  EXPECT_FALSE(a.physics.viscosity_on);
  Scene b = parse_scene(a.resolved_toml(), "r.toml");
  test::expect_same_scene(a, b);
}
