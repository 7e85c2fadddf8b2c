#pragma once
// The photo measurement as JSON (`grancal photo --json`, and the record a campaign keeps of
// the photos behind a condition). Layout documented in docs/PHOTOS.md.
#include <nlohmann/json.hpp>

#include "grancal/photo/measure.hpp"

namespace grancal::photo {

nlohmann::json to_json(const Stat& s);
nlohmann::json to_json(const FrameResult& r);
nlohmann::json to_json(const PhotoSeries& s);

}  // namespace grancal::photo
