// The panels of the left column (Dear ImGui). They change view settings directly and queue every
// change of the simulation as a command (SimulationRunner::push), applied between steps.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "gui/gui_app.h"
#include "gui/live_plots.h"

namespace sg::gui {

namespace {
// A message in red, wrapped at the panel's edge so that none of it is cut off.
void error_text(const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.4f, 0.4f, 1));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}
}  // namespace

void GuiApp::draw_panels(int height) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(float(panel_width_), float(height)));
  ImGui::Begin("Sandglass", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::PushItemWidth(150 * float(ui_scale_));
  if (ImGui::CollapsingHeader("Run", ImGuiTreeNodeFlags_DefaultOpen)) run_panel();
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) view_panel();
  if (ImGui::CollapsingHeader("Grain", ImGuiTreeNodeFlags_DefaultOpen)) grain_panel();
  if (ImGui::CollapsingHeader("Plots", ImGuiTreeNodeFlags_DefaultOpen)) plots_panel();
  if (ImGui::CollapsingHeader("Scene")) scene_panel();
  if (ImGui::CollapsingHeader("Output")) output_panel();
  ImGui::PopItemWidth();
  ImGui::End();
}

void GuiApp::run_panel() {
  const Simulation& sim = runner_.simulation();
  if (ImGui::Button(runner_.playing() ? "Pause" : "Play"))
    runner_.push(runner_.playing() ? SimCommand{Pause{}} : SimCommand{Play{}});
  ImGui::SameLine();
  if (ImGui::Button("Step")) runner_.push(RunSteps{1});
  ImGui::SameLine();
  if (ImGui::Button("Reset")) runner_.push(Reset{});
  int steps = runner_.steps_per_frame();
  if (ImGui::SliderInt("steps per frame", &steps, 1, 500, "%d", ImGuiSliderFlags_Logarithmic))
    runner_.push(SetStepsPerFrame{steps});
  if (sim.scene().outlet_wall >= 0) {
    bool open = sim.outlet_open();
    if (ImGui::Checkbox("outlet open", &open)) runner_.push(SetOutletOpen{open});
  }
  if (sim.scene().hopper) {
    bool recycle = sim.recycling();
    ImGui::SameLine();
    if (ImGui::Checkbox("recycling", &recycle)) runner_.push(SetRecycling{recycle});
  }
  const auto& series = sim.timeseries();
  ImGui::Text("t = %.4f s   step %llu   dt = %.3g s", runner_.time(), static_cast<unsigned long long>(sim.steps()),
              sim.scene().dt);
  ImGui::Text("%.0f frames/s   %.3g steps/s", rate_.frames_per_second(), rate_.steps_per_second());
  ImGui::Text("grains %zu   in hopper %lld", runner_.simulation().backend().grain_count(),
              series.empty() ? 0LL : static_cast<long long>(series.back().grains_in_hopper));
  if (!runner_.last_error().empty()) error_text(runner_.last_error());
}

void GuiApp::view_panel() {
  int map = view_.colour_map == render::ColourMap::Turbo ? 1 : 0;
  if (ImGui::Combo("colour map", &map, "viridis\0turbo\0"))
    view_.colour_map = map ? render::ColourMap::Turbo : render::ColourMap::Viridis;
  ImGui::Checkbox("auto speed range", &view_.auto_speed_range);
  if (!view_.auto_speed_range) {
    ImGui::InputDouble("min speed, m/s", &view_.speed_min, 0.05, 0.5, "%.3f");
    ImGui::InputDouble("max speed, m/s", &view_.speed_max, 0.05, 0.5, "%.3f");
    const std::string problem = view_.speed_range_problem();
    if (!problem.empty()) error_text(problem);
  }
  ImGui::Checkbox("free-fall highlight", &view_.free_fall);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90 * float(ui_scale_));
  ImGui::InputDouble("eps", &view_.free_fall_epsilon, 0.01, 0.05, "%.3f");
  view_.free_fall_epsilon = std::clamp(view_.free_fall_epsilon, 0.0, 10.0);
  ImGui::Checkbox("arch", &view_.overlays.arch);
  ImGui::SameLine();
  int definition = view_.overlays.arch_contact_number ? 1 : 0;
  ImGui::SetNextItemWidth(140 * float(ui_scale_));
  if (ImGui::Combo("##definition", &definition, "free fall\0contact number\0"))
    view_.overlays.arch_contact_number = definition == 1;
  // The definition's colour, as the view draws its arch (render::arch_colour).
  const render::Rgba8 arch = render::arch_colour(definition == 1 ? "contact-number" : "free-fall");
  ImGui::SameLine();
  ImGui::ColorButton("##arch colour", ImVec4(arch.r / 255.0f, arch.g / 255.0f, arch.b / 255.0f, 1.0f),
                     ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoPicker);
  const Scene& scene = runner_.simulation().scene();
  double level = view_.overlays.arch_level >= 0       ? view_.overlays.arch_level
                 : view_.overlays.arch_contact_number ? scene.statistics.contact_level
                                                      : scene.statistics.level;
  if (ImGui::InputDouble("lambda (level)", &level, 0.05, 0.25, "%.3f"))
    view_.overlays.arch_level = std::max(0.0, level);
  ImGui::Checkbox("heat map", &view_.overlays.heat_map);
  ImGui::SameLine();
  int field = int(view_.overlays.heat_field);
  ImGui::SetNextItemWidth(150 * float(ui_scale_));
  if (ImGui::Combo("##field", &field, "free-fall fraction\0contacts\0vertical velocity\0horizontal velocity\0"))
    view_.overlays.heat_field = FieldKind(field);
  ImGui::Checkbox("colour bar", &view_.colour_bar);
  if (!geometry_.three_dimensional) {
    ImGui::SameLine();
    ImGui::Checkbox("orbit camera", &view_.orbit);
  }
  if (ImGui::Button("Reset camera")) view_.reset_camera();
  ImGui::SameLine();
  ImGui::TextDisabled("drag: %s, wheel: zoom", view_.orbit || geometry_.three_dimensional ? "orbit" : "pan");
  // Always one line, so that the panels below do not jump when the fields start.
  const FieldAccumulator* fields = runner_.simulation().fields();
  if (!fields || fields->snapshots() == 0) ImGui::TextDisabled("arch and heat map: after the flow is steady");
  else ImGui::TextDisabled("arch and heat map: %zu samples of the fields", fields->snapshots());
}

void GuiApp::grain_panel() {
  if (!picked_id_) {
    ImGui::TextDisabled("click a grain to inspect it");
    return;
  }
  const GrainReport& r = report_;
  ImGui::Text("grain %d   radius %.3g mm", r.id, r.radius * 1e3);
  ImGui::Text("x     % .4g % .4g % .4g m", r.position.x, r.position.y, r.position.z);
  ImGui::Text("v     % .4g % .4g % .4g m/s", r.velocity.x, r.velocity.y, r.velocity.z);
  ImGui::Text("omega % .4g % .4g % .4g rad/s", r.angular_velocity.x, r.angular_velocity.y, r.angular_velocity.z);
  ImGui::Text("a     % .4g % .4g % .4g m/s^2", r.acceleration.x, r.acceleration.y, r.acceleration.z);
  std::string partners;
  for (int id : r.partner_ids) partners += (partners.empty() ? "" : ", ") + std::to_string(id);
  ImGui::TextWrapped("contacts %d (grains and walls); touching grains (amber): %s", r.contacts,
                     partners.empty() ? "none" : partners.c_str());
  if (ImGui::Button("Deselect")) picked_id_.reset();
}

void GuiApp::plots_panel() {
  const LivePlots p = live_plots(runner_.simulation().timeseries(), 400);
  if (p.time.empty()) return;
  const ImVec2 size(float(panel_width_) - 30 * float(ui_scale_), 48 * float(ui_scale_));
  // Each plot with its scale: the vertical axis runs from the smallest to the largest value shown, the
  // horizontal one over the time below.
  const auto plot = [&size](const char* title, const std::vector<float>& y, const char* unit) {
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "%s: %.4g %s", title, double(y.back()), unit);
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    const float top = *hi > *lo ? *hi : *lo + 1.0f;
    ImGui::PlotLines(("##" + std::string(title)).c_str(), y.data(), int(y.size()), 0, overlay, *lo, top, size);
    ImGui::TextDisabled("  axis %.4g to %.4g %s", double(*lo), double(top), unit);
  };
  plot("in hopper", p.grains_in_hopper, "grains");
  plot("discharged", p.discharged_mass, "kg");
  plot("flow rate", p.flow_rate, "kg/s");
  plot("kinetic energy", p.kinetic_energy, "J");
  ImGui::TextDisabled("time axis: t = %.4g to %.4g s", double(p.time.front()), double(p.time.back()));
}

void GuiApp::scene_panel() {
  ImGui::InputDouble(runner_.scene().silo ? "outlet diameter, m" : "outlet width, m", &edits_.outlet_width, 0.001,
                     0.005, "%.4f");
  ImGui::InputDouble("grain friction", &edits_.friction, 0.05, 0.1, "%.3f");
  ImGui::InputDouble("grain restitution", &edits_.restitution, 0.05, 0.1, "%.3f");
  ImGui::InputDouble("dt fraction of T_R", &edits_.dt_fraction, 0.01, 0.05, "%.3f");
  int count = int(std::min<long long>(edits_.grain_count, 2000000000LL));
  if (ImGui::InputInt("grain count", &count, 100, 1000)) edits_.grain_count = count;
  if (ImGui::Button("Restart with these")) restart_with_edits();
  ImGui::SameLine();
  if (ImGui::Button("Revert")) edits_ = current_edits(source_, runner_.scene()), edit_errors_.clear();
  for (const auto& e : edit_errors_) error_text(e);
  ImGui::TextDisabled("friction and restitution: grain-grain (the grains' material)");
}

void GuiApp::output_panel() {
  ImGui::InputText("##png", &screenshot_path_);
  ImGui::SameLine();
  if (ImGui::Button("Screenshot")) pending_screenshot_ = screenshot_path_;
  ImGui::InputText("##mp4", &movie_path_);
  ImGui::SameLine();
  if (ImGui::Button(movie_ ? "Stop movie" : "Record movie")) {
    try {
      if (movie_) stop_movie();
      else start_movie(movie_path_);
    } catch (const std::exception& e) {
      status_ = e.what();
    }
  }
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
}

}  // namespace sg::gui
