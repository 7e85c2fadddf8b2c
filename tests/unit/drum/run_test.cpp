// The drum run: a tiny case end to end (summary, outputs, no losses), Ctrl-C + resume equal
// to an uninterrupted run, settle-only then from-bed, and zero lost particles over three
// revolutions at 50 rpm in the analytic and the mesh drum.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "drum_test_util.hpp"
#include "grancal/analysis/headline.hpp"
#include "grancal/analysis/flow_output.hpp"
#include "grancal/drum/run.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/stl.hpp"

namespace grancal::drum {
namespace {

using testing::read_json;
using testing::small_setup;
using testing::TempDir;

RunOptions quiet_options(const std::filesystem::path& dir) {
  RunOptions o;
  o.out_dir = dir;
  o.threads = 1;  // deterministic
  o.progress = false;
  o.checkpoint_every_s = 0.0;
  return o;
}

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DrumRun, TinyCaseEndToEnd) {
  const DrumSetup s = small_setup({"output.vtk_interval_s=0.1"});
  TempDir dir("e2e");
  const RunResult r = run_drum(s, quiet_options(dir.path()));
  EXPECT_FALSE(r.interrupted);
  ASSERT_EQ(r.summary, dir.path() / "summary.json");
  const auto j = read_json(r.summary);
  // placed = kept + removed by levelling to the fill target + lost
  EXPECT_EQ(j.at("particles").get<std::int64_t>() + j.at("levelled_particles").get<std::int64_t>(), s.particle_count);
  EXPECT_EQ(j.at("lost_particles").get<int>(), 0);
  EXPECT_NEAR(j.at("simulated_s").get<double>(), 0.3, s.timestep.dt);
  EXPECT_DOUBLE_EQ(j.at("dt_s").get<double>(), s.timestep.dt);
  EXPECT_NEAR(j.at("dt_over_rayleigh").get<double>(), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(j.at("rpm").get<double>(), 50.0);
  EXPECT_NEAR(j.at("froude").get<double>(), s.froude, 1e-12);
  EXPECT_TRUE(j.at("early_stop").is_null());  // the case has no [early_stop]
  EXPECT_FALSE(j.at("early_stopped").get<bool>());
  ASSERT_TRUE(j.at("angle_deg").is_object());
  EXPECT_TRUE(j["angle_deg"].at("cycles").is_number_unsigned());
  // one angle sample per 0.01 s of the 0.3 s rotation: 30 (+- 1 at the ends)
  EXPECT_NEAR(j.at("samples_total").get<double>(), 30.0, 1.0);
  const double angle = j["angle_deg"].at("mean").get<double>();
  EXPECT_GT(angle, 5.0);  // a rolling bed at mu = 0.5: a clearly inclined surface
  EXPECT_LT(angle, 70.0);
  for (const char* f : {"series.csv", "angle.csv", "case.toml", "snapshot.png", "run.pvd", "vtk/walls_0_00000.vtp", "vtk/walls_0_00002.vtp", "angle.png", "vtk/particles_00000.vtp"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "checkpoint.bin"));  // removed when the run completes
  // series: a header and one row per 0.01 s
  const std::string series = file_text(dir.path() / "series.csv");
  EXPECT_NEAR(static_cast<double>(std::count(series.begin(), series.end(), '\n')), 31.0, 1.0);
}

// Calls request_stop() once `trigger` exists (a file written mid-rotation).
class StopWhenFileAppears {
 public:
  explicit StopWhenFileAppears(std::filesystem::path trigger)
      : worker_([this, trigger] {
          while (!done_.load()) {
            if (std::filesystem::exists(trigger)) {
              request_stop();
              return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
        }) {}
  ~StopWhenFileAppears() {
    done_.store(true);
    worker_.join();
  }

 private:
  std::atomic<bool> done_{false};
  std::thread worker_;
};

TEST(DrumRun, TheSummarySaysWhatTheEarlyStopWaitedFor) {
  // the summary records the early stop's settings, and a run it ended met them
  const DrumSetup s = small_setup({"early_stop.standard_error_deg=0.5", "early_stop.min_cycles=3", "early_stop.min_rotation_s=0.1"});
  TempDir dir("early-stop-target");
  run_drum(s, quiet_options(dir.path()));
  const auto j = read_json(dir.path() / "summary.json");
  ASSERT_TRUE(j.at("early_stop").is_object());
  EXPECT_EQ(j["early_stop"].at("standard_error_deg").get<double>(), 0.5);
  EXPECT_EQ(j["early_stop"].at("min_cycles").get<int>(), 3);
  EXPECT_EQ(j["early_stop"].at("min_rotation_s").get<double>(), 0.1);
  const bool stopped = j.at("early_stopped").get<bool>();
  const auto cycles = j.at("angle_deg").at("cycles").get<std::size_t>();
  if (stopped) {  // an early stop implies what it waited for: the cycles, or an angle that does not swing
    EXPECT_TRUE(cycles >= 3u || j.at("angle_deg").at("std").get<double>() <= analysis::HeadlineSettings{}.still_std_deg);
    EXPECT_LE(j.at("angle_deg").at("stderr").get<double>(), 0.5);
    EXPECT_TRUE(j.at("steady").get<bool>());
  }
}

TEST(DrumRun, ResumeEqualsUninterrupted) {
  const DrumSetup s = small_setup({"output.vtk_interval_s=0.05"});
  TempDir whole("whole"), parts("parts");
  run_drum(s, quiet_options(whole.path()));

  RunResult first;
  {
    StopWhenFileAppears stopper(parts.path() / "vtk" / "particles_00002.vtp");  // t = 0.1 s of 0.3 s
    first = run_drum(s, quiet_options(parts.path()));
  }
  ASSERT_TRUE(first.interrupted) << "the run finished before the stop request: nothing tested";
  ASSERT_TRUE(std::filesystem::exists(parts.path() / "checkpoint.bin"));
  EXPECT_FALSE(std::filesystem::exists(parts.path() / "summary.json"));
  RunOptions again = quiet_options(parts.path());
  again.resume = true;
  const RunResult second = run_drum(s, again);
  ASSERT_FALSE(second.interrupted);

  const auto a = read_json(whole.path() / "summary.json"), b = read_json(second.summary);
  for (const char* key : {"particles", "lost_particles", "fill_fraction", "simulated_s", "settle_s", "mean_drive_torque_N_m"})
    EXPECT_EQ(a.at(key), b.at(key)) << key;
  EXPECT_EQ(a.at("angle_deg"), b.at("angle_deg"));  // mean, std, stderr, upper, lower, samples: bit for bit
  EXPECT_EQ(a.at("window"), b.at("window"));
  EXPECT_EQ(file_text(whole.path() / "angle.csv"), file_text(parts.path() / "angle.csv"));
  EXPECT_EQ(file_text(whole.path() / "series.csv"), file_text(parts.path() / "series.csv"));
  EXPECT_EQ(file_text(whole.path() / "run.pvd"), file_text(parts.path() / "run.pvd"));
  EXPECT_EQ(file_text(whole.path() / "vtk/particles_00005.vtp"), file_text(parts.path() / "vtk/particles_00005.vtp"));
}

TEST(DrumRun, ASpeedLadderMeasuresEachStageAndResumesMidLadderToTheSameResult) {
  // two stages of 0.15 s each (no early stop: each runs its length), 50 then 100 rpm
  const DrumSetup s = small_setup({"output.vtk_interval_s=0.05", "rotation.duration_s=0.15", "rotation.step_up_rpm=[100]",
                                   "rotation.ramp_up_s=0.02"});
  TempDir whole("ladder-whole"), parts("ladder-parts");
  run_drum(s, quiet_options(whole.path()));
  const auto a = read_json(whole.path() / "summary.json");
  ASSERT_TRUE(a.contains("stages"));
  const auto& stages = a.at("stages");
  ASSERT_EQ(stages.size(), 2u);
  EXPECT_EQ(stages[0].at("rpm").get<double>(), 50.0);
  EXPECT_EQ(stages[1].at("rpm").get<double>(), 100.0);
  EXPECT_EQ(stages[0].at("start_s").get<double>(), 0.0);
  EXPECT_NEAR(stages[0].at("end_s").get<double>(), 0.15, s.timestep.dt);
  EXPECT_EQ(stages[1].at("start_s"), stages[0].at("end_s"));
  EXPECT_NEAR(stages[1].at("end_s").get<double>(), 0.30, 2.0 * s.timestep.dt);
  EXPECT_NEAR(a.at("simulated_s").get<double>(), 0.30, 2.0 * s.timestep.dt);
  for (const auto& st : stages) {
    ASSERT_TRUE(st.at("angle_deg").is_object());
    EXPECT_FALSE(st.at("early_stopped").get<bool>());
    // each stage's window lies within the stage
    EXPECT_GE(st.at("window").at("from_s").get<double>(), st.at("start_s").get<double>());
    EXPECT_LE(st.at("window").at("to_s").get<double>(), st.at("end_s").get<double>() + 1e-9);
  }
  // the top level is the last stage's (the state the run ends in)
  EXPECT_EQ(a.at("rpm").get<double>(), 100.0);
  EXPECT_EQ(a.at("angle_deg"), stages[1].at("angle_deg"));
  EXPECT_NEAR(a.at("froude").get<double>(), 4.0 * s.froude, 1e-12);
  // angle.csv holds both stages' samples: 15 + 15 (+- 1 at the ends) and a header
  const std::string angles = file_text(whole.path() / "angle.csv");
  EXPECT_NEAR(static_cast<double>(std::count(angles.begin(), angles.end(), '\n')), 31.0, 2.0);

  RunResult first;
  {
    StopWhenFileAppears stopper(parts.path() / "vtk" / "particles_00004.vtp");  // t = 0.2 s: in the second stage
    first = run_drum(s, quiet_options(parts.path()));
  }
  ASSERT_TRUE(first.interrupted) << "the run finished before the stop request: nothing tested";
  RunOptions again = quiet_options(parts.path());
  again.resume = true;
  const RunResult second = run_drum(s, again);
  ASSERT_FALSE(second.interrupted);
  const auto b = read_json(second.summary);
  EXPECT_EQ(a.at("stages"), b.at("stages"));  // every stage's measurement, bit for bit
  EXPECT_EQ(file_text(whole.path() / "angle.csv"), file_text(parts.path() / "angle.csv"));
  EXPECT_EQ(file_text(whole.path() / "vtk/particles_00005.vtp"), file_text(parts.path() / "vtk/particles_00005.vtp"));
}

TEST(DrumRun, ResumeRefusesAnotherCase) {
  const DrumSetup s = small_setup({"output.vtk_interval_s=0.1"});
  TempDir dir("other");
  {
    StopWhenFileAppears stopper(dir.path() / "vtk" / "particles_00000.vtp");  // written when rotation starts
    ASSERT_TRUE(run_drum(s, quiet_options(dir.path())).interrupted);
  }
  RunOptions again = quiet_options(dir.path());
  again.resume = true;
  EXPECT_THROW(run_drum(small_setup({"output.vtk_interval_s=0.1", "materials.pair.particle.particle.mu=0.6"}), again), Error);
}

// check_run_checkpoint (the fuzz target's entry) reads a checkpoint as --resume does: a real
// one passes; one flipped byte anywhere, or a cut, is refused with the file's name.
TEST(DrumRun, CheckpointCheckRefusesEveryDamage) {
  const DrumSetup s = small_setup({"output.vtk_interval_s=0.1"});
  TempDir dir("check");
  {
    StopWhenFileAppears stopper(dir.path() / "vtk" / "particles_00000.vtp");
    ASSERT_TRUE(run_drum(s, quiet_options(dir.path())).interrupted);
  }
  const std::string bytes = file_text(dir.path() / "checkpoint.bin");
  ASSERT_GT(bytes.size(), 1000u);
  {
    std::istringstream in(bytes);
    EXPECT_NO_THROW(check_run_checkpoint(in, "good.bin", s));
  }
  for (std::size_t at : {std::size_t{0}, std::size_t{12}, std::size_t{40}, bytes.size() / 2, bytes.size() - 3}) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    std::istringstream in(bad);
    try {
      check_run_checkpoint(in, "bad.bin", s);
      ADD_FAILURE() << "a flipped byte at " << at << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.bin"), std::string::npos) << e.what();
    }
  }
  std::istringstream cut(bytes.substr(0, bytes.size() / 3));
  EXPECT_THROW(check_run_checkpoint(cut, "cut.bin", s), Error);
  std::istringstream other(bytes);  // another case: refused by its hash
  EXPECT_THROW(check_run_checkpoint(other, "other.bin", small_setup({"materials.pair.particle.particle.mu=0.6"})), Error);
}

TEST(DrumRun, SettleOnlyThenFromBed) {
  const DrumSetup s = small_setup();
  TempDir bed_dir("bed"), run_dir("frombed");
  RunOptions settle = quiet_options(bed_dir.path());
  settle.settle_only = true;
  run_drum(s, settle);
  const auto bed_summary = read_json(bed_dir.path() / "summary.json");
  const auto bed = bed_dir.path() / "settled_bed.bin";
  ASSERT_TRUE(std::filesystem::exists(bed));
  EXPECT_EQ(bed_summary.at("simulated_s").get<double>(), 0.0);  // no rotation
  EXPECT_GT(bed_summary.at("settle_s").get<double>(), 0.0);

  // another friction, same bed: no fill, no settling
  RunOptions from = quiet_options(run_dir.path());
  from.from_bed = bed;
  const DrumSetup other = small_setup({"materials.pair.particle.particle.mu=0.3", "rotation.duration_s=0.05"});
  run_drum(other, from);
  const auto j = read_json(run_dir.path() / "summary.json");
  EXPECT_EQ(j.at("particles"), bed_summary.at("particles"));
  EXPECT_DOUBLE_EQ(j.at("fill_fraction").get<double>(), bed_summary.at("fill_fraction").get<double>());
  EXPECT_EQ(j.at("settle_s").get<double>(), 0.0);
  EXPECT_NEAR(j.at("simulated_s").get<double>(), 0.05, other.timestep.dt);

  // a bed of another drum is refused
  RunOptions wrong = quiet_options(run_dir.path());
  wrong.from_bed = bed;
  EXPECT_THROW(run_drum(small_setup({"drum.depth_m=0.014"}), wrong), Error);
}

// The first angle sample of a run (its angle.csv) and its high side.
std::pair<double, int> first_angle(const std::filesystem::path& run) {
  const std::vector<analysis::FlowSample> series = analysis::read_flow_series(run / "angle.csv");
  return {series.at(0).angle.angle_deg, series.at(0).angle.high_side};
}

// rotation.start_tilt_deg: the settled (flat) bed starts turned by the tilt, high on the side
// the drum lifts. The first angle sample (at the rotation's first step) of the tilted bed,
// signed positive when high on that side, reads the untilted bed's plus the tilt, within
// 3 deg: the line fit's scatter on this small bed (about 7 surface points of 1 mm spheres;
// the fit's central part is another stretch of the surface once it is tilted).
TEST(DrumRun, AStartTiltStartsTheBedTurnedByIt) {
  const DrumSetup s = small_setup();
  TempDir bed_dir("tilt-bed"), flat_dir("tilt-0"), tilted_dir("tilt-30");
  RunOptions settle = quiet_options(bed_dir.path());
  settle.settle_only = true;
  run_drum(s, settle);
  for (auto [dir, tilt] : {std::pair{&flat_dir, 0}, std::pair{&tilted_dir, 30}}) {
    RunOptions o = quiet_options(dir->path());
    o.from_bed = bed_dir.path() / "settled_bed.bin";
    run_drum(small_setup({"rotation.duration_s=0.02", fmt::format("rotation.start_tilt_deg={}", tilt)}), o);
    EXPECT_EQ(read_json(dir->path() / "summary.json").at("start_tilt_deg").get<double>(), tilt);
  }
  // the drum turns positively about its axis, so the wall at -horizontal (horizontal = axis x
  // up, analysis/drum_frame.hpp) moves up (axis x (axis x up) = -up): the lifted side is -u
  const auto lifted = [](std::pair<double, int> a) { return -a.first * a.second; };
  const auto flat = first_angle(flat_dir.path()), tilted = first_angle(tilted_dir.path());
  EXPECT_LT(std::abs(flat.first), 8.0);
  EXPECT_EQ(tilted.second, -1);
  EXPECT_NEAR(lifted(tilted) - lifted(flat), 30.0, 3.0);
  EXPECT_EQ(read_json(tilted_dir.path() / "summary.json").at("lost_particles").get<int>(), 0);
}

// Three revolutions at 50 rpm (3.6 s): every particle stays in the drum.
void expect_no_loss_over_three_revolutions(const DrumSetup& s, const std::string& tag) {
  TempDir dir(tag);
  RunOptions o = quiet_options(dir.path());
  o.threads = 2;
  run_drum(s, o);
  const auto j = read_json(dir.path() / "summary.json");
  EXPECT_EQ(j.at("lost_particles").get<int>(), 0);
  // placed = kept + removed by levelling to the fill target + lost
  EXPECT_EQ(j.at("particles").get<std::int64_t>() + j.at("levelled_particles").get<std::int64_t>(), s.particle_count);
  EXPECT_NEAR(j.at("simulated_s").get<double>(), 3.0 * 60.0 / 50.0, s.timestep.dt);
}

std::string three_revolutions(std::string text) {
  const std::string duration = "duration_s = 0.3";
  text.replace(text.find(duration), duration.size(), "revolutions = 3");
  return text;
}

TEST(DrumRun, NoLostParticlesAnalyticDrum) {
  const DrumSetup s = small_setup({"output.series_interval_s=0.05", "output.angle_interval_s=0.05"},
                                  three_revolutions(testing::small_case));
  expect_no_loss_over_three_revolutions(s, "lost-analytic");
}

TEST(DrumRun, NoLostParticlesMeshDrum) {
  TempDir dir("mesh-drum");
  mesh::DrumSpec d;
  d.diameter = 0.024;
  d.depth = 0.012;
  mesh::write_stl(dir.path() / "drum.stl", mesh::make_drum(d, false).shell, mesh::StlFormat::binary);
  std::string text = three_revolutions(testing::small_case);
  text.replace(text.find("depth_m = 0.012"), std::string("depth_m = 0.012").size(),
               "depth_m = 0.012\nwalls = \"mesh\"\n[[drum.mesh]]\nfile = \"drum.stl\"\nrotates_with_drum = true");
  const DrumSetup s = small_setup({"output.series_interval_s=0.05", "output.angle_interval_s=0.05"}, text,
                                  (dir.path() / "mesh.toml").string());
  ASSERT_EQ(s.scene.meshes.size(), 1u);
  expect_no_loss_over_three_revolutions(s, "lost-mesh");
}

}  // namespace
}  // namespace grancal::drum
