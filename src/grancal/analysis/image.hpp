#pragma once
// PNG picture of the drum's cross-section seen along the axis (looking along +axis, so
// that frame.horizontal() points right and frame.up() up): the drum wall, the particles
// as discs (drawn back to front along the axis) coloured by speed with a colour bar and its
// range in m/s, or by type (two colours, for mixing pictures), and the fitted surface line
// with its angle in degrees.
#include <filesystem>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/drum_frame.hpp"
#include "grancal/io/png.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

enum class ColourBy { speed, type };

struct ImageSettings {
  int size_px = 800;  // drum diameter in pixels (the image adds margins and the colour bar)
  ColourBy colour_by = ColourBy::speed;
  double speed_max = 0;  // m/s for the top of the colour bar; 0 = the snapshot's maximum speed
};

// angle may be nullptr (no surface drawn).
io::Image render_cross_section(const io::Snapshot& snapshot, const DrumFrame& frame, const AngleMeasurement* angle,
                               const ImageSettings& settings = {});

void write_cross_section_png(const std::filesystem::path& path, const io::Snapshot& snapshot, const DrumFrame& frame,
                             const AngleMeasurement* angle, const ImageSettings& settings = {});

}  // namespace grancal::analysis
