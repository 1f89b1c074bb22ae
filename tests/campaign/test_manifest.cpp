// Manifests (campaign/manifest.hpp, generate.hpp), the command line a run determines
// (command_line.hpp) and results lines (results.hpp): what goes in comes back exactly, and
// what is wrong is refused with its file, line and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "hexplorer/campaign/command_line.hpp"
#include "hexplorer/campaign/generate.hpp"
#include "hexplorer/campaign/manifest.hpp"
#include "hexplorer/campaign/results.hpp"
#include "hexplorer/campaign/summary.hpp"
#include "hexplorer/sim/command_schedule.hpp"

namespace {

using namespace hexplorer::campaign;
namespace campaign = hexplorer::campaign;  // (testing::Test has a Run too)

const std::string kGood =
    R"({"id":"a","backend":"kinematic","duration":30,"start":"bring-up","commands":{"vx":0.01,"vz":0,"wy":0,"heave":0},"world":{},"faults":[],"seed":1})";

std::string sub(std::string s, const std::string& from, const std::string& to) {
  const std::size_t k = s.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  return k == std::string::npos ? s : s.replace(k, from.size(), to);
}
std::string with(const std::string& from, const std::string& to) { return sub(kGood, from, to); }

std::string parse_error(const std::string& text) {
  std::vector<campaign::Run> runs;
  std::string why;
  EXPECT_FALSE(parse_manifest(text, "runs.jsonl", runs, &why)) << text;
  return why;
}

TEST(CampaignManifest, GeneratedManifestsParseBackToTheSameRuns) {
  RandomOptions ro;
  ro.runs = 200;
  ro.seed = 7;
  ro.fault_share = 0.3;
  ro.run.backend = "bullet";
  ro.world = world_field_names();
  std::vector<campaign::Run> random;
  std::string why;
  ASSERT_TRUE(generate_random(ro, random, &why)) << why;
  GridOptions go;
  go.speeds = {0.0, 0.005, 0.02};
  go.yaw_rates = {0.0, -0.05};
  go.frictions = {0.3, 1.2};
  go.mass_scales = {0.8};
  std::vector<campaign::Run> grid;
  ASSERT_TRUE(generate_grid(go, grid, &why)) << why;
  for (const std::vector<campaign::Run>* runs : {&random, &grid}) {
    const std::string text = manifest_text(*runs);
    std::vector<campaign::Run> back;
    ASSERT_TRUE(parse_manifest(text, "runs.jsonl", back, &why)) << why;
    ASSERT_EQ(back.size(), runs->size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      EXPECT_EQ(back[k], (*runs)[k]) << run_to_json((*runs)[k]);
      EXPECT_EQ(back[k].line, static_cast<int>(k) + 1);
    }
    EXPECT_EQ(manifest_text(back), text);
  }
  // The draws used every kind of command and world field at least once.
  int schedules = 0, stops = 0, turning = 0, faulted = 0, noisy = 0;
  for (const campaign::Run& r : random) {
    schedules += r.schedule;
    for (const CommandRow& c : r.commands) {
      stops += r.schedule && c.vx == 0.0 && c.vz == 0.0 && c.wy == 0.0;
      turning += c.wy != 0.0;
    }
    faulted += !r.faults.empty();
    noisy += r.world.sensor_noise && r.world.sensor_noise->jitter > 0.0 && r.world.sensor_noise->bounce_ms > 0.0;
    EXPECT_TRUE(r.world.friction && r.world.mass_scale && r.world.payload && r.world.drive_spread && r.world.gravity);
  }
  EXPECT_GT(schedules, 50);
  EXPECT_GT(stops, 20);
  EXPECT_GT(turning, 20);
  EXPECT_GT(faulted, 20);
  EXPECT_GT(noisy, 50);
}

TEST(CampaignManifest, RandomWorldsAreDrawnInTheirRangesOnlyWhereTheBackendHonoursThem) {
  for (const char* backend : {"bullet", "plant", "kinematic"}) {
    RandomOptions ro;
    ro.runs = 300;
    ro.seed = 11;
    ro.run.backend = backend;
    std::vector<campaign::Run> runs;
    std::string why;
    ASSERT_TRUE(generate_random(ro, runs, &why)) << why;  // every run passed validate_run
    const hexplorer::sim::WorldSupport s = hexplorer::sim::world_support(backend);
    double kg_max = 0.0, r_max = 0.0, mu_lo = 9.0, mu_hi = 0.0, g_lo = 99.0, g_hi = 0.0;
    double jitter_max = 0.0;
    int noisy = 0;
    for (const campaign::Run& r : runs) {
      const World& w = r.world;
      EXPECT_EQ(bool(w.friction), s.ground);
      EXPECT_EQ(bool(w.mass_scale), s.ground);
      EXPECT_EQ(bool(w.payload), s.ground);
      EXPECT_EQ(bool(w.gravity), s.ground);
      EXPECT_EQ(bool(w.drive_spread), s.drives);
      EXPECT_TRUE(s.drives || !w.sensor_noise);
      noisy += bool(w.sensor_noise);
      if (w.payload) {
        kg_max = std::max(kg_max, w.payload->kg);
        r_max = std::max(r_max, std::hypot(w.payload->x, w.payload->z));
      }
      if (w.friction) mu_lo = std::min(mu_lo, *w.friction), mu_hi = std::max(mu_hi, *w.friction);
      if (w.gravity) g_lo = std::min(g_lo, *w.gravity), g_hi = std::max(g_hi, *w.gravity);
      if (w.sensor_noise) jitter_max = std::max(jitter_max, w.sensor_noise->jitter);
    }
    if (s.ground) {
      // 300 uniform draws reach within a few percent of each end.
      EXPECT_GT(kg_max, 0.95 * ranges::kPayloadKg.hi);
      EXPECT_GT(r_max, 0.9 * ranges::kPayloadOffset.hi);
      EXPECT_LE(r_max, ranges::kPayloadOffset.hi);
      EXPECT_LT(mu_lo, ranges::kFriction.lo + 0.05);
      EXPECT_GT(mu_hi, ranges::kFriction.hi - 0.05);
      EXPECT_LT(g_lo, ranges::kGravity.lo + 0.1);
      EXPECT_GT(g_hi, ranges::kGravity.hi - 0.1);
    }
    if (s.drives) {
      EXPECT_GT(noisy, 120);  // present in about half of 300
      EXPECT_LT(noisy, 180);
      EXPECT_GT(jitter_max, 0.97 * ranges::kJitter.hi);
      EXPECT_LE(jitter_max, ranges::kJitter.hi);
    }
  }
}

TEST(CampaignManifest, GridCoversEveryHeading) {
  for (const double step : {30.0, 45.0, 7.0, 360.0}) {
    GridOptions go;
    go.heading_step_deg = step;
    go.speeds = {0.01, 0.03};
    go.yaw_rates = {0.0, 0.1};
    go.run.backend = "kinematic";
    std::vector<campaign::Run> runs;
    std::string why;
    ASSERT_TRUE(generate_grid(go, runs, &why)) << why;
    const int headings = static_cast<int>(std::ceil(360.0 / step));
    ASSERT_EQ(runs.size(), static_cast<std::size_t>(headings * 2 * 2)) << step;
    std::set<std::tuple<long, long, long>> seen;  // (heading in 0.1°, speed in 10 µm/s, yaw rate in mrad/s)
    for (const campaign::Run& r : runs) {
      ASSERT_FALSE(r.schedule);
      const CommandRow& c = r.commands[0];
      seen.insert({std::lround(heading_deg(c) * 10.0) % 3600, std::lround(speed(c) * 1e5), std::lround(c.wy * 1e3)});
      EXPECT_EQ(r.seed, go.seed);
      EXPECT_TRUE(r.world.empty());
    }
    for (int h = 0; h < headings; ++h)
      for (const long s : {1000L, 3000L})
        for (const long w : {0L, 100L})
          EXPECT_TRUE(seen.count({std::lround(h * step * 10.0), s, w}))
              << "step " << step << ": heading " << h * step << " speed " << s << " yaw " << w;
  }
}

TEST(CampaignManifest, ScheduleGridChangesBetweenEveryOrderedPairOfHeadingsStopsAndStartsAgain) {
  GridOptions go;
  go.heading_step_deg = 45.0;
  go.speeds = {0.01, 0.05};
  go.yaw_rates = {0.0};
  go.run.duration = 40.0;
  std::vector<campaign::Run> runs;
  std::string why;
  ASSERT_TRUE(generate_schedule_grid(go, runs, &why)) << why;
  ASSERT_EQ(runs.size(), 2u * 8u * 7u);
  std::set<std::tuple<long, long, long>> seen;  // (speed in mm/s, first heading, second heading) in whole degrees
  for (const campaign::Run& r : runs) {
    ASSERT_TRUE(r.schedule);
    ASSERT_EQ(r.commands.size(), 4u) << run_to_json(r);
    const std::vector<double> t{r.commands[0].t, r.commands[1].t, r.commands[2].t, r.commands[3].t};
    EXPECT_EQ(t, (std::vector<double>{0.0, 10.0, 20.0, 30.0})) << run_to_json(r);
    const CommandRow& stop = r.commands[2];
    EXPECT_TRUE(stop.vx == 0.0 && stop.vz == 0.0 && stop.wy == 0.0) << run_to_json(r);
    EXPECT_EQ(r.commands[3].vx, r.commands[0].vx);
    EXPECT_EQ(r.commands[3].vz, r.commands[0].vz);
    EXPECT_NEAR(speed(r.commands[0]), speed(r.commands[1]), 1e-6);
    const long a = std::lround(heading_deg(r.commands[0])) % 360, b = std::lround(heading_deg(r.commands[1])) % 360;
    EXPECT_NE(a, b);
    seen.insert({std::lround(speed(r.commands[0]) * 1e3), a, b});
    std::string e;
    EXPECT_TRUE(validate_run(r, &e)) << e;
  }
  EXPECT_EQ(seen.size(), runs.size());  // every (speed, from, to) once
  // A stop has no heading to change; one heading has no pair.
  go.speeds = {0.0, 0.01};
  EXPECT_FALSE(generate_schedule_grid(go, runs, &why));
  EXPECT_EQ(why, "a schedule grid changes heading: its speeds must be > 0 m/s");
  go.speeds = {0.01};
  go.heading_step_deg = 360.0;
  EXPECT_FALSE(generate_schedule_grid(go, runs, &why));
}

TEST(CampaignManifest, RandomIsDeterministicForASeed) {
  RandomOptions ro;
  ro.runs = 50;
  ro.seed = 12345;
  std::vector<campaign::Run> a, b, c;
  std::string why;
  ASSERT_TRUE(generate_random(ro, a, &why)) << why;
  ASSERT_TRUE(generate_random(ro, b, &why)) << why;
  EXPECT_EQ(manifest_text(a), manifest_text(b));
  ro.seed = 12346;
  ASSERT_TRUE(generate_random(ro, c, &why)) << why;
  EXPECT_NE(manifest_text(a), manifest_text(c));
  // A seed's commands do not depend on which world fields are drawn.
  ro.seed = 12345;
  ro.world.clear();
  std::vector<campaign::Run> d;
  ASSERT_TRUE(generate_random(ro, d, &why)) << why;
  ASSERT_EQ(d.size(), a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(d[k].commands, a[k].commands);
    EXPECT_EQ(d[k].seed, a[k].seed);
    EXPECT_TRUE(d[k].world.empty());
  }
}

// The fault kinds only choose the kind: the same draws give every run the same commands,
// world, seed and its fault the same time and leg.
TEST(CampaignManifest, RandomFaultKindsChangeOnlyTheKind) {
  RandomOptions ro;
  ro.runs = 60;
  ro.seed = 77;
  ro.fault_share = 1.0;
  std::vector<campaign::Run> all, hip, two;
  std::string why;
  ASSERT_TRUE(generate_random(ro, all, &why)) << why;
  ro.fault_kinds = {"hip-encoder"};
  ASSERT_TRUE(generate_random(ro, hip, &why)) << why;
  ro.fault_kinds = {"silent", "estop"};
  ASSERT_TRUE(generate_random(ro, two, &why)) << why;
  ASSERT_EQ(hip.size(), all.size());
  ASSERT_EQ(two.size(), all.size());
  const auto split = [](const std::string& f) {  // "T:LEG:KIND" → ("T:LEG", "KIND")
    const std::size_t k = f.rfind(':');
    return std::make_pair(f.substr(0, k), f.substr(k + 1));
  };
  std::set<std::string> kinds_all, kinds_two;
  for (std::size_t k = 0; k < all.size(); ++k) {
    SCOPED_TRACE(all[k].id);
    ASSERT_EQ(all[k].faults.size(), 1u);
    ASSERT_EQ(hip[k].faults.size(), 1u);
    ASSERT_EQ(two[k].faults.size(), 1u);
    EXPECT_EQ(split(hip[k].faults[0]).first, split(all[k].faults[0]).first);
    EXPECT_EQ(split(two[k].faults[0]).first, split(all[k].faults[0]).first);
    EXPECT_EQ(split(hip[k].faults[0]).second, "hip-encoder");
    kinds_all.insert(split(all[k].faults[0]).second);
    kinds_two.insert(split(two[k].faults[0]).second);
    campaign::Run a = all[k], h = hip[k], t = two[k];  // all but the faults: the same runs
    a.faults.clear();
    h.faults.clear();
    t.faults.clear();
    EXPECT_EQ(run_to_json(h), run_to_json(a));
    EXPECT_EQ(run_to_json(t), run_to_json(a));
  }
  EXPECT_EQ(kinds_all.size(), fault_kind_names().size()) << "60 runs draw every kind";
  EXPECT_EQ(kinds_two, (std::set<std::string>{"estop", "silent"}));
  // Refused: none, one not a kind, one twice.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{}, std::vector<std::string>{"hip-encoder", "hip"},
        std::vector<std::string>{"estop", "estop"}}) {
    ro.fault_kinds = bad;
    std::vector<campaign::Run> out;
    EXPECT_FALSE(generate_random(ro, out, &why));
    EXPECT_NE(why.find("fault kind"), std::string::npos) << why;
  }
}

TEST(CampaignManifest, MalformedLinesAreRefusedWithFileLineAndField) {
  struct Case {
    std::string line, want;
  };
  const std::vector<Case> cases = {
      {with(R"("world":{})", R"("world":{"friction":1.5})"), "field 'world.friction': 1.5 is outside [0.3, 1.2]"},
      {with(R"("world":{})", R"("world":{"mass_scale":0.5})"), "field 'world.mass_scale': 0.5 is outside [0.8, 1.25]"},
      {with(R"("world":{})", R"("world":{"frction":1})"), "field 'world.frction': unknown field"},
      {with(R"("world":{})", R"("world":{"payload":[1,2]})"), "field 'world.payload': wants [kg, x, z]"},
      {with(R"("world":{})", R"("world":{"payload":[1,0.08,0.08]})"),
       "field 'world.payload': (x, z) = (0.08, 0.08) is 0.113"},
      {with(R"("world":{})", R"("world":{"payload":[5.5,0,0]})"), "field 'world.payload[0]': 5.5 is outside [0, 5] kg"},
      {with(R"("world":{})", R"("world":{"sensor_noise":true})"), "field 'world.sensor_noise': wants [jitter, bounce_ms]"},
      {with(R"("world":{})", R"("world":{"sensor_noise":["a",0]})"), "field 'world.sensor_noise[0]': wants a number"},
      {with(R"("world":{})", R"("world":{"sensor_noise":[1.5,0]})"), "field 'world.sensor_noise[0]': 1.5 is outside [0, 1] counts"},
      {with(R"("world":{})", R"("world":{"sensor_noise":[1,40]})"), "field 'world.sensor_noise[1]': 40 is outside [0, 30] ms"},
      {with(R"("world":{})", R"("world":{"gravity":1.6})"), "field 'world.gravity': 1.6 is outside [9, 10.6] m/s^2"},
      {with(R"("world":{})", R"("world":{"drive_spread":0.5})"),
       "field 'world.drive_spread': the kinematic backend cannot honour it (it needs backend plant or bullet)"},
      {sub(with(R"("backend":"kinematic")", R"("backend":"plant")"), R"("world":{})", R"("world":{"friction":0.5})"),
       "field 'world.friction': the plant backend cannot honour it (it needs backend bullet)"},
      {with(R"("duration":30)", R"("duration":0)"), "field 'duration': 0 is outside [0.1, 3600] s"},
      {with(R"("duration":30)", R"("duration":"30")"), "field 'duration': wants a number, got string"},
      {with(R"("backend":"kinematic")", R"("backend":"mujoco")"), "field 'backend': 'mujoco' is not kinematic, plant or bullet"},
      {with(R"("start":"bring-up")", R"("start":"sitting")"), "field 'start': 'sitting' is neither bring-up nor standing"},
      {with(R"("id":"a")", R"("id":"../x")"), "field 'id': '../x' is not a run id"},
      {with(R"("seed":1)", R"("seed":-1)"), "field 'seed': wants a whole number >= 0"},
      {with(R"("seed":1)", R"("seed":1.5)"), "field 'seed': wants a whole number >= 0"},
      {with(R"(,"seed":1)", ""), "field 'seed': missing"},
      {with(R"(,"heave":0})", "}"), "field 'commands.heave': missing"},
      {with(R"("vx":0.01)", R"("vx":0.5)"), "field 'commands.vx': 0.5 is outside [-0.1, 0.1] m/s"},
      {with(R"("commands":{"vx":0.01,"vz":0,"wy":0,"heave":0})", R"("commands":[{"t":0,"vx":0,"vz":0,"wy":0},{"t":0,"vx":0,"vz":0,"wy":0.1}])"),
       "field 'commands[1].t': 0 s does not increase"},
      {with(R"("commands":{"vx":0.01,"vz":0,"wy":0,"heave":0})", R"("commands":[{"t":31,"vx":0,"vz":0,"wy":0}])"),
       "field 'commands[0].t': 31 s is not before the end of the run"},
      {with(R"("commands":{"vx":0.01,"vz":0,"wy":0,"heave":0})", R"("commands":[{"t":0,"vx":0,"vz":0,"wy":2}])"),
       "field 'commands[0].wy': 2 is outside [-0.5, 0.5] rad/s"},
      {with(R"("commands":{"vx":0.01,"vz":0,"wy":0,"heave":0})", R"("commands":"forward")"), "field 'commands': wants a constant"},
      {sub(with(R"("backend":"kinematic")", R"("backend":"plant")"), R"("faults":[])", R"("faults":["1:7:estop"])"),
       "field 'faults[0]': --inject-fault '1:7:estop': the leg 7 is not in 1..6"},
      {with(R"("faults":[])", R"("faults":[], "extra":1)"), "field 'extra': unknown field"},
      {R"({"id":"a",)", "not JSON"},
      {"[1,2]", "a run is a JSON object"},
  };
  for (const Case& c : cases) {
    // The bad line is the third (a good line, a blank line, then it).
    const std::string other = with(R"("id":"a")", R"("id":"first")");
    const std::string why = parse_error(other + "\n\n" + c.line + "\n");
    EXPECT_EQ(why.rfind("runs.jsonl:3: ", 0), 0u) << why;
    EXPECT_NE(why.find(c.want), std::string::npos) << "got: " << why << "\nwant: " << c.want;
  }
  EXPECT_EQ(parse_error(kGood + "\n" + kGood + "\n"),
            "runs.jsonl:2: field 'id': 'a' is the id of line 1 too (ids are unique)");
  EXPECT_EQ(parse_error("\n\n"), "runs.jsonl: no runs (a manifest is one JSON object a line)");
}

TEST(CampaignManifest, TheExampleOfTheDocsIsTheMessage) {
  EXPECT_EQ(parse_error(std::string(11, '\n') + with(R"("world":{})", R"("world":{"friction":1.5})")),
            "runs.jsonl:12: field 'world.friction': 1.5 is outside [0.3, 1.2]");
}

TEST(CampaignCommandLine, ARunDeterminesItsArgumentsExactly) {
  std::vector<campaign::Run> runs;
  std::string why;
  const std::string line =
      R"({"id":"w","backend":"bullet","duration":12.5,"start":"standing","commands":{"vx":-0.0123,"vz":0.004,"wy":-0.05,"heave":0.01},)"
      R"("world":{"friction":0.45,"mass_scale":1.1,"payload":[1.5,-0.02,0.03],"drive_spread":0.1,"sensor_noise":[0.25,7.5],"gravity":9.81},)"
      R"("faults":["5.5:5:hip-encoder","8:2:silent"],"seed":42})";
  ASSERT_TRUE(parse_manifest(line, "m", runs, &why)) << why;
  const std::vector<std::string> want = {
      "--backend=bullet", "--duration=12.5", "--vx=-0.0123", "--vz=0.004", "--wy=-0.05", "--heave=0.01", "--seed=42",
      "--start=standing", "--friction=0.45", "--mass-scale=1.1", "--payload=1.5:-0.02:0.03", "--drive-spread=0.1",
      "--sensor-noise=0.25:7.5", "--gravity=9.81", "--inject-fault=5.5:5:hip-encoder", "--inject-fault=8:2:silent",
      "--report=report.json", "--telemetry=telemetry.csv"};
  EXPECT_EQ(sim_arguments(runs[0], true), want);
  EXPECT_EQ(commands_csv(runs[0]), "");
  // The defaults pass no flag: bring-up, an empty world.
  ASSERT_TRUE(parse_manifest(kGood, "m", runs, &why)) << why;
  EXPECT_EQ(sim_arguments(runs[0], false),
            (std::vector<std::string>{"--backend=kinematic", "--duration=30", "--vx=0.01", "--vz=0", "--wy=0", "--heave=0",
                                      "--seed=1", "--report=report.json"}));
  EXPECT_EQ(shell_line("/opt/hexplorer sim", {"--a=1", "it's"}), "'/opt/hexplorer sim' --a=1 'it'\\''s'");
}

TEST(CampaignCommandLine, AScheduleBecomesACommandsFileTheSimulationReadsExactly) {
  std::vector<campaign::Run> runs;
  std::string why;
  ASSERT_TRUE(parse_manifest(with(R"("commands":{"vx":0.01,"vz":0,"wy":0,"heave":0})",
                                  R"("commands":[{"t":0,"vx":0.01,"vz":0,"wy":0},{"t":7.3,"vx":-0.0071,"vz":0.0071,"wy":0.1,"heave":0.002},{"t":20.01,"vx":0,"vz":0,"wy":0}])"),
                             "m", runs, &why))
      << why;
  const campaign::Run& r = runs[0];
  const std::vector<std::string> args = sim_arguments(r, false);
  EXPECT_EQ(args[2], "--commands=commands.csv");
  hexplorer::sim::CommandSchedule s;
  ASSERT_TRUE(hexplorer::sim::CommandSchedule::parse_csv(commands_csv(r), "commands.csv", s, &why)) << why;
  ASSERT_EQ(s.samples().size(), r.commands.size());
  for (std::size_t k = 0; k < r.commands.size(); ++k) {
    EXPECT_EQ(s.samples()[k].t, r.commands[k].t);
    EXPECT_EQ(s.samples()[k].I.vx, r.commands[k].vx);
    EXPECT_EQ(s.samples()[k].I.vz, r.commands[k].vz);
    EXPECT_EQ(s.samples()[k].I.wy, r.commands[k].wy);
    EXPECT_EQ(s.samples()[k].I.heave, r.commands[k].heave);
  }
  // Plotted by the command in force longest: 7.3 .. 20.01 s.
  EXPECT_EQ(dominant_command(r), r.commands[1]);
}

TEST(CampaignResults, ALineRoundTripsAndATornLastLineIsLeftOut) {
  std::vector<campaign::Run> runs;
  std::string why;
  ASSERT_TRUE(parse_manifest(kGood, "m", runs, &why)) << why;
  Result r;
  r.id = "a";
  r.run = runs[0];
  r.exit = {Exit::Kind::kSignal, 11};
  r.wall_s = 1.25;
  r.cpu_s = 1.5;
  r.report_json = R"({"distance_m":0.2,"min_stability_margin":0.31,"fell":false,"halted":true,"halt_reason":"leg 3: hip encoder","min_support_legs":3})";
  r.command = "sim --backend=kinematic";
  r.dir = "a";
  r.files = {{"report", "a/report.json"}, {"stderr", "a/stderr.txt"}};
  const std::string line = result_to_json(r);
  Result back;
  ASSERT_TRUE(parse_result(line, back, &why)) << why;
  EXPECT_EQ(back.exit, r.exit);
  EXPECT_EQ(back.exit.text(), "signal 11");
  EXPECT_EQ(back.wall_s, 1.25);
  EXPECT_EQ(back.run, r.run);
  EXPECT_EQ(back.files, r.files);
  EXPECT_TRUE(back.report.present && back.report.halted);
  EXPECT_EQ(back.report.halt_reason, "leg 3: hip encoder");
  EXPECT_EQ(back.report.min_support_legs, 3);
  EXPECT_FALSE(back.report.max_support_slip_m);
  EXPECT_EQ(result_to_json(back), line);

  Result t = r;
  t.id = t.run.id = "b";
  t.exit = {Exit::Kind::kTimeout, 0};
  const std::string second = result_to_json(t);
  std::vector<Result> rs;
  std::size_t torn = 0;
  ASSERT_TRUE(parse_results(line + "\n" + second.substr(0, 40), "results.jsonl", rs, &torn, &why)) << why;
  EXPECT_EQ(rs.size(), 1u);
  EXPECT_EQ(torn, 40u);
  ASSERT_TRUE(parse_results(line + "\n" + second + "\n", "results.jsonl", rs, &torn, &why)) << why;
  EXPECT_EQ(rs.size(), 2u);
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(rs[1].exit.text(), "timeout");
  // Not at the end, a bad line is an error.
  EXPECT_FALSE(parse_results(second.substr(0, 40) + "\n" + line + "\n", "results.jsonl", rs, &torn, &why));
  EXPECT_EQ(why.rfind("results.jsonl:1: not JSON", 0), 0u) << why;
}

TEST(CampaignSummary, TheCleanRuleAsDocumented) {
  std::vector<campaign::Run> runs;
  std::string why;
  ASSERT_TRUE(parse_manifest(kGood, "m", runs, &why)) << why;
  Result r;
  r.id = "a";
  r.run = runs[0];
  const auto outcome = [&](const std::string& report, Exit e = {}) {
    r.report_json = report;
    r.report = report_facts(report);
    r.exit = e;
    return classify(r);
  };
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"fell":false,"halted":false})"), Outcome::kClean);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"min_support_legs":3,"mean_support_slip_m":0.002,"max_support_slip_m":0.008})"), Outcome::kClean);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.0})"), Outcome::kMarginal);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"min_support_legs":2})"), Outcome::kMarginal);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"mean_support_slip_m":0.0021})"), Outcome::kMarginal);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"halted":true,"halt_reason":"x"})", {Exit::Kind::kCode, 1}),
            Outcome::kHalted);
  // A fault told that the run did not inject (the robot parked a leg and walked on five): not
  // clean; one it injected is the run's subject, and no fault at all is the usual walk.
  std::string told;
  r.exit = {};
  r.report = report_facts(R"({"min_stability_margin":0.2,"first_fault_time":18.57,"injected_faults":[]})");
  EXPECT_EQ(classify(r, &told), Outcome::kMarginal);
  EXPECT_EQ(told, "a leg fault told at t = 18.57 s, none injected");
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"first_fault_time":20.1,"injected_faults":["20:5:hip-encoder"]})"),
            Outcome::kClean);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"first_fault_time":null,"injected_faults":[]})"), Outcome::kClean);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"fell":true,"halted":true})", {Exit::Kind::kCode, 1}),
            Outcome::kFell);
  // On the plant's stand no foot is down and none slips: the feet and slip bounds do not apply.
  r.run.backend = "plant";
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"min_support_legs":0,"mean_support_slip_m":0})"), Outcome::kClean);
  r.run.backend = "bullet";
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"min_support_legs":0})"), Outcome::kMarginal);
  EXPECT_EQ(outcome("null", {Exit::Kind::kCode, 2}), Outcome::kError);
  EXPECT_EQ(outcome(R"({"min_stability_margin":0.2,"interrupted":true})", {Exit::Kind::kCode, 130}), Outcome::kError);
  EXPECT_EQ(outcome("null", {Exit::Kind::kTimeout, 0}), Outcome::kTimeout);
  EXPECT_EQ(outcome("null", {Exit::Kind::kSignal, 6}), Outcome::kCrash);
}

TEST(CampaignSummary, SMAndFeetDownAreTheGroundedFeetsWhereTheReportHasThemElseTheSwitches) {
  Result r;
  r.id = "a";
  r.run.backend = "bullet";
  const auto judged = [&](const std::string& report, const CleanRule& rule, std::string* why = nullptr) {
    r.report = report_facts(report);
    return classify(r, why, rule);
  };
  const CleanRule grounded{}, switches{.over_switches = true};
  // A foot carrying the robot lightly with its switch open: the switches' S_M dips, the robot's does not.
  const std::string light = R"({"min_stability_margin":-0.01,"min_support_legs":3,"min_ground_stability_margin":0.38,"min_grounded_legs":4})";
  EXPECT_EQ(judged(light, grounded), Outcome::kClean);
  std::string why;
  EXPECT_EQ(judged(light, switches, &why), Outcome::kMarginal);
  EXPECT_EQ(why, "min S_M -0.010 <= 0 (closed switches)");
  EXPECT_EQ(*rule_margin(r.report, grounded), 0.38);
  EXPECT_EQ(*rule_margin(r.report, switches), -0.01);
  // The robot's own dip and its own missing tripod count whatever the switches say.
  EXPECT_EQ(judged(R"({"min_stability_margin":0.3,"min_ground_stability_margin":-0.002,"min_grounded_legs":3})", grounded, &why),
            Outcome::kMarginal);
  EXPECT_EQ(why, "min S_M -0.002 <= 0 (grounded feet)");
  EXPECT_EQ(judged(R"({"min_stability_margin":0.3,"min_support_legs":4,"min_ground_stability_margin":0.3,"min_grounded_legs":2})", grounded, &why),
            Outcome::kMarginal);
  EXPECT_EQ(why, "2 feet down at a tick (want >= 3) (grounded feet)");
  // A report without the grounded keys (an older run) is judged by its switches.
  EXPECT_EQ(judged(R"({"min_stability_margin":-0.01,"min_support_legs":3})", grounded, &why), Outcome::kMarginal);
  EXPECT_EQ(why, "min S_M -0.010 <= 0 (closed switches)");
  EXPECT_FALSE(rule_margin(report_facts(R"({"min_ground_stability_margin":0.2})"), grounded));
}

TEST(CampaignSummary, TheCleanShareCountsByTheCleanRuleAndRoundsTheAskedCountUp) {
  const auto result = [](const std::string& id, const std::string& report) {
    Result r;
    r.id = id;
    r.run.backend = "bullet";
    r.report_json = report;
    r.report = report_facts(report);
    return r;
  };
  const std::vector<Result> rs{result("a", R"({"min_stability_margin":0.2,"min_support_legs":3,"mean_support_slip_m":0.002})"),
                               result("b", R"({"min_stability_margin":0.2,"mean_support_slip_m":0.0021})"),
                               result("c", R"({"min_stability_margin":0.1})")};
  const CleanCount c = count_clean(rs);
  EXPECT_EQ(c.runs, 3);
  EXPECT_EQ(c.clean, 2);
  ASSERT_EQ(c.not_clean.size(), 1u);
  EXPECT_EQ(c.not_clean[0].first, "b");
  EXPECT_EQ(c.not_clean[0].second, "marginal: slip 2.10 mm a step (want <= 2.0 mm)");
  EXPECT_TRUE(c.meets(2.0 / 3.0));
  EXPECT_FALSE(c.meets(0.67));
  EXPECT_FALSE(c.meets(1.0));
  EXPECT_TRUE(c.meets(0.0));
  // The rule's bounds are the caller's: with 3 mm a step, b is clean.
  EXPECT_TRUE(count_clean(rs, CleanRule{.min_support_legs = 3, .max_mean_slip_m = 0.003}).meets(1.0));
  // 99 % of 500 is 495 exactly, of 144 it is 143 (142.56 rounded up); nothing run meets nothing.
  EXPECT_EQ((CleanCount{.runs = 500}).required(0.99), 495);
  EXPECT_EQ((CleanCount{.runs = 144}).required(0.99), 143);
  EXPECT_EQ((CleanCount{.runs = 144}).required(1.0), 144);
  EXPECT_FALSE(CleanCount{}.meets(0.0));
}

}  // namespace
