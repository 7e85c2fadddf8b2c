#pragma once
// `--set key=value` overrides, applied to the parsed TOML tree before it is read (internal to
// the spec module). Each written value (and each key it creates) carries the source path
// "--set key=value", so that every later error about it names the override.
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace grancal::spec::detail {

// Keys are dotted paths; an array-of-tables element is written name[index] (0-based), e.g.
// "drum.mesh[1].scale=0.001". A pair may be named in either order: if
// materials.pair.A.B is not in the file but materials.pair.B.A is, the override goes there.
// The value is parsed as a TOML value; a bare word (letters, digits, _ - .) that is not TOML
// is taken as a string, so `--set materials.rolling_model=cdt` works without shell quoting.
// Throws grancal::InputError naming the override for malformed overrides.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

}  // namespace grancal::spec::detail
