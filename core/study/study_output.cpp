#include "core/study/study_output.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <cstdio>
#include <limits>

#include "core/io/atomic_file.h"
#include "core/io/json_text.h"
#include "core/io/output_writes.h"
#include "core/sim/run_output.h"
#include "core/version.h"

namespace sg {

namespace {

using Json = nlohmann::ordered_json;
constexpr double kNoEntry = std::numeric_limits<double>::quiet_NaN();

Json value(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// {"mean", "standard_error", "seeds"}: null where there is none (no seed, or one).
Json over_seeds(const EnsembleMean& m, double scale = 1.0) {
  return {{"mean", m.n ? value(m.mean * scale) : Json(nullptr)},
          {"standard_error", m.n >= 2 ? value(m.error * scale) : Json(nullptr)},
          {"seeds", m.n}};
}

// "%.6g," of each value.
std::string row(std::initializer_list<double> values) {
  std::string out;
  char b[32];
  for (double v : values) {
    std::snprintf(b, sizeof b, "%.6g,", v);
    out += b;
  }
  return out;
}

std::string d_label(const OutletStudy& o) { return outlet_label(o.geometry.outlet_width, o.diameter); }
double over_d(const OutletStudy& o) { return o.geometry.outlet_width / o.diameter; }

// The mean and its standard error (NaN for fewer than two seeds), scaled.
double mean(const EnsembleMean& m, double scale = 1.0) { return m.n ? m.mean * scale : kNoEntry; }
double error(const EnsembleMean& m, double scale = 1.0) { return m.n >= 2 ? m.error * scale : kNoEntry; }

Json outlet_json(const OutletStudy& o) {
  Json j;
  const double d0 = o.geometry.outlet_width;
  j["label"] = d_label(o);
  j["outlet_width_m"] = d0;
  j["outlet_over_d"] = over_d(o);
  const OutletGeometry& g = o.geometry;
  j["geometry"] = {{"width_m", g.width},
                   {"height_m", g.height},
                   {"grains", g.grains},
                   {"bed_depth_estimated_m", g.bed_depth},
                   {"fill_top_m", g.fill_top},
                   {"widened", g.widened},
                   {"grains_added", g.grains_added}};
  j["bed_depth_measured_m"] = over_seeds(o.bed_depth);
  j["seeds"] = static_cast<int>(o.seeds.size());
  j["steady_seeds"] = o.used;
  j["flow_rate_kg_per_s"] = over_seeds(o.rate);
  j["mean_block_error_kg_per_s"] = value(o.mean_block_error);
  j["bulk_density_kg_per_m3"] = over_seeds(o.bulk_density);
  for (int a = 0; a < kArchDefinitions; ++a) {
    const char* name = kArchDefinitionNames[a];
    j["arch_height_m"][name] = over_seeds(o.arch_height[a]);
    j["arch_height_over_D0"][name] = over_seeds(o.arch_height[a], 1.0 / d0);
    j["ensemble_arch_height_m"][name] = o.ensemble_arches.empty() ? Json(nullptr) : value(o.ensemble_arches[a].height);
  }
  j["flux_check"] = {{"plane_z_m", 0.0},
                     {"field_flow_rate_kg_per_s", over_seeds(o.field_rate)},
                     {"counted_flow_rate_kg_per_s", over_seeds(o.window_rate)},
                     {"relative_difference", over_seeds(o.flux_difference)},
                     {"note", "W_fields = sum over the outlet plane's cells of -rho_s phi v_z A; counted W over the "
                              "same window as the fields (flow.steady_after on); relative difference per seed"}};
  Json seeds = Json::array();
  for (const SeedResult& s : o.seeds) {
    Json r;
    r["seed"] = s.seed;
    r["replica"] = s.replica;
    r["status"] = seed_status_name(s.status);
    r["note"] = s.note;
    r["flow_rate_kg_per_s"] = value(s.rate);
    r["block_error_kg_per_s"] = value(s.rate_error);
    r["window_flow_rate_kg_per_s"] = value(s.window_rate);
    r["field_flow_rate_kg_per_s"] = value(s.field_rate);
    r["bulk_density_kg_per_m3"] = value(s.bulk_density);
    r["bed_depth_m"] = value(s.bed_depth);
    for (int a = 0; a < kArchDefinitions; ++a) r["arch_height_m"][kArchDefinitionNames[a]] = value(s.arch_height[a]);
    seeds.push_back(r);
  }
  j["replicas"] = seeds;
  return j;
}

Json fits_json(const StudyFits& f) {
  Json j;
  j["bulk_density_kg_per_m3"] = f.bulk_density;
  j["beverloo"] = Json::array();
  for (const BeverlooStudyFit& b : f.beverloo) {
    Json e = b.ok ? Json::parse(beverloo_json(b.data, b.fit, b.law)) : Json{{"law", {{"form", b.law.form()}}}};
    e["fitted"] = b.ok;
    e["note"] = b.note;
    j["beverloo"].push_back(e);
  }
  j["arch_height_lines"] = Json::array();
  for (const ArchLineFit& l : f.arch_lines) {
    Json e{{"definition", l.definition}, {"equation", "h = intercept + slope D0"}, {"fitted", l.fit.valid}};
    e["slope"] = value(l.fit.slope), e["slope_err"] = value(l.fit.slope_err);
    e["intercept_m"] = value(l.fit.intercept), e["intercept_err_m"] = value(l.fit.intercept_err);
    e["r2"] = value(l.fit.r2), e["chi2"] = value(l.fit.chi2), e["dof"] = l.fit.dof;
    e["note"] = l.fit.note;
    e["points"] = Json::array();
    for (std::size_t i = 0; i < l.height.size(); ++i)
      e["points"].push_back({{"outlet_width_m", l.outlet_width[i]},
                             {"height_m", l.height[i]},
                             {"error_m", l.error.empty() ? Json(nullptr) : value(l.error[i])}});
    j["arch_height_lines"].push_back(e);
  }
  j["notes"] = f.notes;
  return j;
}

}  // namespace

std::string seed_dir_name(std::uint64_t seed) { return "seed_" + std::to_string(seed); }

std::string study_csv(const StudyReport& r) {
  std::string out =
      "outlet_over_d,outlet_width_m,hopper_width_m,hopper_height_m,grains,bed_depth_estimated_m,bed_depth_measured_m,"
      "seeds,steady_seeds,flow_rate_kg_per_s,flow_rate_se_kg_per_s,bulk_density_kg_per_m3,bulk_density_se_kg_per_m3";
  for (const char* a : kArchDefinitionNames)
    out += std::string(",h_") + a + "_m,h_" + a + "_se_m,h_over_D0_" + a + ",h_over_D0_" + a +
           "_se,ensemble_h_over_D0_" + a;
  out += ",field_flow_rate_kg_per_s,field_flow_rate_se_kg_per_s,counted_window_flow_rate_kg_per_s,"
         "flux_relative_difference,flux_relative_difference_se\n";
  for (const OutletStudy& o : r.outlets) {
    const OutletGeometry& g = o.geometry;
    const double d0 = g.outlet_width;
    std::string line = row({over_d(o), d0, g.width, g.height, static_cast<double>(g.grains), g.bed_depth,
                            mean(o.bed_depth), static_cast<double>(o.seeds.size()), static_cast<double>(o.used),
                            mean(o.rate), error(o.rate), mean(o.bulk_density), error(o.bulk_density)});
    for (int a = 0; a < kArchDefinitions; ++a) {
      const double ens = o.ensemble_arches.empty() ? kNoEntry : o.ensemble_arches[a].height / d0;
      line += row({mean(o.arch_height[a]), error(o.arch_height[a]), mean(o.arch_height[a], 1 / d0),
                   error(o.arch_height[a], 1 / d0), ens});
    }
    line += row({mean(o.field_rate), error(o.field_rate), mean(o.window_rate), mean(o.flux_difference),
                 error(o.flux_difference)});
    line.back() = '\n';
    out += line;
  }
  return out;
}

std::string study_json(const StudyReport& r) {
  Json j;
  j["sandglass_version"] = sandglass_version();
  j["scene"] = r.scene;
  put_path(j, "scene_file", r.scene_file);
  j["kind"] = r.three_d ? "silo" : "quasi-2D hopper";
  j["backend"] = r.backend;
  j["threads"] = r.threads;
  j["mpi_ranks"] = r.ranks;
  j["grain_diameter_m"] = r.diameter;
  j["thickness_m"] = r.three_d ? Json(nullptr) : Json(r.thickness);
  j["end_time_s"] = r.end_time;
  j["settle_time_s"] = r.settle_time;
  j["steady_after_s"] = r.steady_after;
  j["seeds"] = r.seeds;
  j["size_factor"] = r.size_factor;
  j["nominal_packing"] = kNominalPacking;
  j["profile_heights_over_D0"] = r.profile_heights;
  j["run"] = {{"replicas", static_cast<int>(r.outlets.size() * r.seeds.size())},
              {"grains", r.grains},
              {"steps", r.steps},
              {"wall_seconds", r.wall_seconds},
              {"particle_steps_per_second", r.particle_steps_per_second}};
  j["statistics"] =
      "per outlet: mean and standard error of the mean over the seeds whose discharge became steady (flow rate over "
      "the detected steady window); other seeds are listed with their status and left out";
  j["outlets"] = Json::array();
  for (const OutletStudy& o : r.outlets) j["outlets"].push_back(outlet_json(o));
  j["fits"] = fits_json(r.fits);
  j["notes"] = r.notes;
  return json_file_text(j);
}

std::string profiles_csv(const StudyReport& r) {
  std::string out =
      "outlet_over_d,outlet_width_m,z_over_D0,x_over_D0,vz_over_sqrt_gD0,vz_over_sqrt_gD0_se,packing_fraction,"
      "packing_fraction_se,free_fall_fraction,free_fall_fraction_se,contacts_per_grain,contacts_per_grain_se,"
      "seeds_sampled,seeds\n";
  for (const OutletStudy& o : r.outlets)
    for (const HorizontalProfile& p : o.profiles)
      for (const ProfileSample& s : p.points) {
        std::string line = row({over_d(o), o.geometry.outlet_width, p.z_over_d0, s.x_over_d0, mean(s.vz), error(s.vz),
                                mean(s.packing), error(s.packing), mean(s.free_fall), error(s.free_fall),
                                mean(s.contacts), error(s.contacts), static_cast<double>(s.vz.n),
                                static_cast<double>(s.packing.n)});
        line.back() = '\n';
        out += line;
      }
  return out;
}

std::string study_centerline_csv(const StudyReport& r) {
  std::string out =
      "outlet_over_d,z_over_D0,vz_over_sqrt_gD0,vz_over_sqrt_gD0_se,free_fall_fraction,free_fall_fraction_se,"
      "seeds_sampled,free_fall_prediction_over_sqrt_gD0\n";
  for (const OutletStudy& o : r.outlets)
    for (const CenterlineSample& s : o.centerline) {
      std::string line = row({over_d(o), s.z_over_d0, mean(s.vz), error(s.vz), mean(s.free_fall), error(s.free_fall),
                              static_cast<double>(s.vz.n), s.free_fall_prediction});
      line.back() = '\n';
      out += line;
    }
  return out;
}

std::string arch_band_csv(const OutletStudy& o) {
  std::string out = "definition,x_m,x_over_D0,ensemble_z_m,seeds_mean_z_m,seeds_std_z_m,seeds\n";
  const double d0 = o.geometry.outlet_width;
  for (int a = 0; a < kArchDefinitions; ++a)
    for (const ArchBandPoint& p : o.bands[a]) {
      const bool has = !o.ensemble_arches.empty() && o.ensemble_arches[a].arch;
      const double z = has ? height_at_centre(*o.ensemble_arches[a].arch, p.x) : kNoEntry;
      std::string line = std::string(kArchDefinitionNames[a]) + "," +
                         row({p.x, p.x / d0, z, p.mean_z, p.std_z, static_cast<double>(p.n)});
      line.back() = '\n';
      out += line;
    }
  return out;
}

void write_study_files(const std::string& dir, const StudyReport& r) {
  ensure_directory(dir);
  OutputWrites writes;  // one file that cannot be written must not cost the others
  const auto file = [&](const std::string& path, const std::function<std::string()>& text) {
    writes.attempt(path, [&] { write_file_atomically(path, text()); });
  };
  for (const OutletStudy& o : r.outlets) {
    const std::string sub = dir + "/" + d_label(o);
    writes.attempt(sub, [&] {
      ensure_directory(sub);
      if (o.fields) write_statistics_files(sub, *o.fields, o.statistics, o.geometry.outlet_width);
    });
    file(sub + "/arch_band.csv", [&] { return arch_band_csv(o); });
  }
  file(dir + "/profiles.csv", [&] { return profiles_csv(r); });
  file(dir + "/centerline.csv", [&] { return study_centerline_csv(r); });
  file(dir + "/study.csv", [&] { return study_csv(r); });
  file(dir + "/study.json", [&] { return study_json(r); });
  file(dir + "/study.md", [&] { return study_markdown(r); });
  writes.finish();
}

}  // namespace sg
