#include "gui/gui_app.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <cmath>
#include <cstdio>

#include "render/image.h"
#ifdef SANDGLASS_WITH_MOVIE
#include "render/movie/movie_encoder.h"
#endif

namespace sg::gui {

namespace {
const render::Rgba8 kPickedRing{255, 255, 255, 255};  // white
const render::Rgba8 kPartnerRing{255, 200, 40, 255};  // amber: in neither viridis' nor turbo's low end

BackendOptions backend_options(const GuiOptions& o) {
  BackendOptions b;
  b.threads = o.threads;
  return b;
}
}  // namespace

GuiApp::GuiApp(const GuiOptions& options, GlfwWindowContext& window, SceneSource source, const Scene& scene)
    : options_(options),
      window_(window),
      runner_(scene, options.backend, backend_options(options)),
      source_(std::move(source)),
      edits_(current_edits(source_, scene)) {
  script_ = parse_script(options.script);
  view_.free_fall_epsilon = scene.statistics.epsilon;
  renderer_ = std::make_unique<render::GlRenderer>(window_);  // its text pass has its own ImGui context
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; never write imgui.ini
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_.window(), true);
  ImGui_ImplOpenGL3_Init("#version 450");
}

GuiApp::~GuiApp() {
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(imgui_);
}

// [SECTION] frame loop

int GuiApp::run() {
  std::printf("gui: %s\n", window_.description().c_str());
  std::fflush(stdout);
  while (!quit_ && !window_.should_close()) {
    // Nothing to step, script or record: wait for input (or 50 ms, for the panel's clocks) rather than
    // redraw the same frame as fast as the driver allows.
    const bool idle = frames_ > 0 && !runner_.busy() && script_next_ >= script_.size() && wait_frames_ == 0 &&
                      !movie_ && pending_screenshot_.empty();
    if (idle) glfwWaitEventsTimeout(0.05);
    else glfwPollEvents();
    int width = 0, height = 0;
    window_.framebuffer_size(width, height);
    // The view: right of the panels, even sizes (the movie encoder halves the chroma).
    ui_scale_ = ui_scale(height);
    panel_width_ = static_cast<int>(kPanelWidth * ui_scale_);
    ImGui::SetCurrentContext(imgui_);
    ImGui::GetIO().FontGlobalScale = static_cast<float>(ui_scale_);
    const int view_width = std::max(16, (width - panel_width_) & ~1), view_height = std::max(16, height & ~1);
    view_x_ = width - view_width;

    if (frames_ > 0 && wait_frames_ == 0 && runner_.owed_steps() == 0)
      while (script_next_ < script_.size() && !quit_ && run_script_command()) {
      }
    if (wait_frames_ > 0) --wait_frames_;
    runner_.advance_frame();
    if (runner_.generation() != geometry_generation_) {
      geometry_ = render::scene_geometry(runner_.simulation().scene());
      geometry_generation_ = runner_.generation();
      picked_id_.reset();
    }
    refresh_pick();

    const render::GlApi& gl = window_.gl();
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl.Viewport(0, 0, width, height);
    gl.ClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw_view(view_x_, view_width, view_height);

    ImGui::SetCurrentContext(imgui_);  // the renderer's text pass switched to its own
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handle_mouse(view_x_, view_width, view_height);
    draw_panels(height);
    ImGui::Render();
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl.Viewport(0, 0, width, height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    if (!pending_screenshot_.empty()) {
      take_screenshot(pending_screenshot_, width, height);
      pending_screenshot_.clear();
      screenshot_from_script_ = false;
    }
    window_.swap_buffers();
    ++frames_;
    rate_.tick(glfwGetTime(), runner_.simulation().steps());
  }
  stop_movie();
  return exit_code_;
}

void GuiApp::draw_view(int view_x, int view_width, int view_height) {
  Simulation& sim = runner_.simulation();
  Backend& backend = sim.backend();
  const std::size_t n = backend.grain_count();
  grains_.resize(n);
  backend.pack_instances(grains_.data(), MemorySpace::Host, sim.scene().gravity);
  renderer_->upload_instances(grains_.data(), n);

  render::ViewOptions options;
  try {
    options = view_.view_options(view_width, view_height, geometry_.three_dimensional);
  } catch (const std::exception& e) {  // a view the settings cannot give (a window too small, say)
    status_ = e.what();
    return;
  }
  options.samples = options_.samples;
  geometry_.free_fall_epsilon = view_.free_fall_epsilon;
  render::RenderScene scene = render::build_render_scene(geometry_, options, frame_info_of(sim, view_.overlays),
                                                         render::max_speed(grains_.data(), n));
  camera_ = scene.camera;
  if (picked_id_) {
    const double ring = std::max(2.0, view_height / 300.0);
    ParticleView v = backend.host_view();
    for (std::size_t j : report_.partner_index)
      if (j < v.count)
        append_grain_ring(camera_, {v.x[j], v.y[j], v.z[j]}, v.radius[j], ring, kPartnerRing, scene.overlay_triangles);
    append_grain_ring(camera_, report_.position, report_.radius, ring, kPickedRing, scene.overlay_triangles);
  }
  renderer_->draw(scene, n);
  if (movie_) {
    // One movie frame per drawn frame, shown at k / fps whatever the simulated time (a reset turns it back).
    const render::RgbaImage frame = renderer_->read_pixels();
    try {
      if (frame.width != movie_->width() || frame.height != movie_->height())
        throw std::runtime_error("the window changed size while recording; the movie stops here");
      movie_->push(frame.pixels.data(), std::size_t(frame.width) * 4, double(movie_frames_++) / kMovieFps);
    } catch (const std::exception& e) {
      status_ = e.what();
      std::fprintf(stderr, "error: movie %s: %s\n", movie_path_.c_str(), e.what());
      stop_movie();
    }
  }
  renderer_->present(0, view_x, 0);
}

void GuiApp::handle_mouse(int view_x, int view_width, int view_height) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse) return;
  // Window coordinates → framebuffer pixels (they differ on high-DPI screens).
  const ImVec2 m(io.MousePos.x * io.DisplayFramebufferScale.x, io.MousePos.y * io.DisplayFramebufferScale.y);
  const bool inside = m.x >= view_x && m.x < view_x + view_width && m.y >= 0 && m.y < view_height;
  const bool orbiting = view_.orbit || geometry_.three_dimensional;
  if (inside && io.MouseWheel != 0) view_.scroll(io.MouseWheel, m.x - view_x, m.y, view_width, view_height);
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) || ImGui::IsMouseDragging(ImGuiMouseButton_Right))
    view_.drag(io.MouseDelta.x * io.DisplayFramebufferScale.x, io.MouseDelta.y * io.DisplayFramebufferScale.y,
               orbiting);
  // A click is a press and release that never moved past the drag threshold (a drag pans instead).
  const double threshold = io.MouseDragThreshold;
  if (inside && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
      io.MouseDragMaxDistanceSqr[ImGuiMouseButton_Left] < threshold * threshold)
    click(m.x, m.y);
}

void GuiApp::click(double window_x, double window_y) {
  const ParticleView v = runner_.simulation().backend().host_view();
  const std::optional<std::size_t> hit = pick_grain(camera_, window_x - view_x_, window_y, v);
  if (!hit) {
    picked_id_.reset();
    std::printf("picked nothing at %.1f %.1f\n", window_x, window_y);
  } else {
    report_ = grain_report(v, *hit);
    picked_id_ = report_.id;
    std::printf("state at step %llu time %.17g s\n%s\n", static_cast<unsigned long long>(runner_.simulation().steps()),
                runner_.time(), report_line(report_).c_str());
  }
  std::fflush(stdout);
}

void GuiApp::refresh_pick() {
  if (!picked_id_) return;
  const ParticleView v = runner_.simulation().backend().host_view();
  for (std::size_t i = 0; i < v.count; ++i)
    if (v.id[i] == *picked_id_) {
      report_ = grain_report(v, i);
      return;
    }
  picked_id_.reset();  // deleted (recycling off)
}

// [SECTION] outputs

void GuiApp::take_screenshot(const std::string& path, int width, int height) {
  try {
    render::write_png(path, render::read_framebuffer(window_.gl(), 0, width, height));
    status_ = "wrote " + path;
    std::printf("screenshot %s %dx%d\n", path.c_str(), width, height);
  } catch (const std::exception& e) {
    status_ = e.what();
    std::fprintf(stderr, "error: %s\n", e.what());
    if (screenshot_from_script_) exit_code_ = 1, quit_ = true;  // a script cannot go on without its file
  }
  std::fflush(stdout);
}

void GuiApp::start_movie(const std::string& path) {
#ifdef SANDGLASS_WITH_MOVIE
  stop_movie();
  int width = 0, height = 0;
  window_.framebuffer_size(width, height);
  render::MovieSettings s;
  s.path = path;
  s.width = std::max(16, (width - panel_width_) & ~1), s.height = std::max(16, height & ~1);
  s.fps = kMovieFps;
  movie_ = std::make_unique<render::MovieEncoder>(s);
  movie_frames_ = 0;
  status_ = "recording " + path;
#else
  throw std::runtime_error("movie " + path + ": this build has no movie encoder (FFmpeg development files)");
#endif
}

void GuiApp::stop_movie() {
  if (!movie_) return;
  std::unique_ptr<render::FrameSink> movie = std::move(movie_);
  try {
    movie->finish();
    status_ = "wrote " + movie_path_ + " (" + std::to_string(movie_frames_) + " frames)";
    std::printf("movie %s %lld frames\n", movie_path_.c_str(), movie_frames_);
  } catch (const std::exception& e) {
    status_ = e.what();
    std::fprintf(stderr, "error: movie %s: %s\n", movie_path_.c_str(), e.what());
  }
  std::fflush(stdout);
}

void GuiApp::restart_with_edits() {
  try {
    const LoadedScene loaded = load_edited_scene(source_, edits_);
    edit_errors_.clear();
    source_ = apply_edits(source_, edits_);
    runner_.push(Restart{loaded.scene});
  } catch (const SceneError& e) {
    edit_errors_ = e.errors();
    for (const auto& line : edit_errors_) std::fprintf(stderr, "error: %s\n", line.c_str());
  }
}

void GuiApp::set_overlay(const std::string& name, std::optional<bool> on) {
  bool* flag = name == "free-fall"  ? &view_.free_fall
               : name == "arch"     ? &view_.overlays.arch
               : name == "heat-map" ? &view_.overlays.heat_map
                                    : &view_.colour_bar;
  *flag = on ? *on : !*flag;
}

}  // namespace sg::gui
