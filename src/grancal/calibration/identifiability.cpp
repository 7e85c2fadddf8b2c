#include "grancal/calibration/identifiability.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace grancal::calibration {
namespace {

using nlohmann::json;

std::string num(double v) { return fmt::format("{:.3g}", v); }

struct Verdict {
  std::string kind, text;
};

Verdict classify(const std::string& label, const Marginal& m, std::pair<double, double> box, double map_value) {
  const double width = box.second - box.first;
  const double cell = m.axis.size() > 1 ? m.axis[1] - m.axis[0] : 0.0;
  const auto [a, b] = m.hpd95;
  const bool at_lo = a <= box.first + cell, at_hi = b >= box.second - cell;
  const double share = (b - a) / width;
  if (share >= 0.9)
    return {"unconstrained", fmt::format("{}: not pinned by these measurements (anywhere in {}-{} fits)", label, num(box.first), num(box.second))};
  const std::string pinned = fmt::format("{} {}-{} (95 %), most probable {}", label, num(a), num(b), num(map_value));
  if (share <= 0.15) return {"pinned", pinned};
  if (at_hi && !at_lo) return {"bounded_below", fmt::format("{} only bounded below, >= {} (95 %)", label, num(a))};
  if (at_lo && !at_hi) return {"bounded_above", fmt::format("{} only bounded above, <= {} (95 %)", label, num(b))};
  if (share <= 0.35) return {"pinned", pinned};
  return {"interval", fmt::format("{} {}-{} (95 %), loosely pinned", label, num(a), num(b))};
}

double correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

double median_uncertainty(const std::vector<MeasuredValue>& meas, int observable) {
  std::vector<double> u;
  for (const MeasuredValue& m : meas) if (m.observable == observable) u.push_back(m.uncertainty);
  if (u.empty()) for (const MeasuredValue& m : meas) u.push_back(m.uncertainty);
  std::sort(u.begin(), u.end());
  return u[u.size() / 2];
}

json further_measurements(const Posterior& post, const IdentifiabilityInput& in, const std::vector<std::size_t>& open,
                          json& lines) {
  json out = json::array();
  if (open.empty()) return out;
  const std::vector<std::vector<double>> draws = post.samples(in.draws, 17);
  std::vector<std::vector<double>> pred(in.candidates.size()), noise(in.candidates.size());
  for (const std::vector<double>& x : draws) {
    const SurrogatePrediction p = post.surrogate().predict(x, in.candidates);
    for (std::size_t c = 0; c < in.candidates.size(); ++c) {
      const auto e = static_cast<Eigen::Index>(c);
      pred[c].push_back(p.mean(e));
      noise[c].push_back(p.covariance(e, e) + p.nugget(e));
    }
  }
  for (std::size_t k : open) {
    std::vector<double> param;
    for (const auto& x : draws) param.push_back(x[k]);
    double best_score = 0;
    std::size_t best = in.candidates.size();
    double best_spread = 0, best_corr = 0;
    for (std::size_t c = 0; c < in.candidates.size(); ++c) {
      double mean = 0, var = 0, surrogate_var = 0;
      for (double v : pred[c]) mean += v;
      mean /= static_cast<double>(pred[c].size());
      for (double v : pred[c]) var += (v - mean) * (v - mean);
      var /= static_cast<double>(pred[c].size());
      for (double v : noise[c]) surrogate_var += v;
      surrogate_var /= static_cast<double>(noise[c].size());
      const double u = median_uncertainty(post.measurements(), in.candidates[c].observable);
      const double r = correlation(pred[c], param);
      const double score = std::fabs(r) * std::sqrt(var) / std::sqrt(u * u + surrogate_var);
      if (score > best_score) best_score = score, best = c, best_spread = std::sqrt(var), best_corr = r;
    }
    const std::string& label = in.labels[k];
    if (best < in.candidates.size() && best_score >= 1.0) {
      const Query& q = in.candidates[best];
      const auto o = static_cast<std::size_t>(q.observable);
      const std::string obs = in.observable_names[o];
      const std::string unit = o < in.observable_units.size() ? in.observable_units[o] : std::string("deg");
      const std::string text = fmt::format(
          "to pin {}: measure the {} at {} {} (across the credible region it moves by +-{}{}, correlation {:.2f} with {})",
          label, obs, num(q.condition), in.condition_unit, num(best_spread), unit.empty() ? "" : " " + unit, best_corr, label);
      out.push_back({{"parameter", post.options().names[k]}, {"observable", obs}, {"condition", q.condition},
                     {"score", best_score}, {"spread", best_spread}, {"correlation", best_corr}, {"text", text}});
      lines.push_back(text);
    } else {
      const std::string text = fmt::format(
          "to pin {}: none of the drum observables these runs give separates it within the credible region "
          "(best score {:.2f} < 1); it needs a test where it acts more directly (e.g. an inclined-plane or shear test for "
          "sliding friction, a static heap for rolling friction)", label, best_score);
      out.push_back({{"parameter", post.options().names[k]}, {"observable", nullptr}, {"score", best_score}, {"text", text}});
      lines.push_back(text);
    }
  }
  return out;
}

}  // namespace

nlohmann::json identifiability(const Posterior& post, const IdentifiabilityInput& in) {
  const std::size_t d = post.axes().size();
  json params = json::array(), lines = json::array();
  std::vector<Marginal> marginals;
  std::vector<std::size_t> open;
  std::string summary;
  for (std::size_t k = 0; k < d; ++k) {
    marginals.push_back(post.marginal(k));
    const Marginal& m = marginals.back();
    const std::string& label = k < in.labels.size() ? in.labels[k] : post.options().names[k];
    const Verdict v = classify(label, m, post.options().bounds[k], post.map()[k]);
    if (v.kind != "pinned") open.push_back(k);
    params.push_back({{"name", post.options().names[k]}, {"label", label}, {"kind", v.kind},
                      {"interval_95", {m.hpd95.first, m.hpd95.second}}, {"interval_68", {m.hpd68.first, m.hpd68.second}},
                      {"map", post.map()[k]}, {"text", v.text}});
    summary += (summary.empty() ? "" : "; ") + v.text;
    lines.push_back(v.text);
  }
  json trades = json::array();
  const Eigen::MatrixXd corr = post.correlation();
  const std::vector<bool> region = post.region(0.95);
  for (std::size_t a = 0; a < d; ++a)
    for (std::size_t b = a + 1; b < d; ++b) {
      const double r = corr(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      if (std::fabs(r) < 0.6) continue;
      // share of the (a, b) plane in the joint region's projection, against the marginal box
      const auto& ax = post.axes()[a];
      const auto& bx = post.axes()[b];
      std::vector<bool> plane(ax.size() * bx.size(), false);
      for (std::size_t i = 0; i < region.size(); ++i) {
        if (!region[i]) continue;
        const std::vector<double> x = post.node(i);
        const auto ia = static_cast<std::size_t>(std::lround((x[a] - ax.front()) / (ax[1] - ax[0])));
        const auto ib = static_cast<std::size_t>(std::lround((x[b] - bx.front()) / (bx[1] - bx[0])));
        plane[ia * bx.size() + ib] = true;
      }
      const double joint = static_cast<double>(std::count(plane.begin(), plane.end(), true)) / static_cast<double>(plane.size());
      auto share = [&](std::size_t k) {
        const auto [lo, hi] = post.options().bounds[k];
        return (marginals[k].hpd95.second - marginals[k].hpd95.first) / (hi - lo);
      };
      if (joint >= 0.7 * share(a) * share(b)) continue;
      const std::string& la = in.labels[a];
      const std::string& lb = in.labels[b];
      const std::string text = fmt::format(
          "{} and {} trade off (correlation {:.2f}): the measurements pin a combination of the two; {} {} goes with {} {}",
          la, lb, r, "higher", la, r < 0 ? "lower" : "higher", lb);
      trades.push_back({{"parameters", {post.options().names[a], post.options().names[b]}}, {"correlation", r},
                        {"joint_share_of_plane", joint}, {"text", text}});
      lines.push_back(text);
    }
  json further = further_measurements(post, in, open, lines);
  return {{"parameters", params}, {"trade_offs", trades}, {"further_measurements", further}, {"summary", summary}, {"lines", lines}};
}

}  // namespace grancal::calibration
