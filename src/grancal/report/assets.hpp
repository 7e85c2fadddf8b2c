#pragma once
// The plotting library inlined into every report page: Vega, Vega-Lite and vega-embed,
// minified, embedded into the grancal library at build time from node_modules/ (see
// cmake/report_assets.cmake and docs/REPORTS.md). When the build found no node_modules,
// `available` is false and the pages show a note in place of each plot.
#include <array>
#include <string>
#include <string_view>

namespace grancal::report {

struct PlotLibrary {
  bool available = false;
  std::array<std::string_view, 3> scripts;  // vega, vega-lite, vega-embed, in load order
  std::string versions;                     // e.g. "vega 6.4.0, vega-lite 6.5.0, vega-embed 7.3.0"
};

const PlotLibrary& plot_library();

}  // namespace grancal::report
