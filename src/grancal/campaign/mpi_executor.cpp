#include "grancal/campaign/mpi_executor.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "grancal/campaign/child_process.hpp"
#include "grancal/campaign/executor.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {
namespace {

enum Tag : int { kReady = 1, kResult = 2, kJob = 3, kStop = 4 };

void send_text(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

struct Message {
  int source = 0;
  int tag = 0;
  std::string text;
};

// Waits for a message without spinning a core: MPI_Iprobe, then a short sleep.
Message receive(int source) {
  MPI_Status status;
  int flag = 0;
  for (;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(static_cast<std::size_t>(count), '\0')};
  MPI_Recv(m.text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

}  // namespace

bool MpiSession::launched_by_mpirun() { return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE"); }

MpiSession::MpiSession() {
  if (!launched_by_mpirun()) return;
  MPI_Init(nullptr, nullptr);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (active_) MPI_Finalize();
}

bool MpiSession::agree(bool ok) const {
  if (!active_) return ok;
  int flag = ok ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag != 0;
}

void MpiSession::abort(int code) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

int worker_threads(int threads_wanted) {
  if (threads_wanted > 0) return threads_wanted;
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int ranks_here = local ? std::max(1, std::atoi(local)) : 1;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / ranks_here);
}

void run_mpi_coordinator(CampaignDriver& driver, const MpiSession& mpi) {
  const int workers = mpi.size() - 1;
  if (workers < 1) throw Error("an MPI campaign needs at least 2 ranks (1 coordinator, 1 or more workers)");
  log::info("MPI: rank 0 coordinates {} workers", workers);
  ProgressReporter progress(workers);
  driver.set_parallel(workers);
  std::vector<int> idle;
  std::map<int, Job> in_flight;  // worker rank -> its job
  bool report_due = false;       // a job finished: report once the freed worker has its next job
  for (;;) {
    while (!idle.empty()) {
      std::optional<Job> job = driver.next_job();
      if (!job) break;
      send_text(to_json(*job).dump(), idle.back(), kJob);
      in_flight.emplace(idle.back(), std::move(*job));
      idle.pop_back();
    }
    if (report_due) progress.report(driver.progress(), driver.jobs_left());
    report_due = false;
    if (driver.complete()) break;
    if (in_flight.empty() && static_cast<int>(idle.size()) == workers)
      throw Error("campaign stalled: no job is ready and none is running");
    const Message m = receive(MPI_ANY_SOURCE);
    if (m.tag == kResult) {
      const auto it = in_flight.find(m.source);
      if (it == in_flight.end()) throw Error("MPI: result from rank " + std::to_string(m.source) + ", which had no job");
      const JobOutcome outcome = outcome_from_json(nlohmann::json::parse(m.text));
      driver.finish(it->second, outcome);
      progress.job_finished(it->second, wall_cost_s(outcome));
      report_due = true;
      in_flight.erase(it);
    }
    idle.push_back(m.source);
  }
  for (int w = 1; w <= workers; ++w) send_text("", w, kStop);
  progress.report(driver.progress(), 0, true);
}

void run_mpi_worker(const MpiSession& mpi, const std::filesystem::path& exe, const ChildSettings& child_settings) {
  send_text("", 0, kReady);
  for (;;) {
    const Message m = receive(0);
    if (m.tag == kStop) return;
    const Job job = job_from_json(nlohmann::json::parse(m.text));
    const auto start = std::chrono::steady_clock::now();
    JobOutcome outcome;
    try {
      const bool resume = prepare_job(job);
      if (resume) log::info("rank {}: {} continues from the checkpoint its earlier try left", mpi.rank(), job.label());
      int status = ChildProcess::start(exe, child_arguments(job, child_settings, resume), working_dir(job) / "run.log", resume).wait();
      if (resume && status != 0) {  // its checkpoint refused, or the run failed: once more from nothing
        log::warn("rank {}: {}: its continuation from the checkpoint failed (status {}: {}); starting it again from nothing",
                  mpi.rank(), job.label(), status, last_error_line(job));
        discard_checkpoint(job);
        prepare_job(job);
        status = ChildProcess::start(exe, child_arguments(job, child_settings), working_dir(job) / "run.log").wait();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      log::debug("rank {}: {} finished with status {}", mpi.rank(), job.label(), status);
      outcome = finish_job(job, status, wall);
    } catch (const std::exception& e) {  // the coordinator must hear back, or it waits forever
      outcome.message = std::string("worker rank ") + std::to_string(mpi.rank()) + ": " + e.what();
    }
    send_text(to_json(outcome).dump(), 0, kResult);
  }
}

}  // namespace grancal::campaign
