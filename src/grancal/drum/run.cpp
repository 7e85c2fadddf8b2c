// The drum run: phases, outputs, progress, checkpoints. The physics is step(); this file is
// the experiment around it.
#include "grancal/drum/run.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>
#include <unistd.h>

#include "grancal/analysis/flow_analyzer.hpp"
#include "grancal/analysis/flow_output.hpp"
#include "grancal/analysis/image.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/binary_io.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"
#include "grancal/drum/bed.hpp"
#include "grancal/drum/facet_warning.hpp"
#include "grancal/drum/fill.hpp"
#include "grancal/drum/outputs.hpp"
#include "grancal/drum/settling.hpp"
#include "grancal/drum/speed_ladder.hpp"
#include "grancal/sim/checkpoint.hpp"
#include "grancal/sim/rigid_turn.hpp"
#include "grancal/sim/step.hpp"

namespace grancal::drum {
namespace {

std::atomic<bool> g_stop{false};

using Clock = std::chrono::steady_clock;

// Shown on a terminal as a one-line bar, otherwise as periodic log lines.
class ProgressReporter {
 public:
  explicit ProgressReporter(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
  void update(const char* phase, double t, double t_end, double particle_steps_per_s, bool force = false) {
    if (!enabled_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < (tty_ ? 0.5 : 30.0)) return;
    last_ = now;
    const double frac = t_end > 0.0 ? std::clamp(t / t_end, 0.0, 1.0) : 0.0;
    // at the pace since the phase started in this process (a resumed run began at t0 > 0)
    const double elapsed = std::chrono::duration<double>(now - phase_start_).count();
    const double done = t - phase_t0_;
    const double eta = done > 1e-9 * std::max(1.0, t_end) ? elapsed * std::max(0.0, t_end - t) / done : 0.0;
    const std::string line = fmt::format("[{}] t = {:.4f} / {:.4f} s  {:5.1f}%  ETA {:4.0f} s  {:.3g} particle-steps/s", phase,
                                         t, t_end, 100.0 * frac, eta, particle_steps_per_s);
    if (tty_) std::fprintf(stderr, "\r%-100s", line.c_str());
    else std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
    dirty_ = tty_;
  }
  void start_phase(double t0) {
    phase_start_ = Clock::now();
    phase_t0_ = t0;
  }
  void end_line() {
    if (dirty_) std::fprintf(stderr, "\n");
    dirty_ = false;
  }

 private:
  bool enabled_, tty_, dirty_ = false;
  Clock::time_point last_{}, phase_start_ = Clock::now();
  double phase_t0_ = 0.0;  // simulated time at the phase's start in this process
};

enum class Phase : std::int32_t { fill = 0, settle = 1, rotate = 2, done = 3 };

// Everything about the run's progress besides the engine state (saved in checkpoints).
struct RunCounters {
  Phase phase = Phase::fill;
  double settle_time = 0.0;
  bool settled = false;
  bool levelled = false;
  std::int64_t levelled_away = 0;  // removed from the top of the overfilled bed
  double fill_fraction = 0.0;
  std::int64_t lost = 0;
  double particle_steps = 0.0;
  double stepping_wall_s = 0.0;   // wall time spent stepping (all sessions)
  double total_wall_s = 0.0;      // wall time of earlier sessions
  double next_series = 0.0, next_angle = 0.0, next_vtk = 0.0;
  std::int32_t vtk_index = 0;
  bool early_stopped = false;
  double last_angle = NAN;
  std::int32_t settle_stage = 0;   // index into settle_stages()
  double stage_start = 0.0;        // when the current settle stage began (settling clock)
  double solid_fraction = 0.0;     // of the settled bed
  std::int32_t placement = 0;      // Placement::Method of the fill
};

// One stage of the rotation: the only one, or one speed of a speed ladder (speed_ladder.hpp).
struct RotationStage {
  double start_s = 0.0;        // rotation clock
  double end_s = NAN;          // NaN while it runs
  std::uint8_t early_stopped = 0;  // 1: ended by the early stop (steady, standard error at the target)
  std::uint8_t pad[7] = {};        // (checkpoints hold this struct's bytes: no indeterminate padding)
};

constexpr std::uint32_t checkpoint_magic = 0x47434350;  // "GCCP"
// 2: FlowSample holds mean_speed; 3: checksum; 4: settle stages, solid fraction; 5: rotation stages
constexpr std::uint32_t checkpoint_version = 5;

// RunCounters from a checkpoint's bytes, refused unless its enum and flags hold valid values
// (any other byte in a bool is undefined behaviour).
RunCounters counters_from(BinaryReader& r) {
  const auto bytes = r.value<std::array<unsigned char, sizeof(RunCounters)>>();
  for (std::size_t at : {offsetof(RunCounters, settled), offsetof(RunCounters, levelled), offsetof(RunCounters, early_stopped)})
    if (bytes[at] > 1) throw Error(r.source() + ": damaged checkpoint: a run flag holds " + std::to_string(bytes[at]));
  std::int32_t phase = 0;
  std::memcpy(&phase, bytes.data() + offsetof(RunCounters, phase), sizeof phase);
  if (phase < 0 || phase > static_cast<std::int32_t>(Phase::done))
    throw Error(r.source() + ": damaged checkpoint: run phase " + std::to_string(phase));
  RunCounters c;
  std::memcpy(static_cast<void*>(&c), bytes.data(), sizeof c);
  if (c.settle_stage < 0 || c.settle_stage > max_settle_stages || c.placement < 0 || c.placement > 1 ||
      !std::isfinite(c.stage_start))
    throw Error(r.source() + ": damaged checkpoint: settle stage or placement out of range");
  if (c.lost < 0 || c.levelled_away < 0 || c.vtk_index < 0 || !std::isfinite(c.settle_time))
    throw Error(r.source() + ": damaged checkpoint: negative or non-finite run counters");
  return c;
}

io::Snapshot snapshot_of(const State& s) {
  const ParticleStore& p = s.particles;
  io::Snapshot snap;
  snap.time = s.time;
  snap.id = p.id;
  snap.type = p.type;
  snap.position = p.x;
  snap.velocity = p.v;
  snap.omega = p.w;
  snap.force = p.f;
  snap.radius = p.radius;
  return snap;
}

analysis::DrumGeometry geometry_of(const DrumSetup& setup) {
  analysis::DrumGeometry g;
  g.center = setup.center;
  g.axis = setup.axis;
  g.radius = setup.drum_radius;
  g.depth = setup.drum_depth;
  g.gravity_direction = normalized(setup.gravity);
  return g;
}

analysis::FlowSettings flow_settings(const DrumSetup& setup, double stderr_target, double rpm) {
  analysis::FlowSettings f;
  f.rpm = rpm;
  f.gravity = norm(setup.gravity);
  f.headline.target_stderr_deg = stderr_target;
  f.headline.min_cycles = static_cast<std::size_t>(setup.spec.early_stop.min_cycles);
  return f;
}

// Removes particles that have left the drum; returns how many.
int remove_escaped(const Model& model, const DrumSetup& setup, State& s) {
  ParticleStore& p = s.particles;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(p.size()), 0);
  int count = 0;
  for (int i = 0; i < p.size(); ++i) {
    const Vec3 rel = p.x[i] - setup.center;
    const double axial = dot(rel, setup.axis);
    const double radial = norm(rel - setup.axis * axial);
    if (radial > setup.drum_radius + 2.0 * p.radius[i] || std::abs(axial) > 0.5 * setup.drum_depth + 2.0 * p.radius[i] ||
        !isfinite(p.x[i])) {
      out[i] = 1;
      ++count;
    }
  }
  if (count > 0) remove_particles(model, s, out);
  return count;
}

double kinetic_energy_per_particle(const State& s) {
  const int n = s.particles.size();
  return n > 0 ? (translational_energy(s.particles) + rotational_energy(s.particles)) / n : 0.0;
}

std::uint64_t case_hash(const DrumSetup& setup) {
  return std::hash<std::string>{}(spec::to_toml(setup.spec));
}

// A run checkpoint as written by DrumRun::write_checkpoint, read and checked in full: magic,
// version, the case's hash, the run counters, the engine state (against the case's model),
// the outputs' series and the angle samples; nothing of it is used before the checksum at the
// end checks out. Throws grancal::Error naming `name` for any damage.
struct LoadedCheckpoint {
  RunCounters counters;
  State state;
  RunOutputs outputs;
  std::vector<RotationStage> stages;
  std::vector<std::vector<analysis::FlowSample>> samples;  // per stage (one before the rotation)
};

LoadedCheckpoint read_run_checkpoint(std::istream& in, const std::string& name, const DrumSetup& setup,
                                     const std::filesystem::path& out_dir) {
  BinaryReader r(in, name);
  if (r.value<std::uint32_t>() != checkpoint_magic) throw Error(name + ": not a grancal checkpoint");
  if (r.value<std::uint32_t>() != checkpoint_version) throw Error(name + ": checkpoint of another grancal version");
  if (r.value<std::uint64_t>() != case_hash(setup))
    throw Error(name + ": the checkpoint belongs to a different case (or different --set overrides)");
  LoadedCheckpoint out{counters_from(r), State{}, RunOutputs(out_dir, setup), {}, {}};
  read_state(r, out.state);
  check_state(rotating_model(setup), out.state, name);
  out.outputs.load(r);
  out.stages = r.vector<RotationStage>();
  const auto analyzers = r.value<std::uint64_t>();
  if (out.stages.size() > setup.stage_rpm.size() || analyzers != std::max<std::size_t>(1, out.stages.size()))
    throw Error(name + ": damaged checkpoint: rotation stages do not fit the case");
  for (std::size_t k = 0; k < out.stages.size(); ++k) {
    const RotationStage& st = out.stages[k];
    const bool last = k + 1 == out.stages.size();
    if (!std::isfinite(st.start_s) || (k > 0 && !(st.start_s >= out.stages[k - 1].end_s)) || (!last && !std::isfinite(st.end_s)) ||
        st.early_stopped > 1)
      throw Error(name + ": damaged checkpoint: rotation stage " + std::to_string(k) + " out of order");
  }
  for (std::uint64_t k = 0; k < analyzers; ++k) out.samples.push_back(r.vector<analysis::FlowSample>());
  r.check_checksum();  // nothing of the checkpoint is used before the whole file checks out
  return out;
}

class DrumRun {
 public:
  DrumRun(const DrumSetup& setup, const RunOptions& opt)
      : setup_(setup), opt_(opt), outputs_(opt.out_dir, setup), progress_(opt.progress),
        stderr_target_(opt.early_stop_stderr_deg > 0.0 ? opt.early_stop_stderr_deg
                                                       : (setup.spec.early_stop.enabled ? setup.spec.early_stop.standard_error_deg : 0.0)) {
    flows_.emplace_back(geometry_of(setup), flow_settings(setup, stderr_target_, setup.stage_rpm.front()));
  }

  RunResult run() {
    session_start_ = Clock::now();
    const auto session_start = session_start_;
    if (opt_.threads > 0) omp_set_num_threads(opt_.threads);
    log::info("{}", setup_.timestep.describe());
    log::info("drum: D = {:.4g} m, L = {:.4g} m, {} rpm (Froude {:.3g}, critical {:.1f} rpm), {} particles",
              2.0 * setup_.drum_radius, setup_.drum_depth, setup_.spec.rotation.speed_rpm, setup_.froude,
              setup_.critical_rpm, setup_.particle_count);
    if (opt_.resume) load_checkpoint();
    RunResult result;
    try {
      if (c_.phase == Phase::fill) fill();
      if (c_.phase == Phase::settle) settle();
      if (c_.phase == Phase::settle && opt_.settle_only && c_.settled) return finish_settle_only(session_start);
      if (c_.phase == Phase::rotate) rotate();
    } catch (const Interrupted&) {
      progress_.end_line();
      write_checkpoint();
      log::warn("interrupted: checkpoint written to {}; continue with --resume {}", (opt_.out_dir / "checkpoint.bin").string(),
                opt_.out_dir.string());
      result.interrupted = true;
      return result;
    }
    progress_.end_line();
    c_.total_wall_s += seconds_since(session_start);
    if (const auto w = wall_warning()) log::warn("{}", *w);
    result.summary = outputs_.write_summary(summary_json());
    result.particles_left = state_.particles.size();
    outputs_.write_final_snapshot(snapshot_of(state_), flow(), all_samples());
    std::filesystem::remove(opt_.out_dir / "checkpoint.bin");
    return result;
  }

 private:
  struct Interrupted {};

  static double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void fill() {
    if (opt_.from_bed) {
      read_bed(*opt_.from_bed, setup_, state_);
      log::info("fill: {} particles from the settled bed {}", state_.particles.size(), opt_.from_bed->string());
      c_.settled = true;
      c_.fill_fraction = settled_fill_fraction(setup_, state_.particles);
      c_.solid_fraction = bed_solid_fraction(setup_, state_.particles);
      c_.phase = Phase::rotate;
      start_rotation();
      return;
    }
    const Placement placed = place_particles(setup_, state_);
    c_.placement = static_cast<std::int32_t>(placed.method);
    if (placed.method == Placement::Method::loose_random)
      log::info("fill: placed {} particles at random, loosely (solid fraction {:.2f}) below {:.4g} m above the axis",
                state_.particles.size(), placed.solid_fraction, placed.top_height);
    else
      log::info("fill: placed {} particles on a lattice (too dense a fill for the loose random placement: solid fraction "
                "{:.2f} of the drum)", state_.particles.size(), placed.solid_fraction);
    c_.phase = Phase::settle;
    c_.settle_stage = 0;
    c_.stage_start = state_.time;
  }

  // Runs steps of `model` until done(), checking for interrupts, losses and checkpoints.
  template <typename Done, typename Observe>
  void advance(const Model& model, const char* phase, double t_end, Done done, Observe observe) {
    progress_.start_phase(state_.time);
    auto last_checkpoint = Clock::now();
    while (!done()) {
      const auto t0 = Clock::now();
      const int n = state_.particles.size();
      for (int k = 0; k < 100 && !done(); ++k) {
        step(model, state_);
        c_.particle_steps += n;
        observe();
      }
      c_.stepping_wall_s += seconds_since(t0);
      const int lost = remove_escaped(model, setup_, state_);
      if (lost > 0) {
        c_.lost += lost;
        progress_.end_line();
        log::warn("LOST {} particle(s) that left the drum at t = {:.6g} s ({} lost in total)", lost, state_.time, c_.lost);
      }
      progress_.update(phase, state_.time, t_end, c_.particle_steps / std::max(c_.stepping_wall_s, 1e-9));
      if (g_stop.load()) throw Interrupted{};
      if (opt_.checkpoint_every_s > 0.0 && seconds_since(last_checkpoint) > opt_.checkpoint_every_s) {
        write_checkpoint();
        last_checkpoint = Clock::now();
      }
    }
    progress_.update(phase, state_.time, t_end, c_.particle_steps / std::max(c_.stepping_wall_s, 1e-9), true);
    progress_.end_line();
  }

  // Settles the fill in the stiffness stages of settle_stages(): the first until the kinetic
  // energy per particle is below the case's threshold (at least 0.02 s, at most the case's
  // max_time_s), each later one likewise for stage_min_s to stage_max_s.
  void settle() {
    const double threshold = setup_.spec.settling.ke_per_particle_j;
    const double max_time = setup_.spec.settling.max_time_s;
    const std::vector<double> softening = settle_stages(setup_.spec.settling.stiffness_factor);
    const auto stages = static_cast<std::int32_t>(softening.size());
    // (a run resumed after its last stage went quiet or not: not known, not warned about)
    bool fall_still = c_.settled, last_still = c_.settle_stage >= stages;
    while (c_.settle_stage < stages) {
      const bool first = c_.settle_stage == 0;
      const Model model = resting_model(setup_, softening[static_cast<std::size_t>(c_.settle_stage)]);
      const double t_min = first ? std::min(first_stage_min_s, max_time) : c_.stage_start + stage_min_s;
      const double t_max = first ? max_time : c_.stage_start + stage_max_s;
      bool still = false;
      double next_check = state_.time + 1e-3;
      state_.forces_valid = false;  // the stiffness changed
      advance(model, "settle", t_max, [&] { return still || state_.time >= t_max; },
              [&] {
                if (state_.time < next_check) return;
                next_check = state_.time + 1e-3;
                if (state_.time >= t_min && kinetic_energy_per_particle(state_) < threshold) still = true;
              });
      if (first) fall_still = c_.settled = still;
      last_still = still;
      ++c_.settle_stage;
      c_.stage_start = state_.time;
    }
    state_.forces_valid = false;
    const Model model = resting_model(setup_);
    if (setup_.level_to_target && !c_.levelled) level_bed(model);
    c_.settle_time = state_.time;
    if (!fall_still)
      log::warn("settling: kinetic energy per particle {:.3g} J still above {:.3g} J after {:.3g} s; going on",
                kinetic_energy_per_particle(state_), threshold, max_time);
    else if (!last_still)
      log::warn("settling: kinetic energy per particle {:.3g} J above {:.3g} J after the last stage ({:.3g} s); going on",
                kinetic_energy_per_particle(state_), threshold, stage_max_s);
    c_.settled = true;
    c_.fill_fraction = settled_fill_fraction(setup_, state_.particles);
    c_.solid_fraction = bed_solid_fraction(setup_, state_.particles);
    log::info("settle: {:.4g} s simulated, settled bed: fill fraction {:.3f}, solid fraction {:.3f}", c_.settle_time,
              c_.fill_fraction, c_.solid_fraction);
    if (opt_.settle_only) return;
    c_.phase = Phase::rotate;
    start_rotation();
  }

  // Removes the particles above the level that holds the target fill fraction, then lets the
  // surface relax for a short time.
  void level_bed(const Model& model) {
    const double level = level_for_fill(setup_.drum_radius, setup_.target_fill_fraction);
    const std::vector<std::uint8_t> above = particles_above(setup_, state_.particles, level);
    int removed = 0;
    for (std::uint8_t a : above) removed += a;
    remove_particles(model, state_, above);
    c_.levelled = true;
    c_.levelled_away = removed;
    log::info("fill: levelled the bed to fill fraction {:.3f}: removed {} of {} particles", setup_.target_fill_fraction, removed,
              state_.particles.size() + removed);
    const double t_relax = state_.time + level_relax_s;
    advance(model, "settle", t_relax, [&] { return state_.time >= t_relax; }, [] {});
  }

  void start_rotation() {
    state_.time = 0.0;  // the rotation clock: the drum's motion starts at t = 0
    if (setup_.start_tilt != 0.0) {
      // the bed turned as the drum would have carried it, at rest (the turning meshes start
      // at the same angle: drum/setup.cpp)
      turn_rigidly(state_, setup_.center, setup_.axis, setup_.start_tilt);
      log::info("rotation: the settled bed turned by {:.4g} deg about the drum axis before the drum starts (start tilt)",
                setup_.spec.rotation.start_tilt_deg);
    }
    state_.forces_valid = false;
    c_.next_series = c_.next_angle = c_.next_vtk = 0.0;
    stages_ = {RotationStage{}};
  }

  RunResult finish_settle_only(Clock::time_point session_start) {
    const auto bed = opt_.out_dir / "settled_bed.bin";
    write_bed(bed, setup_, state_);
    c_.total_wall_s += seconds_since(session_start);
    nlohmann::json j = base_summary();
    j["settled_bed"] = bed.string();
    RunResult r;
    r.summary = outputs_.write_summary(j);
    r.particles_left = state_.particles.size();
    log::info("settled bed written to {}", bed.string());
    return r;
  }

  // The rotation, one stage per speed (one stage without a ladder): each runs until its angle
  // is steady and measured to the early-stop target (not before its ramp and min_rotation_s,
  // after a step min_after_step_s), or its cap; then the next stage ramps up from it.
  void rotate() {
    const OutputSpec& o = setup_.spec.output;
    const std::size_t stages = setup_.stage_rpm.size();
    while (true) {
      const std::size_t k = stages_.size() - 1;
      const std::vector<double> starts = stage_starts();
      const Model model = rotating_model(setup_, starts);
      if (stages > 1) outputs_.set_motions(stage_display_motions(setup_, starts));
      const double t0 = stages_[k].start_s;
      const double t_end = t0 + setup_.stage_cap_s[k];
      const double min_rotation = t0 + std::max(setup_.spec.early_stop.stage_min_s(k), setup_.ramp_time);
      const std::string phase = stages > 1 ? fmt::format("rotate {} rpm", setup_.stage_rpm[k]) : std::string("rotate");
      if (stages > 1)
        log::info("speed ladder: stage {} of {} at {} rpm from t = {:.4g} s (at most {:.4g} s)", k + 1, stages,
                  setup_.stage_rpm[k], t0, setup_.stage_cap_s[k]);
      advance(model, phase.c_str(), t_end,
              [&] { return state_.time >= t_end - 0.5 * model.dt || stages_[k].early_stopped; },
              [&] { observe_rotation(o, min_rotation, model.dt); });
      stages_[k].end_s = state_.time;
      if (k + 1 == stages) break;
      // the walls' motion is continuous at the step (speed_ladder.hpp): the forces of the
      // last step hold for the next stage's first
      stages_.push_back({state_.time, NAN, 0, {}});
      flows_.emplace_back(geometry_of(setup_), flow_settings(setup_, stderr_target_, setup_.stage_rpm[k + 1]));
    }
    c_.early_stopped = std::all_of(stages_.begin(), stages_.end(), [](const RotationStage& st) { return st.early_stopped != 0; });
    c_.phase = Phase::done;
  }

  std::vector<double> stage_starts() const {
    std::vector<double> t;
    for (const RotationStage& st : stages_) t.push_back(st.start_s);
    return t;
  }

  analysis::FlowAnalyzer& flow() { return flows_.back(); }
  const analysis::FlowAnalyzer& flow() const { return flows_.back(); }

  std::vector<analysis::FlowSample> all_samples() const {
    std::vector<analysis::FlowSample> all;
    for (const analysis::FlowAnalyzer& f : flows_) all.insert(all.end(), f.samples().begin(), f.samples().end());
    return all;
  }

  using OutputSpec = spec::OutputSpec;

  void observe_rotation(const OutputSpec& o, double min_rotation, double dt) {
    const double t = state_.time + 0.5 * dt;  // sample when the clock has reached the mark
    if (o.angle_interval_s > 0.0 && t >= c_.next_angle) {
      c_.next_angle += o.angle_interval_s;
      try {
        const analysis::FlowSample& sample = flow().add(snapshot_of(state_));
        c_.last_angle = sample.angle.angle_deg;
        if (flow().samples().size() % 50 == 0) outputs_.write_angle_series(all_samples());  // current for a watching user
      } catch (const Error& e) {
        log::debug("angle not measured at t = {:.4g} s: {}", state_.time, e.what());
      }
      // the first stage turns from rest; a later one starts from a flowing bed
      const bool from_rest = stages_.size() == 1;
      if (stderr_target_ > 0.0 && state_.time >= min_rotation && flow().early_stop_due(from_rest)) {
        stages_.back().early_stopped = 1;
        log::info("{} at t = {:.4g} s: the headline angle is steady over {} complete cycles of its swing and its "
                  "standard error is below {:.3g} deg",
                  stages_.size() < setup_.stage_rpm.size() ? "step up" : "early stop", state_.time,
                  flow().headline().stats.cycles, stderr_target_);
      }
    }
    if (o.series_interval_s > 0.0 && t >= c_.next_series) {
      c_.next_series += o.series_interval_s;
      outputs_.add_series_row(state_.time, translational_energy(state_.particles), rotational_energy(state_.particles),
                              state_.contact_count(), drive_torque(setup_, state_.wall_loads), c_.last_angle);
    }
    if (o.vtk_interval_s > 0.0 && t >= c_.next_vtk) {
      c_.next_vtk += o.vtk_interval_s;
      const io::Snapshot snap = snapshot_of(state_);
      outputs_.write_vtk_frame(c_.vtk_index, snap);
      if (o.images) outputs_.write_frame_image(c_.vtk_index, snap, flow());
      ++c_.vtk_index;
    }
  }

  nlohmann::json base_summary() const {
    const TimestepReport& ts = setup_.timestep;
    nlohmann::json j;
    j["schema_version"] = output_schema_version;
    j["case"] = setup_.spec.info.name;
    j["grancal_version"] = GRANCAL_VERSION;
    j["particles"] = state_.particles.size();
    j["lost_particles"] = c_.lost;
    j["levelled_particles"] = c_.levelled_away;  // removed on purpose to meet the fill target
    j["fill_fraction"] = c_.fill_fraction;
    j["solid_fraction"] = c_.solid_fraction;
    j["fill_method"] = opt_.from_bed ? "bed"
                       : c_.placement == static_cast<std::int32_t>(Placement::Method::loose_random) ? "loose_random"
                                                                                                     : "lattice";
    j["settle_s"] = c_.settle_time;
    j["dt_s"] = ts.dt;
    j["rayleigh_time_s"] = ts.rayleigh_time;
    j["contact_time_s"] = ts.contact_time;
    j["dt_over_rayleigh"] = ts.dt_over_rayleigh();
    j["steps_per_contact"] = ts.steps_per_contact();
    j["simulated_s"] = c_.phase == Phase::done || c_.phase == Phase::rotate ? state_.time : 0.0;
    j["wall_s"] = c_.total_wall_s;
    j["particle_steps_per_s"] = c_.stepping_wall_s > 0.0 ? c_.particle_steps / c_.stepping_wall_s : 0.0;
    j["threads"] = omp_get_max_threads();
    j["rpm"] = setup_.spec.rotation.speed_rpm;
    j["froude"] = setup_.froude;
    j["critical_rpm"] = setup_.critical_rpm;
    j["drum_radius_m"] = setup_.drum_radius;
    j["start_tilt_deg"] = setup_.spec.rotation.start_tilt_deg;
    return j;
  }

  // The rotation's warnings about the walls (drum/facet_warning.hpp).
  std::optional<std::string> wall_warning() const {
    if (flow().samples().empty()) return std::nullopt;
    return facet_grip_warning(setup_, flow().summary().features.snapshot.wall_slip);
  }

  // A stage's speed, window and measurement (summary.json's "stages" of a speed ladder).
  nlohmann::json stage_json(std::size_t k) const {
    const RotationStage& st = stages_[k];
    const double rpm = setup_.stage_rpm[k];
    nlohmann::json j{{"stage", k + 1}, {"rpm", rpm}, {"start_s", st.start_s}, {"end_s", st.end_s},
                     {"early_stopped", st.early_stopped != 0}};
    const analysis::FlowAnalyzer& f = flows_[k];
    if (f.samples().empty()) {
      j["angle_deg"] = nullptr;
      j["regime"] = nullptr;
      return j;
    }
    const analysis::FlowSummary sum = f.summary();
    j["mean_drive_torque_N_m"] = outputs_.mean_torque(sum.headline.from_s, st.end_s);
    j.update(analysis::measurement_json(sum, analysis::direction_name(f.frame().horizontal() * sum.high_side)));
    return j;
  }

  nlohmann::json summary_json() const {
    nlohmann::json j = base_summary();
    j["early_stopped"] = c_.early_stopped;
    // what the early stop waited for (null without one): the reader of a run that ran its
    // full length sees what its window lacked
    j["early_stop"] = stderr_target_ > 0.0 ? nlohmann::json{{"standard_error_deg", stderr_target_},
                                                            {"min_cycles", setup_.spec.early_stop.min_cycles},
                                                            {"min_rotation_s", setup_.spec.early_stop.min_rotation_s}}
                                           : nlohmann::json(nullptr);
    if (setup_.stage_rpm.size() > 1) {
      // a speed ladder: the top-level measurement is the last stage's (the state the run ends in)
      const double rpm = setup_.stage_rpm[stages_.size() - 1];
      j["rpm"] = rpm;
      j["froude"] = setup_.froude * (rpm / setup_.stage_rpm.front()) * (rpm / setup_.stage_rpm.front());
      j["stages"] = nlohmann::json::array();
      for (std::size_t k = 0; k < stages_.size(); ++k) j["stages"].push_back(stage_json(k));
    }
    j["wall_facet_deg"] = std::isfinite(setup_.wall_facet_deg) ? nlohmann::json(setup_.wall_facet_deg) : nlohmann::json(nullptr);
    j["warnings"] = nlohmann::json::array();
    if (const auto w = wall_warning()) j["warnings"].push_back(*w);
    if (flow().samples().empty()) {
      j["mean_drive_torque_N_m"] = outputs_.mean_torque(0.0);
      j["angle_deg"] = nullptr;
      j["regime"] = nullptr;
      return j;
    }
    const analysis::FlowSummary f = flow().summary();
    // over the same window as the angle
    j["mean_drive_torque_N_m"] = outputs_.mean_torque(f.headline.from_s);
    j.update(analysis::measurement_json(f, analysis::direction_name(flow().frame().horizontal() * f.high_side)));
    return j;
  }

  void write_checkpoint() {
    const auto path = opt_.out_dir / "checkpoint.bin";
    write_file_atomically(path, [&](std::ostream& out) {
      BinaryWriter w(out);
      w.value(checkpoint_magic);
      w.value(checkpoint_version);
      w.value(case_hash(setup_));
      // the wall time so far, this session's included: a run killed after this checkpoint and
      // resumed from it reports what its result cost, not only the sessions that ended cleanly
      RunCounters saved = c_;
      saved.total_wall_s += seconds_since(session_start_);
      w.value(saved);
      write_state(w, state_);
      outputs_.save(w);
      static_assert(std::is_trivially_copyable_v<analysis::FlowSample> && std::is_trivially_copyable_v<RotationStage>);
      w.vector(stages_);
      w.value<std::uint64_t>(flows_.size());
      for (const analysis::FlowAnalyzer& f : flows_) w.vector(f.samples());
      w.checksum();
    });
  }

  void load_checkpoint() {
    const auto path = opt_.out_dir / "checkpoint.bin";
    std::ifstream in(path, std::ios::binary);
    if (!in || !std::filesystem::is_regular_file(path))
      throw Error("--resume: no checkpoint at " + path.string() + " (the run finished, or never wrote one)");
    LoadedCheckpoint loaded = read_run_checkpoint(in, path.string(), setup_, opt_.out_dir);
    c_ = loaded.counters;
    state_ = std::move(loaded.state);
    outputs_ = std::move(loaded.outputs);
    stages_ = std::move(loaded.stages);
    flows_.clear();
    for (std::size_t k = 0; k < loaded.samples.size(); ++k) {
      flows_.emplace_back(geometry_of(setup_), flow_settings(setup_, stderr_target_, setup_.stage_rpm[k]));
      flows_.back().restore(loaded.samples[k]);
    }
    log::info("resumed from {} at phase {}, t = {:.6g} s", path.string(), static_cast<int>(c_.phase), state_.time);
  }

  const DrumSetup& setup_;
  RunOptions opt_;
  Clock::time_point session_start_ = Clock::now();  // this session's start (run())
  RunOutputs outputs_;
  ProgressReporter progress_;
  double stderr_target_;
  std::vector<analysis::FlowAnalyzer> flows_;  // per rotation stage; one before the rotation starts
  std::vector<RotationStage> stages_;          // started so far
  State state_;
  RunCounters c_;
};

}  // namespace

void request_stop() { g_stop.store(true); }

void check_run_checkpoint(std::istream& in, const std::string& name, const DrumSetup& setup) {
  (void)read_run_checkpoint(in, name, setup, std::filesystem::temp_directory_path());
}

RunResult run_drum(const DrumSetup& setup, const RunOptions& options) {
  g_stop.store(false);
  std::filesystem::create_directories(options.out_dir);
  DrumRun run(setup, options);
  return run.run();
}

}  // namespace grancal::drum
