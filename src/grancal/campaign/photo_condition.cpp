#include "grancal/campaign/photo_condition.hpp"

#include <cmath>
#include <fmt/format.h>

#include "grancal/photo/json.hpp"
#include "grancal/photo/measure.hpp"

namespace grancal::campaign {

void measure_condition_photos(Condition& c, const std::filesystem::path& dir, const SourceLocation& where) {
  PhotoSource& p = *c.photos;
  photo::PhotoSeries series;
  try {
    std::vector<std::filesystem::path> stills;
    if (!p.photos.empty()) stills = photo::expand_patterns({(dir / p.photos).string()});
    series = photo::measure_photos(stills, p.video.empty() ? std::filesystem::path() : dir / p.video, {});
  } catch (const InputError&) {
    throw;
  } catch (const Error& e) {
    throw InputError(where, fmt::format("condition rpm {}: {}", c.rpm, e.what()));
  }
  if (series.measured() < 2)
    throw InputError(where, fmt::format("condition rpm {}: only {} of {} frames gave a surface; a standard error needs at "
                                        "least two",
                                        c.rpm, series.measured(), series.frames.size()));
  c.angle_deg = series.angle.mean;
  p.stderr_deg = series.angle.stderr_mean;
  c.uncertainty_deg = std::hypot(p.stderr_deg, p.systematic_deg);
  p.record = photo::to_json(series);
}

}  // namespace grancal::campaign
