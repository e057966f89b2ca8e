// What a drawn frame shows of a running simulation besides the grains: the HUD's time, grains in the
// hopper and flow rate, the statistical arch and a field heat map. Shared by `sandglass run --frames`
// (FrameRecorder) and the interactive view, which lets the user pick the arch's definition and level
// and the field. No OpenGL here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/simulation.h"
#include "core/stats/arch.h"
#include "render/scene_builder.h"

namespace sg::gui {

struct FrameOverlays {
  double flow_window = 0.1;          // s: the flow rate is the discharged mass over the last window
  bool arch = true;                  // the arch spanning the outlet, once fields were sampled
  bool arch_contact_number = false;  // false: the free-fall arch; true: the contact-number arch
  double arch_level = -1;            // λ (free-fall fraction) or contacts per grain; < 0: the scene's
  bool heat_map = false;             // a field behind the grains
  FieldKind heat_field = FieldKind::FreeFall;
};

// Where the heat map shows a field: the cells of the bed and of what flows out of it below. In each
// column of the contacts-per-grain grid, the cells up to one cell above the highest (valid) cell whose
// grains touch kBedContacts others on average; above them the fields measure the recycled grains'
// rain onto the bed (grains without contacts), no part of the discharge. One flag per cell
// (FrameInfo::heat_map_shown).
constexpr double kBedContacts = 1.0;
std::vector<std::uint8_t> bed_cells(const Grid2D& contacts);

// The heat map bar's title: the field's name, and its unit where it has one ("v_z, m/s").
std::string field_title(FieldKind kind);
// The heat map's colour range of a field: fixed for a scene, so that a colour means one value
// throughout a run (0 … 1, 0 … 6 contacts, speeds on the grains' scale √(2 |g| D0)).
render::ColourRange field_range(FieldKind kind, const Scene& scene);

// The frame description of `sim` now. Fields exist only for hoppers and silos with statistics, from
// the steady window on (Simulation::fields()); before that the frame has no arch and no heat map.
render::FrameInfo frame_info_of(const Simulation& sim, const FrameOverlays& overlays);

}  // namespace sg::gui
