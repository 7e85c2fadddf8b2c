#include "grancal/campaign/executor.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <thread>

#include "grancal/campaign/child_process.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {

SlotPlan plan_slots(int cores, int jobs_wanted, int threads_wanted, int jobs_left) {
  cores = std::max(1, cores);
  SlotPlan p;
  if (threads_wanted > 0 && jobs_wanted > 0) p = {jobs_wanted, threads_wanted};
  else if (threads_wanted > 0) p = {std::max(1, cores / threads_wanted), threads_wanted};
  else if (jobs_wanted > 0) p = {jobs_wanted, std::max(1, cores / jobs_wanted)};
  else {
    const int runs = std::clamp(jobs_left, 1, cores);
    p = {runs, std::max(1, cores / runs)};
  }
  return p;
}

ProgressReporter::ProgressReporter(int parallel, double interval_s) : parallel_(std::max(1, parallel)), interval_s_(interval_s) {}

void ProgressReporter::job_finished(const Job& job, double wall_s) {
  wall_sum_ += wall_s;
  runs_finished_ += job.runs();
}

std::optional<double> ProgressReporter::eta_s(int runs_left) const {
  if (runs_finished_ == 0) return std::nullopt;
  return wall_sum_ / runs_finished_ * runs_left / parallel_;
}

namespace {
std::string duration_text(double s) {
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}
}  // namespace

void ProgressReporter::report(const Progress& p, int runs_left, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  const std::optional<double> left = eta_s(runs_left);
  const std::string eta = left ? duration_text(*left) : "unknown";
  // a search's total is its budget: the ETA is then the longest it can take
  log::info("progress: {}/{}{} runs done, {} running, {} failed{}; ETA {}{}{}", p.done, p.search ? "at most " : "", p.total,
            p.running, p.failed, p.skipped > 0 ? fmt::format(" ({} from earlier sessions)", p.skipped) : "",
            p.search && left ? "at most " : "", eta, p.search && left ? " (the budget spent; the design may stop earlier)" : "");
}

namespace {

struct RunningJob {
  Job job;
  ChildProcess child;
  std::chrono::steady_clock::time_point start;
  bool continued = false;  // from the checkpoint an earlier (killed or stopped) try left
};

RunningJob start_job(Job job, const LocalOptions& options) {
  const bool resume = prepare_job(job);
  if (resume) log::info("{} continues from the checkpoint its earlier try left ({})", job.label(), checkpoint_file(job).string());
  const auto args = child_arguments(job, {options.slots.threads_per_run, options.checkpoint_every_s}, resume);
  ChildProcess child = ChildProcess::start(options.exe, args, working_dir(job) / "run.log", resume);
  log::debug("started {} (pid {})", job.label(), child.pid());
  return {std::move(job), child, std::chrono::steady_clock::now(), resume};
}

// Ctrl-C (SIGINT) or SIGTERM (a cluster's scheduler before its SIGKILL) while a local campaign
// runs: the runs in flight are asked to write their checkpoints and stop, and the campaign
// ends with a resume hint. A second signal ends the process at once (SA_RESETHAND).
std::atomic<int> g_signal{0};
extern "C" void on_campaign_signal(int sig) { g_signal.store(sig); }

class SignalGuard {
 public:
  SignalGuard() {
    g_signal.store(0);
    struct sigaction a = {};
    a.sa_handler = on_campaign_signal;
    sigemptyset(&a.sa_mask);
    a.sa_flags = SA_RESETHAND;
    ::sigaction(SIGINT, &a, &old_int_);
    ::sigaction(SIGTERM, &a, &old_term_);
  }
  ~SignalGuard() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

// Stops the runs in flight after a signal: each is sent SIGINT and waited for. A run that
// still finished is recorded; the others are not (each keeps its checkpoint for --resume).
[[noreturn]] void stop_on_signal(std::vector<RunningJob>& running, CampaignDriver& driver, int sig,
                                 const std::string& resume_command) {
  const char* name = sig == SIGTERM ? "SIGTERM" : "SIGINT";
  log::warn("{}: asking the {} run(s) in flight to write their checkpoints and stop", name, running.size());
  for (RunningJob& r : running) r.child.interrupt();
  int kept = 0;
  for (RunningJob& r : running) {
    const int status = r.child.wait();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    if (status == 0) {
      driver.finish(r.job, finish_job(r.job, status, wall));
      continue;
    }
    if (!r.job.resume_args.empty() && std::filesystem::exists(checkpoint_file(r.job))) ++kept;
  }
  running.clear();
  throw Error(fmt::format("interrupted ({}): {} run(s) in flight kept their checkpoints; continue with: {}", name, kept,
                          resume_command.empty() ? "grancal calibrate CAMPAIGN --out DIR --resume" : resume_command));
}

// Collects finished children; returns how many finished. A continued run that failed is
// started again from nothing instead (prepare_job).
int reap_finished(std::vector<RunningJob>& running, CampaignDriver& driver, ProgressReporter& progress,
                  const LocalOptions& options) {
  int finished = 0;
  std::vector<Job> again;
  for (auto it = running.begin(); it != running.end();) {
    const std::optional<int> status = it->child.poll();
    if (!status) {
      ++it;
      continue;
    }
    if (it->continued && *status != 0) {
      log::warn("{}: its continuation from the checkpoint failed ({}: {}); starting it again from nothing", it->job.label(),
                *status > 128 ? fmt::format("signal {}", *status - 128) : fmt::format("exit status {}", *status),
                last_error_line(it->job));
      discard_checkpoint(it->job);
      again.push_back(std::move(it->job));
      it = running.erase(it);
      continue;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
    const JobOutcome outcome = finish_job(it->job, *status, wall);
    driver.finish(it->job, outcome);
    progress.job_finished(it->job, wall_cost_s(outcome));
    it = running.erase(it);
    ++finished;
  }
  for (Job& job : again) running.push_back(start_job(std::move(job), options));
  return finished;
}

}  // namespace

void run_local(CampaignDriver& driver, const LocalOptions& options) {
  log::info("running {} jobs at once, {} threads each", options.slots.runs_at_once, options.slots.threads_per_run);
  ProgressReporter progress(options.slots.runs_at_once);
  driver.set_parallel(options.slots.runs_at_once);
  std::vector<RunningJob> running;
  bool report_due = false;  // a job finished: report once the freed workers have their next jobs
  const SignalGuard signals;
  try {
    while (!driver.complete()) {
      if (const int sig = g_signal.load()) stop_on_signal(running, driver, sig, options.resume_command);
      while (static_cast<int>(running.size()) < options.slots.runs_at_once) {
        std::optional<Job> job = driver.next_job();
        if (!job) break;
        running.push_back(start_job(std::move(*job), options));
      }
      if (report_due) progress.report(driver.progress(), driver.jobs_left());
      report_due = false;
      if (running.empty()) {
        if (driver.complete()) break;
        throw Error("campaign stalled: no job is ready and none is running");
      }
      if (reap_finished(running, driver, progress, options) > 0) report_due = true;
      else std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (...) {
    for (RunningJob& r : running) r.child.kill();
    throw;
  }
  progress.report(driver.progress(), 0, true);
}

}  // namespace grancal::campaign
