// Which build of Sandglass this is, for the outputs that must say what made them (summary.json,
// reference.json, bench JSON) and `sandglass --version`.
#pragma once

namespace sg {

// "<project version> (<git describe --always --dirty>)", e.g. "0.1.0 (79390b8c1a2b-dirty)"; the git
// part is taken at build time ("no git" when built outside a clone).
const char* sandglass_version();

}  // namespace sg
