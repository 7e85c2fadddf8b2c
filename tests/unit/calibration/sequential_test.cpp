// Twin experiments in ctest: hidden truths on the slipping-drum stand-in (slipping_drum.hpp),
// their "measured" angles simulated at five speeds, then the sequential design runs from
// nothing. Every truth must lie inside the 95 % credible region (credibility < 0.95) within
// the budget of 30 parameter sets.
#include "grancal/calibration/sequential.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "grancal/calibration/identifiability.hpp"
#include "grancal/core/error.hpp"
#include "slipping_drum.hpp"

namespace grancal::calibration {
namespace {

using testing::simulate;
using testing::slipping_drum_angle;

const std::vector<double> speeds = {10, 20, 30, 40, 50};
constexpr double run_noise = 0.3;    // deg, scatter and standard error of one simulated angle
constexpr double measured_u = 1.0;   // deg, 1 sigma of a measured angle

// The posterior a perfect surrogate would give: the stand-in itself in the likelihood,
// sigma^2 = u^2 + noise^2 per speed, on the same 41 x 41 grid; 95 % HPD hull of each marginal.
std::vector<double> oracle_widths(const std::vector<MeasuredValue>& meas) {
  const int g = 41;
  std::vector<double> logl(g * g);
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      double l = 0;
      for (const MeasuredValue& m : meas) {
        const double r = m.value - slipping_drum_angle(i / 40.0, j / 40.0, m.condition);
        l -= 0.5 * r * r / (measured_u * measured_u + run_noise * run_noise);
      }
      logl[i * g + j] = l;
    }
  const double top = *std::max_element(logl.begin(), logl.end());
  std::vector<double> widths;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> mass(g, 0.0);
    for (int i = 0; i < g; ++i)
      for (int j = 0; j < g; ++j) mass[k == 0 ? i : j] += std::exp(logl[i * g + j] - top);
    const double total = std::accumulate(mass.begin(), mass.end(), 0.0);
    std::vector<int> order(g);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return mass[a] > mass[b]; });
    double sum = 0;
    int lo = g, hi = 0;
    for (int i : order) {
      lo = std::min(lo, i), hi = std::max(hi, i);
      if ((sum += mass[i]) >= 0.95 * total) break;
    }
    widths.push_back(std::min(1.0, (hi + 0.5) / 40.0) - std::max(0.0, (lo - 0.5) / 40.0));
  }
  return widths;
}

struct TwinResult {
  std::vector<double> oracle_widths;
  double credibility = 1;
  int sets = 0;
  int repeated = 0;  // sets proposed at the point of an earlier one
  std::string stop;
  nlohmann::json identifiability;
  std::pair<double, double> interval_mu_r, interval_mu;
};

TwinResult run_twin(double mu_r, double mu, std::uint64_t seed) {
  Random rng(seed);
  SequentialProblem problem;
  problem.names = {"mu_r", "mu"};
  problem.bounds = {{0.0, 1.0}, {0.0, 1.0}};
  for (double rpm : speeds)  // the twin "measurement": one simulation at the truth
    problem.measurements.push_back({rpm, 0, slipping_drum_angle(mu_r, mu, rpm) + rng.normal(0.0, run_noise), measured_u, 1.0});
  TwinResult r;
  r.oracle_widths = oracle_widths(problem.measurements);
  SequentialOptions options;
  options.seed = seed;
  options.batch = 2;
  SequentialDesign design(problem, options);
  int run = 0;
  // two sets in flight, finished oldest first, as two workers would
  std::vector<std::vector<double>> running, proposed;
  while (!design.done()) {
    while (auto x = design.next()) {
      r.repeated += static_cast<int>(std::count(proposed.begin(), proposed.end(), *x) > 0);
      proposed.push_back(*x);
      running.push_back(*x);
    }
    if (running.empty()) break;
    std::vector<SimulatedValue> values;
    for (double rpm : speeds) values.push_back(simulate(running.front(), rpm, run_noise, rng, ++run));
    design.report(running.front(), values);
    running.erase(running.begin());
  }
  r.sets = design.reported();
  r.stop = design.stop_reason();
  const Posterior* post = design.posterior();
  if (post == nullptr) return r;
  r.credibility = post->credibility({mu_r, mu});
  r.interval_mu_r = post->marginal(0).hpd95;
  r.interval_mu = post->marginal(1).hpd95;
  r.identifiability = identifiability(*post, {{"rolling friction", "sliding friction"}, {"angle"}, {}, "rpm", 200, {"deg"}});
  return r;
}

// A converged stop states the state at convergence: its surrogate share within the rule's
// bound, and the batch's sets placed before then (run afterwards, in the answer) counted apart, so
// that the sets add up to those reported. (The last set in flight's own share may exceed the
// bound; before 2026-12-22 the message printed that one.)
void expect_stop_reason_of_its_state(const TwinResult& r, const char* what) {
  double share = 0, bound = 0;
  int after = 0, more = 0;
  const std::size_t at = r.stop.find("variance ");
  if (r.stop.rfind("the 95 % credible region stopped moving", 0) != 0 || at == std::string::npos) return;  // the budget
  ASSERT_EQ(std::sscanf(r.stop.c_str() + at, "variance %lf <= %lf) after %d", &share, &bound, &after), 3) << r.stop;
  const std::size_t in_flight = r.stop.find("; ");
  if (in_flight != std::string::npos) {
    ASSERT_EQ(std::sscanf(r.stop.c_str() + in_flight, "; %d more", &more), 1) << r.stop;
  }
  EXPECT_LE(share, bound) << what << ": " << r.stop;
  EXPECT_EQ(after + more, r.sets) << what << ": " << r.stop;
  // run_twin keeps batch 2: the one set placed before convergence from the sets before it is
  // run and counted apart
  EXPECT_EQ(more, 1) << what << ": " << r.stop;
}

void expect_truth_inside(const TwinResult& r, const char* what) {
  EXPECT_LT(r.credibility, 0.95) << what << ": the truth lies outside the 95 % region";
  EXPECT_LE(r.sets, 30) << what;
  // a set's runs are deterministic in a drum campaign: a second set at one point adds nothing
  EXPECT_EQ(r.repeated, 0) << what << ": sets proposed at the point of an earlier set";
  EXPECT_FALSE(r.stop.empty()) << what;
  expect_stop_reason_of_its_state(r, what);
  std::printf("[twin] %s: credibility of the truth %.3f after %d sets (%s); 95 %%: mu_r %.3f-%.3f, mu %.3f-%.3f "
              "(a perfect surrogate: widths %.3f, %.3f)\n  %s\n", what, r.credibility, r.sets, r.stop.c_str(),
              r.interval_mu_r.first, r.interval_mu_r.second, r.interval_mu.first, r.interval_mu.second, r.oracle_widths[0],
              r.oracle_widths[1], r.identifiability["summary"].get<std::string>().c_str());
}

// Where the bed holds, both coefficients matter and the five speeds separate them: the
// sequential posterior's 95 % intervals must be no wider than 1.5 times those of the posterior
// a perfect surrogate would give (the stand-in itself in the likelihood: the size the
// measurements allow), and no narrower than half of them (not over-confident).
TEST(SequentialTwin, InteriorTruthIsFoundAndAsSharpAsTheDataAllow) {
  const TwinResult r = run_twin(0.3, 0.4, 21);
  expect_truth_inside(r, "interior (mu_r 0.3, mu 0.4)");
  const double w_mu_r = r.interval_mu_r.second - r.interval_mu_r.first, w_mu = r.interval_mu.second - r.interval_mu.first;
  EXPECT_LE(w_mu_r, 1.5 * r.oracle_widths[0]);
  EXPECT_LE(w_mu, 1.5 * r.oracle_widths[1]);
  EXPECT_GE(w_mu_r, 0.5 * r.oracle_widths[0]);
  EXPECT_GE(w_mu, 0.5 * r.oracle_widths[1]);
}

// In the slipping corner the angle does not depend on rolling friction and hardly on sliding
// friction: the truth must still be inside, and the answer must say that rolling friction is
// not pinned and sliding friction only bounded above (below the onset, 0.25-0.35).
TEST(SequentialTwin, SlippingCornerTruthIsInsideAndSaidToBeBoundedAbove) {
  const TwinResult r = run_twin(0.1, 0.1, 22);
  expect_truth_inside(r, "slipping corner (mu_r 0.1, mu 0.1)");
  EXPECT_LE(r.interval_mu.second, testing::slip_onset(1.0) + 0.1);
  EXPECT_EQ(r.identifiability["parameters"][0]["kind"], "unconstrained");
  EXPECT_EQ(r.identifiability["parameters"][1]["kind"], "bounded_above");
}

// High sliding friction: the angle saturates in mu (6 (1 - exp(-(mu - mu_c)/0.15))), so mu
// is only bounded below: the truth inside, and the answer says so.
TEST(SequentialTwin, SaturatedTruthIsInsideAndSaidToBeBoundedBelow) {
  const TwinResult r = run_twin(0.7, 0.9, 23);
  expect_truth_inside(r, "saturated (mu_r 0.7, mu 0.9)");
  EXPECT_EQ(r.identifiability["parameters"][1]["kind"], "bounded_below");
}

// Just above the onset a little more sliding friction and a little less rolling friction
// give the same angles (a ridge): the truth must be inside.
TEST(SequentialTwin, RidgeTruthNearTheOnsetIsInside) {
  const TwinResult r = run_twin(0.5, 0.36, 24);
  expect_truth_inside(r, "ridge (mu_r 0.5, mu 0.36)");
}

TEST(SequentialDesign, RefusesABudgetSmallerThanTheStartDesign) {
  SequentialProblem p{{"a", "b"}, {{0, 1}, {0, 1}}, {{30, 0, 40, 1, 1}}, 1};
  SequentialOptions o;
  o.initial_points = 8;
  o.budget = 6;
  EXPECT_THROW(SequentialDesign(p, o), ParameterError);
}

// The start design is handed out at once, then nothing until it has finished; a resumed set
// (reported without next()) counts toward the budget.
// One measured angle (45 deg at 30 rpm) over the unit box; one set at a time.
const SequentialProblem one_speed{{"mu_r", "mu"}, {{0, 1}, {0, 1}}, {{30, 0, 45, 1, 1}}, 1};
SequentialOptions one_at_a_time(int initial_points, int budget) {
  SequentialOptions o;
  o.initial_points = initial_points;
  o.budget = budget;
  o.batch = 1;
  return o;
}

TEST(SequentialDesign, WaitsForTheStartDesignAndCountsResumedSets) {
  SequentialDesign d(one_speed, one_at_a_time(4, 6));
  d.report({0.5, 0.5}, {});  // from a store: counts as a set
  std::vector<std::vector<double>> got;
  while (auto x = d.next()) got.push_back(*x);
  EXPECT_EQ(got.size(), 3u);
  EXPECT_FALSE(d.next().has_value());
  Random rng(1);
  int run = 0;
  for (const auto& x : got) d.report(x, {simulate(x, 30, 0.3, rng, ++run)});
  ASSERT_TRUE(d.next().has_value());   // one sequential set (batch 1) ...
  EXPECT_FALSE(d.next().has_value());  // ... and no second before it finishes
}

// A resumed store: start set 1 finished, set 2 never stored a run (killed before its first
// finished), set 3 had one of its speeds. Set 3 is in flight again, not proposed a second time;
// set 2's point comes back (matched by parameters, not by how many sets were stored); the six
// start points are handed out once each, and the design waits for set 3 before placing.
TEST(SequentialDesign, AResumedSetInFlightIsNeitherProposedAgainNorForgotten) {
  const SequentialOptions o = one_at_a_time(6, 10);
  std::vector<std::vector<double>> start;
  {
    SequentialDesign first(one_speed, o);
    while (auto x = first.next()) start.push_back(*x);
  }
  ASSERT_EQ(start.size(), 6u);
  Random rng(2);
  int run = 0;
  SequentialDesign d(one_speed, o);
  d.report(start[0], {simulate(start[0], 30, 0.3, rng, ++run)});
  d.resume_in_flight(start[2]);
  d.resume_in_flight(start[2]);  // twice: still one set
  EXPECT_EQ(d.proposed(), 2);
  EXPECT_EQ(d.pending(), 1);
  std::vector<std::vector<double>> got;
  while (auto x = d.next()) got.push_back(*x);
  const std::vector<std::vector<double>> expected = {start[1], start[3], start[4], start[5]};
  EXPECT_EQ(got, expected);
  EXPECT_EQ(d.proposed(), 6);
  for (const auto& x : got) d.report(x, {simulate(x, 30, 0.3, rng, ++run)});
  EXPECT_FALSE(d.next().has_value()) << "placed a set before the resumed start set finished";
  d.report(start[2], {simulate(start[2], 30, 0.3, rng, ++run)});
  EXPECT_EQ(d.pending(), 0);
  EXPECT_EQ(d.reported(), 6);
  const std::optional<std::vector<double>> placed = d.next();
  ASSERT_TRUE(placed.has_value());
  for (const auto& x : start) EXPECT_NE(*placed, x);
  EXPECT_EQ(d.proposed(), 7);
}

// Batches without timing: with sets in flight, which one finishes first must not change what
// the design places, when it stops or what it answers. Each set's "runs" are drawn when it is
// handed out (from its own number), then the sets in flight finish oldest first, newest
// first, or in a shuffled order; all three give the same sets, stop and posterior.
struct OrderRun {
  std::vector<std::vector<double>> proposed;
  std::string stop;
  double credibility = 1;
  std::vector<SequentialDesign::Entry> entries;
  int reported = 0;
};

enum class FinishOrder { oldest_first, newest_first, shuffled };

// The measurements of the truth (0.5, 0.36) and the options of the batch tests below.
SequentialProblem batch_problem() {
  SequentialProblem problem;
  problem.names = {"mu_r", "mu"};
  problem.bounds = {{0.0, 1.0}, {0.0, 1.0}};
  for (double rpm : speeds) problem.measurements.push_back({rpm, 0, slipping_drum_angle(0.5, 0.36, rpm), measured_u, 1.0});
  return problem;
}
SequentialOptions batch_options(int batch) {
  SequentialOptions options;
  options.seed = 4;
  options.batch = batch;
  options.grid = 21;  // coarser than the campaigns' 41: these tests are about order, not resolution
  return options;
}

OrderRun run_in_order(int batch, FinishOrder order) {
  SequentialDesign design(batch_problem(), batch_options(batch));
  OrderRun r;
  Random shuffle(99);
  std::vector<std::pair<std::vector<double>, std::vector<SimulatedValue>>> running;
  while (!design.done()) {
    while (auto x = design.next()) {
      Random rng(1000 + r.proposed.size());
      std::vector<SimulatedValue> values;
      for (double rpm : speeds) values.push_back(simulate(*x, rpm, run_noise, rng, static_cast<int>(r.proposed.size())));
      r.proposed.push_back(*x);
      running.emplace_back(*x, values);
    }
    if (running.empty()) break;
    std::size_t k = 0;
    if (order == FinishOrder::newest_first) k = running.size() - 1;
    if (order == FinishOrder::shuffled) k = static_cast<std::size_t>(shuffle.next() % running.size());
    design.report(running[k].first, running[k].second);
    running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
  }
  r.stop = design.stop_reason();
  r.entries = design.entries();
  r.reported = design.reported();
  if (const Posterior* post = design.posterior()) r.credibility = post->credibility({0.5, 0.36});
  return r;
}

TEST(SequentialDesign, BatchesPlaceTheSameSetsWhicheverSetFinishesFirst) {
  for (int batch : {2, 3}) {
    const OrderRun oldest = run_in_order(batch, FinishOrder::oldest_first);
    ASSERT_GT(oldest.proposed.size(), 8u);  // past the start design
    const std::vector<FinishOrder> others = batch == 2 ? std::vector{FinishOrder::newest_first, FinishOrder::shuffled}
                                                       : std::vector{FinishOrder::shuffled};  // (ASan time)
    for (FinishOrder order : others) {
      const OrderRun other = run_in_order(batch, order);
      EXPECT_EQ(other.proposed, oldest.proposed) << "batch " << batch;
      EXPECT_EQ(other.stop, oldest.stop) << "batch " << batch;
      EXPECT_EQ(other.credibility, oldest.credibility) << "batch " << batch;
    }
    std::printf("[order] batch %d: %zu sets, credibility of the truth %.3f; %s\n", batch, oldest.proposed.size(),
                oldest.credibility, oldest.stop.c_str());
  }
}

// When a set finishes after one handed out later, both enter the posterior at once; each gets
// its own entry (the thesis calibration's console once showed only the last of two, and so one
// stable set of the three it needs too few). The entries count the stable sets in a row as
// "Stopping" says, and the design converged at the entry where that count reached stable_sets.
TEST(SequentialDesign, EverySetEnteringThePosteriorHasItsOwnEntry) {
  const SequentialOptions options = batch_options(2);
  const OrderRun r = run_in_order(2, FinishOrder::newest_first);
  ASSERT_EQ(static_cast<int>(r.entries.size()), r.reported - options.initial_points);
  int stable = 0, converged_at = 0;  // the set at which the design last converged (after a reopen, anew)
  for (std::size_t k = 0; k < r.entries.size(); ++k) {
    const SequentialDesign::Entry& e = r.entries[k];
    EXPECT_EQ(e.set, options.initial_points + 1 + static_cast<int>(k));
    EXPECT_GE(e.overlap, 0.0);
    EXPECT_LE(e.overlap, 1.0);
    stable = e.overlap >= options.stable_overlap && e.surrogate_share <= options.max_surrogate_share ? stable + 1 : 0;
    EXPECT_EQ(e.stable_in_a_row, stable) << "set " << e.set;
    if (stable == 0) converged_at = 0;
    if (converged_at == 0 && stable >= options.stable_sets && static_cast<int>(k) + 1 >= options.min_sequential)
      converged_at = e.set;
  }
  ASSERT_NE(converged_at, 0) << r.stop;
  EXPECT_NE(r.stop.find("stopped moving"), std::string::npos) << r.stop;
  // the sets handed out before convergence still ran and kept the region
  EXPECT_GE(r.entries.back().stable_in_a_row, options.stable_sets);
  EXPECT_LE(r.reported - converged_at, options.batch - 1);
}

// With a batch of 2, the set placed before the design converged still runs. If its angles
// move the region (here 8 deg above what its neighbours read), the region had not stopped
// moving: the design reopens and places sets again, instead of stopping with an answer that
// its last set has just moved (the thesis calibration's set 14, 2026-12-24: overlap 0.13).
TEST(SequentialDesign, ASetRunAfterConvergenceThatMovesTheRegionReopensTheDesign) {
  const SequentialOptions options = batch_options(2);
  SequentialDesign design(batch_problem(), options);
  std::vector<std::pair<std::vector<double>, std::vector<SimulatedValue>>> running;
  int handed = 0, handed_at_reopen = 0;
  bool contradicted = false;
  while (!design.done()) {
    while (auto x = design.next()) {
      Random rng(1000 + handed);
      std::vector<SimulatedValue> values;
      for (double rpm : speeds) values.push_back(simulate(*x, rpm, run_noise, rng, handed));
      ++handed;
      running.emplace_back(*x, values);
    }
    ASSERT_FALSE(running.empty());
    // oldest first: nothing to place with one set running past the start design means converged
    if (!contradicted && running.size() == 1 && design.reported() > options.initial_points &&
        design.proposed() < options.budget) {
      for (SimulatedValue& v : running.front().second) v.value += 8.0;
      contradicted = true;
      design.report(running.front().first, running.front().second);
      running.clear();
      EXPECT_EQ(design.reopened(), 1);
      EXPECT_LT(design.last_overlap(), options.stable_overlap);
      EXPECT_FALSE(design.done());
      handed_at_reopen = handed;
      continue;
    }
    design.report(running.front().first, running.front().second);
    running.erase(running.begin());
  }
  ASSERT_TRUE(contradicted) << "the design never converged with a set in flight";
  EXPECT_GT(handed, handed_at_reopen) << "no set placed after the reopen";
  std::printf("[reopen] reopened after %d sets, %d handed out in all; %s\n", handed_at_reopen, handed,
              design.stop_reason().c_str());
  EXPECT_NE(design.stop_reason(), "");
}

}  // namespace
}  // namespace grancal::calibration
