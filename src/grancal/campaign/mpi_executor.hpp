#pragma once
// Campaigns on a cluster: `mpirun -np N grancal calibrate CAMPAIGN`. Rank 0 coordinates:
// it owns the driver and the results store and hands a job to each worker as it frees up
// (runs differ in length); ranks 1..N-1 run one job at a time as a child process and send
// back the outcome. The run folders must be on a file system all ranks share.
#include <filesystem>

#include "grancal/campaign/driver.hpp"

namespace grancal::campaign {

// MPI is initialised only when the process was started by mpirun (OMPI_COMM_WORLD_SIZE or
// PMI_SIZE set), so the binary works the same without it.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  static bool launched_by_mpirun();
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0 tells the others whether setup succeeded; returns that verdict on every rank.
  bool agree(bool ok) const;
  // Ends every rank at once (after a coordinator error, so that no worker waits forever).
  [[noreturn]] void abort(int code) const;

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

// Rank 0: hands out the driver's jobs to ranks 1..size-1 until complete, then stops them.
void run_mpi_coordinator(CampaignDriver& driver, const MpiSession& mpi);
// Ranks 1..size-1: runs the jobs it is sent until told to stop.
void run_mpi_worker(const MpiSession& mpi, const std::filesystem::path& exe, const ChildSettings& child);

// Threads per run on a worker: threads_wanted if > 0, else the node's cores shared among
// the ranks on it (OMPI_COMM_WORLD_LOCAL_SIZE).
int worker_threads(int threads_wanted);

}  // namespace grancal::campaign
