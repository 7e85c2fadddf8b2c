#include "grancal/campaign/calibrate.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <set>
#include <thread>

#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/campaign/case_check.hpp"
#include "grancal/campaign/child_process.hpp"
#include "grancal/campaign/driver.hpp"
#include "grancal/campaign/executor.hpp"
#include "grancal/campaign/mpi_executor.hpp"
#include "grancal/campaign/out_lock.hpp"
#include "grancal/campaign/report.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {
namespace {

struct Setup {
  OutLock lock;  // first: held until the store is closed
  CampaignSpec spec;
  std::filesystem::path out;
  Store store;
};

std::filesystem::path default_out(const CalibrateOptions& o) {
  return o.out.empty() ? std::filesystem::path(o.campaign.stem().string() + "-calibration") : o.out;
}

// A sequential campaign may be resumed with other bounds; bounds that leave out every stored
// run would throw the earlier work away, so they are refused (a few left out: a warning).
void check_stored_runs_inside(const CampaignSpec& spec, const Store& store) {
  int inside = 0, outside = 0;
  for (const RunRecord& r : store.runs()) {
    bool in = r.params.size() == spec.parameters.size();
    for (std::size_t k = 0; in && k < r.params.size(); ++k) in = r.params[k] >= spec.parameters[k].lo && r.params[k] <= spec.parameters[k].hi;
    (in ? inside : outside) += 1;
  }
  if (inside == 0 && outside > 0)
    throw Error(fmt::format("--resume: the bounds of '{}' exclude every one of the {} runs in the store; widen them, or "
                            "start a new campaign with another --out", spec.file.string(), outside));
  if (outside > 0) log::warn("resume: {} stored runs lie outside the campaign's bounds and are not used", outside);
}

// Everything that can refuse the campaign happens here, before any run.
Setup prepare(const CalibrateOptions& o) {
  CampaignSpec spec = load_campaign(o.campaign);
  check_case_keys(spec);
  const std::filesystem::path out = default_out(o);
  const std::filesystem::path db = out / "campaign.sqlite";
  const std::string hash = definition_hash(spec);
  if (!o.resume && std::filesystem::exists(db))
    throw Error("'" + db.string() + "' exists already: continue it with --resume, or choose another --out");
  if (o.resume && !std::filesystem::exists(db)) throw Error("--resume: no results database at '" + db.string() + "'");
  if (!o.resume) std::filesystem::create_directories(out);
  OutLock lock = OutLock::acquire(out);  // no other campaign process writes here from now on
  if (o.resume) {
    Store store = Store::open_for_resume(db, hash);
    if (spec.design.kind == DesignKind::sequential) check_stored_runs_inside(spec, store);
    log::info("resuming campaign '{}' in {}", spec.name, out.string());
    return {std::move(lock), std::move(spec), out, std::move(store)};
  }
  Store store = Store::create(db, spec.name, hash, spec.parameter_names());
  log::info("campaign '{}': {} design, results in {}", spec.name, to_string(spec.design.kind), db.string());
  return {std::move(lock), std::move(spec), out, std::move(store)};
}

int finish(const Setup& s, const CampaignDriver& driver, const CalibrateOptions& o) {
  const Progress p = driver.progress();
  if (o.analyse) {
    try {
      const nlohmann::json answer = write_answer(s.spec, s.store.runs(), s.out);
      std::fputs(answer_table(s.spec, answer).c_str(), stdout);
      log::info("wrote {} and {}", (s.out / "calibration.json").string(), (s.out / "runs.csv").string());
    } catch (...) {
      if (o.on_progress) o.on_progress(s.spec, s.out, p, true);  // the page says there is no answer
      throw;
    }
  }
  if (o.on_progress) o.on_progress(s.spec, s.out, p, true);
  if (p.failed > 0) {
    log::warn("{} runs failed (see the runs table's message column); rerun them with --resume --retry-failed", p.failed);
    return 1;
  }
  return 0;
}

std::filesystem::path executable(const CalibrateOptions& o) { return o.executable.empty() ? self_executable() : o.executable; }

int coordinate(const CalibrateOptions& o, const MpiSession& mpi) {
  std::optional<Setup> setup;
  try {
    setup.emplace(prepare(o));
  } catch (...) {
    mpi.agree(false);
    throw;
  }
  mpi.agree(true);
  CampaignDriver driver(setup->spec, setup->store, setup->out, o.retry_failed);
  if (o.on_progress) driver.on_recorded([&] { o.on_progress(setup->spec, setup->out, driver.progress(), false); });
  if (mpi.active() && mpi.size() > 1) {
    try {
      run_mpi_coordinator(driver, mpi);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "grancal: error: %s\n", e.what());
      mpi.abort(2);
    }
  } else {
    const int threads = o.threads_per_run > 0 ? o.threads_per_run : setup->spec.experiment.threads_per_run;
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const std::string resume = fmt::format("grancal calibrate {} --out {} --resume", o.campaign.string(), setup->out.string());
    run_local(driver, {executable(o), plan_slots(cores, o.jobs, threads, driver.jobs_left()), o.checkpoint_every_s, resume});
  }
  return finish(*setup, driver, o);
}

}  // namespace

nlohmann::json answer_so_far_document(const CampaignSpec& spec, const std::filesystem::path& out) {
  const std::filesystem::path db = out / "campaign.sqlite";
  const Store store = Store::open_read_only(db);
  const std::string stored = store.definition_hash(), expected = definition_hash(spec);
  if (stored != expected)
    throw Error(fmt::format("--answer-so-far: '{}' belongs to another campaign definition than '{}' (stored hash {}, "
                            "this campaign {})", db.string(), spec.file.string(), stored, expected));
  const std::vector<RunRecord> runs = store.runs();
  std::set<int> with_runs;
  int ok = 0;
  for (const RunRecord& r : runs)
    if (r.status == "ok") {
      ++ok;
      with_runs.insert(r.point);
    }
  std::vector<int> waiting;  // handed out, nothing finished yet
  for (const StoredSet& s : store.sets())
    if (!with_runs.contains(s.point)) waiting.push_back(s.point);
  nlohmann::json doc = answer_document(spec, runs);
  doc["so_far"] = {{"store", db.string()}, {"runs_ok", ok}, {"sets", with_runs.size()}, {"sets_without_runs", waiting}};
  return doc;
}

namespace {

// `--answer-so-far` on the console: the answer table as at a campaign's end, or the document.
int answer_so_far(const CalibrateOptions& o) {
  const CampaignSpec spec = load_campaign(o.campaign);
  const nlohmann::json doc = answer_so_far_document(spec, default_out(o));
  if (o.json) {
    std::printf("%s\n", doc.dump(2).c_str());
    return 0;
  }
  const nlohmann::json& so_far = doc["so_far"];
  const std::vector<int> waiting = so_far["sets_without_runs"].get<std::vector<int>>();
  std::printf("%s", fmt::format("Answer so far from {} ({} successful runs in {} parameter sets{}; a set in flight enters "
                                "with the speeds it has finished; nothing written)\n\n",
                                so_far["store"].get<std::string>(), so_far["runs_ok"].get<int>(), so_far["sets"].get<int>(),
                                waiting.empty() ? std::string()
                                                : fmt::format("; set(s) {} handed out with no run finished yet",
                                                              fmt::join(waiting, ", ")))
                        .c_str());
  std::fputs(answer_table(spec, doc["analysis"]).c_str(), stdout);
  return 0;
}

}  // namespace

int calibrate(const CalibrateOptions& o) {
  if (o.answer_so_far) return answer_so_far(o);
  if (o.check_only) {
    const CampaignSpec spec = load_campaign(o.campaign);
    check_case_keys(spec);
    std::printf("campaign '%s' is valid: %s design, %zu parameters, %zu speeds\n", spec.name.c_str(),
                to_string(spec.design.kind).c_str(), spec.parameters.size(), spec.conditions.size());
    return 0;
  }
  MpiSession mpi;
  if (mpi.active() && mpi.rank() != 0) {  // a worker (size > 1)
    if (!mpi.agree(false)) return 2;  // the coordinator refused the campaign and says why
    run_mpi_worker(mpi, executable(o), {worker_threads(o.threads_per_run), o.checkpoint_every_s});
    return 0;
  }
  return coordinate(o, mpi);
}

}  // namespace grancal::campaign
