#pragma once
// Sequential design for calibration: a small maximin Latin hypercube first, then parameter
// sets placed where they most change the posterior, until its 95 % credible region stops
// moving or a budget is spent.
//
// Placement. With the surrogate and posterior of the runs so far (posterior.hpp), each grid
// node theta scores
//   a(theta) = P(theta) * sum_q s_q^2(theta) / (s_q^2(theta) + u_q^2) * prod_j (1 - exp(-|theta - t_j|^2 / (2 r^2)))
// P the node's posterior mass, s_q^2 the surrogate's variance of measurement q there (large
// where no run is near, and across a slipping onset the classifier is unsure of), u_q the
// measurement uncertainty; the product keeps a set away from the sets handed out and not yet
// used (t_j, in the unit cube, r = 0.1), so a batch spreads out. Runs go where the posterior
// has mass AND the surrogate is unsure, which is what moves the posterior.
// Batches without timing. Sets are numbered in the order they are handed out (1..initial are
// the start design). Set s is placed from exactly sets 1..max(initial, s - batch), and kept
// away from sets max(initial, s - batch) + 1..s - 1, whether or not those have finished by
// then; it waits until sets 1..max(initial, s - batch) have finished. Finished sets enter the
// posterior in their numbers' order (a set that finishes early waits for the ones before it).
// When the design converges at set t, sets t + 1..t + batch - 1 (placed from sets before t)
// still run and are used, handed out before t finished or not. Each must keep the region
// (overlap and share as above); one that does not reopens the design: the region had not
// stopped moving, and sets are placed again until it converges anew or the budget is spent.
// So the sets placed, the stopping point and the answer depend only on the runs' results,
// never on which run finished first: batch = 1 is the classic one set at a time, and batch = 2
// keeps a second set running while the first one's last speed runs, at the price of placing
// each set without the results of the one before it.
// Stopping. After every set past the start design enters the posterior, the 95 % region (a set of grid
// nodes) is compared with the previous one; the design has converged when their overlap
// (intersection over union) is >= stable_overlap for stable_sets sets in a row, the
// surrogate's share of the variance inside the region, mean of s^2 / (s^2 + u^2) weighted by
// posterior mass, is <= max_surrogate_share each time (the region is set by the measurements,
// not by what the runs have not yet explored), and at least min_sequential sets were placed.
// A budget (parameter sets, start design included) ends it in any case.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "grancal/calibration/posterior.hpp"
#include "grancal/calibration/surrogate.hpp"

namespace grancal::calibration {

struct SequentialOptions {
  int initial_points = 6;      // maximin Latin hypercube
  int budget = 30;             // parameter sets in all
  int batch = 1;               // sets in flight at once (see "Batches without timing")
  double stable_overlap = 0.9;
  int stable_sets = 3;
  int min_sequential = 4;
  std::uint64_t seed = 1;
  int grid = 41;
  double spread_radius = 0.1;  // r, unit cube
  double max_surrogate_share = 0.2;  // see "Stopping"
};

struct SequentialProblem {
  std::vector<std::string> names;
  std::vector<std::pair<double, double>> bounds;
  std::vector<MeasuredValue> measurements;
  int observables = 1;
};

class SequentialDesign {
 public:
  // Throws ParameterError for budget < initial_points, initial_points < 2, batch < 1.
  SequentialDesign(SequentialProblem problem, SequentialOptions options);
  SequentialDesign(const SequentialDesign&) = delete;  // the posterior refers to the surrogate member
  SequentialDesign& operator=(const SequentialDesign&) = delete;

  // The next set to run, or nullopt: wait (the sets it is placed from have not all finished),
  // or done().
  std::optional<std::vector<double>> next();
  // A finished set: its simulated values (any number; none if every run failed). A set that
  // did not come from next() (a resumed store) is welcome too: it takes the next number.
  void report(const std::vector<double>& params, const std::vector<SimulatedValue>& values);
  // A set from a resumed store whose runs have not all finished: it is in flight again (counted
  // as proposed, kept away from, and not proposed a second time); report() it once finished.
  void resume_in_flight(const std::vector<double>& params);
  bool done() const;
  std::string stop_reason() const;  // "" while running
  int proposed() const { return proposed_; }
  int reported() const { return reported_; }  // sets in the posterior (finished, in order)
  int pending() const;  // handed out, not finished
  void set_batch(int batch);
  // of the last set that entered the posterior past the start design (entries() below)
  double last_overlap() const { return entries_.empty() ? 0 : entries_.back().overlap; }
  double last_surrogate_share() const { return entries_.empty() ? 1 : entries_.back().surrogate_share; }
  int reopened() const { return reopened_; }  // times a set run after convergence moved the region again
  // One set past the start design entering the posterior (see "Stopping"): the 95 % region's
  // overlap with the one before, the surrogate's share of its variance, and the sets in a row,
  // this one included, that kept the region (0 when this one moved it). Several sets enter at
  // once when one finishes after sets handed out later: each has its own entry.
  struct Entry {
    int set = 0;
    double overlap = 0, surrogate_share = 1;
    int stable_in_a_row = 0;
  };
  const std::vector<Entry>& entries() const { return entries_; }
  // The posterior of the sets reported so far (fitted on demand); nullopt before any value.
  const Posterior* posterior();

 private:
  struct Set {
    std::vector<double> params;
    bool finished = false;
    std::vector<SimulatedValue> values;  // until it enters the posterior
  };
  // surrogate and posterior through values (no posterior without a value)
  void fit(const std::vector<SimulatedValue>& values, RegimeSurrogate& surrogate, std::optional<Posterior>& posterior) const;
  void refit();
  void enter(Set& set);  // into the posterior, in number order (report() waits for the sets before it)
  bool claimed(const std::vector<double>& x) const;  // handed out or finished (same parameters)
  std::vector<double> place(int from_sets);
  // The surrogate and posterior of sets 1..sets (all in the posterior); no posterior before any value.
  std::pair<const RegimeSurrogate*, const Posterior*> fit_of_first(int sets);
  std::vector<double> to_unit(const std::vector<double>& x) const;
  double surrogate_share(const std::vector<bool>& region) const;

  SequentialProblem problem_;
  SequentialOptions options_;
  std::vector<std::vector<double>> start_;
  std::vector<Set> sets_;                       // by number - 1
  std::vector<SimulatedValue> values_;          // of the sets in the posterior, in number order
  std::vector<std::size_t> values_after_;       // values_.size() once set t (index t - 1) entered
  int proposed_ = 0, reported_ = 0, sequential_reported_ = 0, stable_ = 0;
  bool converged_ = false;
  double converged_share_ = 1;  // the surrogate share and the sets reported when it converged
  int converged_after_ = 0;
  int reopened_ = 0;
  std::vector<Entry> entries_;
  std::vector<bool> last_region_;
  RegimeSurrogate surrogate_;
  std::optional<Posterior> posterior_;
  bool stale_ = true;
  // the posterior of the first few sets only, for placing a set while later ones have finished
  RegimeSurrogate subset_surrogate_;
  std::optional<Posterior> subset_posterior_;
  int subset_sets_ = -1;
};

}  // namespace grancal::calibration
