#pragma once
// PNG picture of the drum's cross-section seen along the axis (looking along +axis, so
// that frame.horizontal() points right and frame.up() up): the drum wall, the particles
// as discs (drawn back to front along the axis) coloured by speed with a colour bar and its
// range in m/s, or by type (two colours with a legend, for mixing pictures), the fitted
// surface line clipped to the drum (its central part, the part fitted, drawn thick), a
// scale bar, and in the margins the labels of ImageLabels: case, time, speed and rotation
// sense, the side the drum is seen from, and the angle shown (the run's headline angle on
// snapshot.png, the frame's own line-fit angle on frames/ and analyze --png).
#include <cmath>
#include <filesystem>
#include <string>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/drum_frame.hpp"
#include "grancal/io/png.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

enum class ColourBy { speed, type };

struct ImageLabels {
  std::string title;        // e.g. the case name; empty: none
  double rpm = NAN;         // drum speed (rev/min); NaN: unknown (not shown)
  int rotation_sense = 0;   // +1 / -1: the drum turns positively / negatively about its axis; 0 unknown
  std::string angle_text;   // the angle line; empty: "line-fit angle X deg" of the measurement drawn
};

struct ImageSettings {
  int size_px = 800;  // drum diameter in pixels (the image adds margins and the colour bar)
  ColourBy colour_by = ColourBy::speed;
  double speed_max = 0;  // m/s for the top of the colour bar; 0 = the snapshot's maximum speed
  ImageLabels labels;
};

// Rotation sense as seen in the picture (looking along +axis, the view of render_cross_section):
// a positive rotation about the axis turns clockwise there.
std::string rotation_sense_in_view(int rotation_sense);
// "seen from -y, looking along +y"
std::string view_side(const DrumFrame& frame);
// A round scale bar length (1, 2 or 5 x 10^k m) of about a quarter of the drum radius.
double scale_bar_length(double drum_radius);

// angle may be nullptr (no surface drawn).
io::Image render_cross_section(const io::Snapshot& snapshot, const DrumFrame& frame, const AngleMeasurement* angle,
                               const ImageSettings& settings = {});

void write_cross_section_png(const std::filesystem::path& path, const io::Snapshot& snapshot, const DrumFrame& frame,
                             const AngleMeasurement* angle, const ImageSettings& settings = {});

}  // namespace grancal::analysis
