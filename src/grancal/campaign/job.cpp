#include "grancal/campaign/job.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>

#include "grancal/campaign/store.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"

namespace grancal::campaign {

std::string Job::label() const {
  if (kind == JobKind::settle) return fmt::format("fill of set {}", point);
  if (kind == JobKind::ladder) return fmt::format("speed ladder of set {} (runs {})", point, fmt::join(ladder_runs, ", "));
  return fmt::format("run {}", run);
}

int Job::runs() const {
  if (kind == JobKind::settle) return 0;
  return kind == JobKind::ladder ? static_cast<int>(ladder_runs.size()) : 1;
}

namespace {
const char* kind_name(JobKind k) { return k == JobKind::settle ? "settle" : k == JobKind::ladder ? "ladder" : "run"; }
JobKind kind_from(const std::string& name) {
  if (name == "settle") return JobKind::settle;
  if (name == "ladder") return JobKind::ladder;
  if (name == "run") return JobKind::run;
  throw Error("job: unknown kind '" + name + "'");
}
}  // namespace

nlohmann::json to_json(const Job& job) {
  return {{"kind", kind_name(job.kind)},
          {"run", job.run},
          {"point", job.point},
          {"rpm", job.rpm},
          {"ladder_rpm", job.ladder_rpm},
          {"ladder_runs", job.ladder_runs},
          {"ladder_stage", job.ladder_stage},
          {"params", job.params},
          {"from_bed", job.from_bed},
          {"dir", job.dir.string()},
          {"args", job.args},
          {"resume_args", job.resume_args}};
}

Job job_from_json(const nlohmann::json& j) {
  Job job;
  job.kind = kind_from(j.at("kind").get<std::string>());
  job.run = j.at("run").get<int>();
  job.point = j.at("point").get<int>();
  job.rpm = j.at("rpm").get<double>();
  job.ladder_rpm = j.at("ladder_rpm").get<std::vector<double>>();
  job.ladder_runs = j.at("ladder_runs").get<std::vector<int>>();
  job.ladder_stage = j.at("ladder_stage").get<std::vector<int>>();
  job.params = j.at("params").get<std::vector<double>>();
  job.from_bed = j.at("from_bed").get<bool>();
  job.dir = j.at("dir").get<std::string>();
  job.args = j.at("args").get<std::vector<std::string>>();
  job.resume_args = j.at("resume_args").get<std::vector<std::string>>();
  return job;
}

double wall_cost_s(const JobOutcome& o) {
  const auto w = o.summary.is_object() ? o.summary.find("wall_s") : o.summary.end();
  return o.summary.is_object() && w != o.summary.end() && w->is_number() ? w->get<double>() : o.wall_s;
}

nlohmann::json to_json(const JobOutcome& o) {
  return {{"ok", o.ok}, {"message", o.message}, {"wall_s", o.wall_s}, {"summary", o.summary}};
}

JobOutcome outcome_from_json(const nlohmann::json& j) {
  return {j.at("ok").get<bool>(), j.at("message").get<std::string>(), j.at("wall_s").get<double>(), j.at("summary")};
}

std::filesystem::path run_dir(const std::filesystem::path& out, int run) { return out / "runs" / fmt::format("run_{:04d}", run); }
std::filesystem::path bed_dir(const std::filesystem::path& out, int point) { return out / "beds" / fmt::format("set_{:03d}", point); }
std::filesystem::path bed_file(const std::filesystem::path& out, int point) { return bed_dir(out, point) / "settled_bed.bin"; }
std::filesystem::path checkpoint_file(const Job& job) { return job.dir / "checkpoint.bin"; }

namespace {

constexpr const char* fill_record_name = "fill.json";
constexpr const char* run_record_name = "job.json";

std::string number(double v) { return fmt::format("{}", v); }

// Deterministic per-run numbers for the synthetic experiment, so that a resumed campaign
// reproduces what an uninterrupted one gives (splitmix64 of seed and run).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

void add_parameter_settings(const CampaignSpec& spec, const Job& job, std::vector<std::string>& a) {
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const Parameter& p = spec.parameters[i];
    a.insert(a.end(), {"--set", p.key + "=" + number(job.params[i])});
    for (const std::string& k : p.tied) a.insert(a.end(), {"--set", k + "=" + number(job.params[i])});
  }
}

std::vector<std::string> drum_arguments(const CampaignSpec& spec, const Job& job, const std::filesystem::path& out) {
  std::vector<std::string> a{"run", spec.base_case->string()};
  add_parameter_settings(spec, job, a);
  if (job.kind == JobKind::settle) {
    a.push_back("--settle-only");
    return a;
  }
  a.insert(a.end(), {"--set", spec.experiment.speed_key + "=" + number(job.rpm)});
  if (job.kind == JobKind::ladder) {
    std::vector<std::string> up;
    for (std::size_t k = 1; k < job.ladder_rpm.size(); ++k) up.push_back(number(job.ladder_rpm[k]));
    a.insert(a.end(), {"--set", fmt::format("{}=[{}]", ladder_key, fmt::join(up, ", "))});
  }
  if (job.from_bed) a.insert(a.end(), {"--from-bed", bed_file(out, job.point).string()});
  if (spec.experiment.early_stop_stderr) a.insert(a.end(), {"--early-stop-stderr", number(*spec.experiment.early_stop_stderr)});
  return a;
}

std::vector<std::string> synthetic_arguments(const CampaignSpec& spec, const Job& job, const std::filesystem::path& out) {
  const Synthetic& s = spec.experiment.synthetic;
  std::vector<std::string> a{"synthetic-run", "--angle", s.angle_formula};
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    a.insert(a.end(), {"--var", spec.parameters[i].name + "=" + number(job.params[i])});
  if (!s.fail_when.empty()) a.insert(a.end(), {"--fail-when", s.fail_when});
  if (!s.slipping_when.empty() && job.kind == JobKind::run) a.insert(a.end(), {"--slipping-when", s.slipping_when});
  if (job.kind == JobKind::settle) {
    a.insert(a.end(), {"--settle-only", "--duration", number(s.settle_s)});
    return a;
  }
  // a ladder's stages: each with the noise seed of the (first) run it gives, as separate runs have
  const std::vector<double> rpms = job.kind == JobKind::ladder ? job.ladder_rpm : std::vector<double>{job.rpm};
  double duration = 0.0;
  for (std::size_t k = 0; k < rpms.size(); ++k) {
    int run = job.run;
    if (job.kind == JobKind::ladder)
      for (std::size_t i = 0; i < job.ladder_runs.size(); ++i)
        if (job.ladder_stage[i] == static_cast<int>(k)) {
          run = job.ladder_runs[i];
          break;
        }
    const std::uint64_t h = mix(spec.seed * 1000003ull + static_cast<std::uint64_t>(run));
    const double frac = static_cast<double>(h >> 11) * 0x1.0p-53;
    duration += s.duration_lo_s + (s.duration_hi_s - s.duration_lo_s) * frac;
    a.insert(a.end(), {"--rpm", number(rpms[k]), "--seed", std::to_string(h)});
  }
  a.insert(a.end(), {"--noise-deg", number(s.noise_deg), "--duration", number(duration)});
  if (job.from_bed) a.insert(a.end(), {"--from-bed", bed_file(out, job.point).string()});
  return a;
}

double number_field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) throw Error(std::string("summary.json: missing number '") + key + "'");
  return j[key].get<double>();
}

}  // namespace

std::vector<std::string> job_arguments(const CampaignSpec& spec, const Job& job, const std::filesystem::path& out) {
  return spec.experiment.kind == ExperimentKind::drum ? drum_arguments(spec, job, out) : synthetic_arguments(spec, job, out);
}

std::filesystem::path working_dir(const Job& job) {
  return job.kind == JobKind::settle ? std::filesystem::path(job.dir.string() + ".partial") : job.dir;
}

std::string bed_mismatch(const Job& settle_job) {
  const std::filesystem::path path = settle_job.dir / fill_record_name;
  std::ifstream in(path);
  if (!in) return "it has no " + std::string(fill_record_name) + " (an older grancal's fill)";
  try {
    const nlohmann::json record = nlohmann::json::parse(in);
    const auto args = record.at("args").get<std::vector<std::string>>();
    if (args != settle_job.args)
      return fmt::format("it was filled with other settings ({}: {}; this set: {})", path.string(), fmt::join(args, " "),
                         fmt::join(settle_job.args, " "));
  } catch (const nlohmann::json::exception& e) {
    return fmt::format("its {} is unreadable ({})", path.string(), e.what());
  }
  return "";
}

std::vector<std::string> resume_arguments(const CampaignSpec& spec, const Job& job) {
  if (spec.experiment.kind != ExperimentKind::drum || job.kind == JobKind::settle) return {};
  // the case and every --set as the run was started, so the child checks that its checkpoint
  // is of this case (its hash); the bed is in the checkpoint
  std::vector<std::string> a;
  for (std::size_t i = 0; i < job.args.size(); ++i) {
    if (job.args[i] == "--from-bed" && i + 1 < job.args.size()) ++i;
    else a.push_back(job.args[i]);
  }
  a.insert(a.end(), {"--resume", job.dir.string()});
  return a;
}

std::vector<std::string> child_arguments(const Job& job, const ChildSettings& child, bool resume) {
  std::vector<std::string> a = resume ? job.resume_args : job.args;
  if (!resume) a.insert(a.end(), {"--out", working_dir(job).string()});
  a.insert(a.end(), {"--threads", std::to_string(child.threads)});
  if (!job.resume_args.empty()) a.insert(a.end(), {"--checkpoint-every", number(child.checkpoint_every_s)});
  return a;
}

namespace {

nlohmann::json run_record(const Job& job) { return {{"args", job.args}, {"grancal", GRANCAL_VERSION}}; }

// Whether the run's folder holds a killed child's checkpoint of this very job.
bool resumable(const Job& job) {
  if (job.resume_args.empty()) return false;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(checkpoint_file(job), ec)) return false;
  std::ifstream in(job.dir / run_record_name);
  const nlohmann::json record = nlohmann::json::parse(in, nullptr, false);
  return !record.is_discarded() && record == run_record(job);
}

}  // namespace

void discard_checkpoint(const Job& job) {
  std::error_code ec;
  std::filesystem::remove(checkpoint_file(job), ec);
}

std::string last_error_line(const Job& job) {
  std::ifstream in(working_dir(job) / "run.log");
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
    if (line.find("error:") != std::string::npos) error = line;
  }
  return error.empty() ? last : error;
}

bool prepare_job(const Job& job) {
  if (resumable(job)) return true;
  const std::filesystem::path dir = working_dir(job);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (!job.resume_args.empty()) write_file_atomically(dir / run_record_name, run_record(job).dump(2) + "\n");
  return false;
}

JobOutcome finish_job(const Job& job, int exit_status, double wall_s) {
  JobOutcome o;
  o.wall_s = wall_s;
  const std::filesystem::path dir = working_dir(job);
  if (exit_status != 0) {
    o.message = exit_status > 128 ? fmt::format("killed by signal {}", exit_status - 128) : fmt::format("exit status {}", exit_status);
    o.message += " (log: " + (dir / "run.log").string() + ")";
    if (job.kind != JobKind::settle) discard_checkpoint(job);  // a retry starts afresh, not from where this try failed
    return o;
  }
  if (job.kind == JobKind::settle) {
    if (!std::filesystem::exists(dir / "settled_bed.bin")) {
      o.message = "the fill wrote no settled_bed.bin in " + dir.string();
      return o;
    }
    const nlohmann::json record = {{"point", job.point}, {"values", job.params}, {"args", job.args}};
    write_file_atomically(dir / fill_record_name, record.dump(2) + "\n");
    std::filesystem::remove_all(job.dir);
    std::filesystem::rename(dir, job.dir);
    o.ok = true;
    return o;
  }
  std::ifstream in(dir / "summary.json");
  if (!in) {
    o.message = "no summary.json in " + dir.string();
    return o;
  }
  try {
    o.summary = nlohmann::json::parse(in);
    o.ok = true;
  } catch (const nlohmann::json::exception& e) {
    o.message = std::string("unreadable summary.json: ") + e.what();
  }
  return o;
}

namespace {

// The measurement of one run (a summary.json, or one stage of a ladder's) into r; `top` gives
// what the whole child reports (times, particles). Throws for a missing required field.
void read_measurement(RunRecord& r, const nlohmann::json& s, const nlohmann::json& top) {
  const nlohmann::json& a = s.at("angle_deg");
  r.angle = {number_field(a, "mean"), number_field(a, "std"), number_field(a, "stderr"),
             number_field(a, "upper"), number_field(a, "lower"), static_cast<int>(number_field(a, "samples"))};
  r.regime = s.value("regime", "");
  // null when the run's window is not a tested steady state (docs/MEASUREMENT.md: the angle is
  // then averaged from the first avalanche + 0.1 s, or after the rise)
  const auto steady = s.find("steady_from_s");
  r.steady_from_s = steady != s.end() && steady->is_number() ? steady->get<double>() : NAN;
  // the further observables a condition may measure (campaign_spec.hpp); null or absent: NaN
  auto optional_number = [](const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : NAN;
  };
  if (const auto f = s.find("features"); f != s.end() && f->is_object()) r.curvature = optional_number(*f, "curvature_normalized");
  r.first_avalanche_deg = optional_number(s, "first_avalanche_angle_deg");
  r.simulated_s = top.value("simulated_s", 0.0);
  r.wall_s = top.value("wall_s", r.wall_s);
  r.particles = top.value("particles", 0L);
  r.lost_particles = top.value("lost_particles", 0L);
  r.status = "ok";
}

RunRecord failed_record(const Job& job, int run, double rpm, const JobOutcome& o) {
  RunRecord r;
  r.run = run;
  r.point = job.point;
  r.rpm = rpm;
  r.params = job.params;
  r.bed_reused = job.from_bed;
  r.wall_s = o.wall_s;
  r.grancal_version = GRANCAL_VERSION;
  r.status = "failed";
  r.message = o.message;
  return r;
}

}  // namespace

RunRecord record_from_outcome(const Job& job, const JobOutcome& o) {
  RunRecord r = failed_record(job, job.run, job.rpm, o);
  if (!o.ok) return r;
  try {
    read_measurement(r, o.summary, o.summary);
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = std::string("bad summary.json: ") + e.what();
  }
  return r;
}

std::vector<RunRecord> records_from_ladder(const Job& job, const JobOutcome& o) {
  std::vector<RunRecord> out;
  for (std::size_t i = 0; i < job.ladder_runs.size(); ++i) {
    const auto stage = static_cast<std::size_t>(job.ladder_stage[i]);
    RunRecord r = failed_record(job, job.ladder_runs[i], job.ladder_rpm.at(stage), o);
    if (o.ok) {
      try {
        const nlohmann::json& st = o.summary.at("stages").at(stage);
        if (number_field(st, "rpm") != r.rpm) throw Error(fmt::format("stage {} ran at {} rpm, not {}", stage + 1, st["rpm"].dump(), r.rpm));
        read_measurement(r, st, o.summary);
        r.message = fmt::format("speed ladder stage {} of {}", stage + 1, job.ladder_rpm.size());
        // the ladder's wall and simulated time are the whole set's; each run carries its share
        r.wall_s /= static_cast<double>(job.ladder_runs.size());
        r.simulated_s = number_field(st, "end_s") - number_field(st, "start_s");
      } catch (const std::exception& e) {
        r.status = "failed";
        r.message = std::string("bad summary.json: ") + e.what();
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace grancal::campaign
