#include "grancal/campaign/driver.hpp"

#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {

CampaignDriver::CampaignDriver(const CampaignSpec& spec, Store& store, std::filesystem::path out, bool retry_failed)
    : spec_(spec), store_(store), out_(std::move(out)), source_(make_point_source(spec)) {
  restore_from_store(retry_failed);
  progress_.total = source_->planned() * static_cast<int>(spec_.conditions.size()) - not_run_;
  progress_.search = spec_.design.kind == DesignKind::surrogate || spec_.design.kind == DesignKind::sequential;
  if (spec_.experiment.reuse_beds)
    log::info("settled beds are reused: one fill per parameter set, shared by its {} speeds (the fill does not depend on "
              "the drum speed)", spec_.conditions.size());
  if (spec_.experiment.speed_ladder)
    log::info("speed ladder: one run per parameter set through its speeds, lowest first (each held until its angle is "
              "steady and measured, then stepped up)");
}

int CampaignDriver::run_number(int point, std::size_t condition) const {
  return (point - 1) * static_cast<int>(spec_.conditions.size()) + static_cast<int>(condition) + 1;
}

void CampaignDriver::restore_from_store(bool retry_failed) {
  for (RunRecord& r : store_.runs()) {
    if (r.status != "ok" && retry_failed) continue;
    (r.status == "ok" ? progress_.done : progress_.failed) += 1;
    ++progress_.skipped;
    stored_.emplace(r.run, std::move(r));
  }
  if (!stored_.empty()) log::info("resume: {} runs finished earlier are kept and not run again", stored_.size());
  if (!source_->replays_incomplete()) return;
  std::map<int, SetState> found;
  for (const auto& [run, r] : stored_) {
    SetState& s = found[r.point];
    s.set = {r.point, r.params};
    s.records.resize(spec_.conditions.size());
    for (std::size_t c = 0; c < spec_.conditions.size(); ++c)
      if (run == run_number(r.point, c)) s.records[c] = r;
  }
  // sets handed out whose runs had not finished: in flight, with no run yet
  for (const StoredSet& set : store_.sets()) {
    if (found.count(set.point)) continue;
    SetState& s = found[set.point];
    s.set = {set.point, set.params};
    s.records.assign(spec_.conditions.size(), std::nullopt);
  }
  for (auto& [point, s] : found) {
    const bool complete = set_complete(s);
    std::vector<RunRecord> recs;
    for (const auto& r : s.records) if (r) recs.push_back(*r);
    if (!source_->restore(s.set, recs, complete)) continue;
    s.evaluated = complete;
    if (complete) not_run_ += static_cast<int>(s.records.size() - recs.size());  // a screened-out set's other speeds
    if (!complete) resumed_sets_.push_back(point);
    sets_.emplace(point, std::move(s));
  }
  source_->restored();
  if (!resumed_sets_.empty())
    log::info("resume: set(s) {} were in flight; what they lack runs first", fmt::join(resumed_sets_, ", "));
}

bool CampaignDriver::pull_set() {
  if (!resumed_sets_.empty()) {
    const int point = resumed_sets_.front();
    resumed_sets_.pop_front();
    schedule(sets_.at(point));
    return true;
  }
  std::optional<ParameterSet> set = source_->next();
  if (!set) return false;
  store_.record_set(set->point, set->values);  // before any of its runs: a resume finds it in flight
  SetState& s = sets_[set->point];
  s.set = *set;
  s.records.assign(spec_.conditions.size(), std::nullopt);
  for (std::size_t c = 0; c < spec_.conditions.size(); ++c) {
    auto it = stored_.find(run_number(set->point, c));
    if (it != stored_.end()) s.records[c] = it->second;
  }
  schedule(s);
  return true;
}

Job CampaignDriver::make_job(JobKind kind, const SetState& s, std::size_t condition, bool from_bed) const {
  Job job;
  job.kind = kind;
  job.point = s.set.point;
  job.params = s.set.values;
  job.from_bed = from_bed;
  if (kind == JobKind::settle) {
    job.dir = bed_dir(out_, s.set.point);
  } else {
    job.run = run_number(s.set.point, condition);
    job.rpm = spec_.conditions[condition].rpm;
    job.dir = run_dir(out_, job.run);
  }
  job.args = job_arguments(spec_, job, out_);
  job.resume_args = resume_arguments(spec_, job);
  return job;
}

std::optional<std::size_t> CampaignDriver::screening_condition() const {
  if (!(spec_.design.screen_deg > 0.0) || !spec_.design.screen_rpm) return std::nullopt;
  for (std::size_t c = 0; c < spec_.conditions.size(); ++c)
    if (spec_.conditions[c].rpm == *spec_.design.screen_rpm) return c;
  return std::nullopt;
}

bool CampaignDriver::screened_out(const SetState& s) const {
  const std::optional<std::size_t> c = screening_condition();
  if (!c || !s.records[*c] || s.records[*c]->status != "ok") return false;
  return std::fabs(s.records[*c]->angle.mean - spec_.conditions[*c].angle_deg) > spec_.design.screen_deg;
}

bool CampaignDriver::set_complete(const SetState& s) const {
  return screened_out(s) || std::all_of(s.records.begin(), s.records.end(), [](const auto& r) { return r.has_value(); });
}

void CampaignDriver::schedule(SetState& s) {
  std::vector<std::size_t> missing;
  for (std::size_t c = 0; c < s.records.size(); ++c) if (!s.records[c]) missing.push_back(c);
  if (missing.empty() || screened_out(s)) {
    check_evaluated(s);
    return;
  }
  // screening: the screening speed alone first; the others once it has passed (record_run)
  if (const std::optional<std::size_t> c = screening_condition(); c && !s.records[*c]) missing = {*c};
  if (spec_.experiment.reuse_beds && !s.bed_ready && std::filesystem::exists(bed_file(out_, s.set.point))) {
    const std::string why_not = bed_mismatch(make_job(JobKind::settle, s, 0, false));
    if (why_not.empty()) {
      s.bed_ready = true;
      log::info("set {}: reusing the settled bed {} left by an earlier session", s.set.point, bed_file(out_, s.set.point).string());
    } else {
      log::warn("set {}: the settled bed {} is not reused and is filled again: {}", s.set.point,
                bed_file(out_, s.set.point).string(), why_not);
    }
  }
  if (spec_.experiment.reuse_beds && !s.bed_ready) {
    ready_.push_back(make_job(JobKind::settle, s, 0, false));
    return;
  }
  if (spec_.experiment.speed_ladder) {
    std::vector<double> rpms;
    for (std::size_t c : missing) rpms.push_back(spec_.conditions[c].rpm);
    std::sort(rpms.begin(), rpms.end());
    rpms.erase(std::unique(rpms.begin(), rpms.end()), rpms.end());
    if (rpms.size() > 1) {
      ready_.push_back(make_ladder_job(s, missing, rpms));
      return;
    }
  }
  for (std::size_t c : missing) ready_.push_back(make_job(JobKind::run, s, c, spec_.experiment.reuse_beds));
}

Job CampaignDriver::make_ladder_job(const SetState& s, const std::vector<std::size_t>& missing,
                                    const std::vector<double>& rpms) const {
  Job job;
  job.kind = JobKind::ladder;
  job.point = s.set.point;
  job.params = s.set.values;
  job.from_bed = spec_.experiment.reuse_beds;
  job.ladder_rpm = rpms;
  for (std::size_t c : missing) {
    job.ladder_runs.push_back(run_number(s.set.point, c));
    const auto at = std::find(rpms.begin(), rpms.end(), spec_.conditions[c].rpm) - rpms.begin();
    job.ladder_stage.push_back(static_cast<int>(at));
    if (at == 0 && job.run == 0) job.run = job.ladder_runs.back();
  }
  job.rpm = rpms.front();
  job.dir = run_dir(out_, job.run);  // the folder of the run at the lowest speed holds the ladder's outputs
  job.args = job_arguments(spec_, job, out_);
  job.resume_args = resume_arguments(spec_, job);
  return job;
}

std::optional<Job> CampaignDriver::next_job() {
  while (ready_.empty() && pull_set()) {}
  if (ready_.empty()) return std::nullopt;
  Job job = std::move(ready_.front());
  ready_.pop_front();
  ++in_flight_;
  progress_.running = in_flight_;
  return job;
}

void CampaignDriver::finish(const Job& job, const JobOutcome& outcome) {
  --in_flight_;
  progress_.running = in_flight_;
  SetState& s = sets_.at(job.point);
  if (job.kind == JobKind::settle) {
    const auto missing = std::count_if(s.records.begin(), s.records.end(), [](const auto& r) { return !r.has_value(); });
    if (outcome.ok) {
      s.bed_ready = true;
      beds_saved_ += static_cast<int>(missing) - 1;
      log::info("set {}: bed settled in {:.1f} s; its {} speeds start from it ({} fills saved so far)", s.set.point,
                outcome.wall_s, missing, beds_saved_);
      schedule(s);
      return;
    }
    log::warn("set {}: the fill failed ({}); its runs are recorded as failed", s.set.point, outcome.message);
    for (std::size_t c = 0; c < s.records.size(); ++c) {
      if (s.records[c]) continue;
      RunRecord r = record_from_outcome(make_job(JobKind::run, s, c, false), outcome);
      r.message = "fill failed: " + outcome.message;
      record_run(s, c, std::move(r));
    }
    return;
  }
  if (job.kind == JobKind::ladder) {
    for (RunRecord& r : records_from_ladder(job, outcome)) {
      const auto c = static_cast<std::size_t>(r.run - run_number(job.point, 0));
      record_run(s, c, std::move(r));
    }
    return;
  }
  const auto c = static_cast<std::size_t>(job.run - run_number(job.point, 0));
  record_run(s, c, record_from_outcome(job, outcome));
}

void CampaignDriver::record_run(SetState& s, std::size_t condition, RunRecord record) {
  store_.record(record);
  if (record.status == "ok") ++progress_.done;
  else {
    ++progress_.failed;
    log::warn("run {} (set {}, {} rpm) failed: {}", record.run, record.point, record.rpm, record.message);
  }
  s.records[condition] = std::move(record);
  const std::optional<std::size_t> screen = screening_condition();
  if (screen && condition == *screen) {
    const Condition& c = spec_.conditions[condition];
    const RunRecord& r = *s.records[condition];
    const auto not_run = std::count_if(s.records.begin(), s.records.end(), [](const auto& x) { return !x.has_value(); });
    if (screened_out(s))
      log::info("set {}: screened out at {} rpm: {:.2f} deg against the measured {} (more than {} deg off); its other "
                "{} speed(s) are not run", s.set.point, c.rpm, r.angle.mean, c.angle_deg, spec_.design.screen_deg, not_run);
    else
      schedule(s);  // passed (or failed): the other speeds
  }
  check_evaluated(s);
  if (on_recorded_) on_recorded_();
}

void CampaignDriver::check_evaluated(SetState& s) {
  if (s.evaluated) return;
  if (!set_complete(s)) return;
  s.evaluated = true;
  std::vector<RunRecord> recs;
  for (const auto& r : s.records) if (r) recs.push_back(*r);
  progress_.total -= static_cast<int>(s.records.size() - recs.size());  // runs a screened-out set does not make
  source_->evaluated(s.set, recs);
}

bool CampaignDriver::complete() const {
  return in_flight_ == 0 && ready_.empty() && resumed_sets_.empty() && source_->exhausted();
}

int CampaignDriver::jobs_left() const {
  return std::max(0, progress_.total - progress_.done - progress_.failed);
}

}  // namespace grancal::campaign
