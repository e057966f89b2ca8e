#include "core/study/outlet_statistics.h"

#include <cmath>
#include <limits>

#include "core/physics/sphere.h"
#include "core/stats/field_measures.h"

namespace sg {

const std::array<const char*, kArchDefinitions> kArchDefinitionNames = {"free_fall", "contact_number", "velocity"};

const char* seed_status_name(SeedStatus s) {
  switch (s) {
    case SeedStatus::Steady: return "steady";
    case SeedStatus::NoSteadyState: return "no_steady_state";
    case SeedStatus::Unstable: return "unstable";
  }
  return "unknown";
}

namespace {

constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// Mean ± standard error of one quantity over the used seeds.
template <class F>
EnsembleMean over_used(const std::vector<SeedResult>& seeds, F&& value) {
  std::vector<double> v;
  for (const SeedResult& s : seeds)
    if (s.status == SeedStatus::Steady && std::isfinite(value(s))) v.push_back(value(s));
  return ensemble_mean(v);
}

// The seed's status and its numbers from its run; `arches` gets the arches of its fields (none without).
SeedResult seed_result(const SeedRun& run, const Scene& scene, double gravity, std::vector<ArchResult>& arches) {
  const RunSummary& sum = *run.summary;
  SeedResult r;
  r.seed = sum.seed;
  r.replica = sum.replica;
  r.arch_height.fill(kNoValue);
  if (sum.unstable) {
    r.status = SeedStatus::Unstable;
    r.note = "stopped as unstable: " + sum.instability;
  } else if (!sum.steady.found || !sum.flow_rate.valid) {
    r.status = SeedStatus::NoSteadyState;
    r.note = !sum.flow_rate.valid ? "no flow rate: " + sum.flow_rate.note : sum.steady.note;
  } else if (sum.steady.drifting) {
    r.note = "its rate drifts between the halves of the steady window";
  }
  r.rate = sum.steady.found ? sum.steady.rate.rate : kNoValue;
  r.rate_error = sum.steady.found ? sum.steady.rate.uncertainty : kNoValue;
  r.window_rate = sum.flow_rate.valid ? sum.flow_rate.rate : kNoValue;
  const HopperSpec& h = *scene.hopper;
  const double rho_s = scene.materials[h.grain_material].density;
  if (!run.fields || run.fields->snapshots() == 0) {
    r.field_rate = r.bulk_density = r.bed_depth = kNoValue;
    if (r.status == SeedStatus::Steady) r.status = SeedStatus::NoSteadyState, r.note = "no time-averaged fields";
    return r;
  }
  const FieldAccumulator& f = *run.fields;
  r.field_rate = plane_mass_flux(f, 0.0, rho_s);
  r.bulk_density = bulk_density(f, scene);
  arches = find_arches(f, scene.statistics, 0.5 * h.outlet_width, gravity);
  for (int a = 0; a < kArchDefinitions; ++a) r.arch_height[a] = arches[a].arch ? arches[a].height : kNoValue;
  // The settled depth: the grains left in the hopper at the measured solid fraction ρ_b/ρ_s.
  double volume = 0;
  for (const ExplicitGrain& g : scene.grains) volume += sphere_volume(g.radius);
  const double mean_volume = scene.grains.empty() ? 0.0 : volume / static_cast<double>(scene.grains.size());
  const double area = h.shape == HopperSpec::Shape::Cylinder ? 0.25 * kPi * h.width * h.width : h.width * h.thickness;
  r.bed_depth = r.bulk_density > 0 ? run.grains_in_hopper * mean_volume / (r.bulk_density / rho_s * area) : kNoValue;
  return r;
}

std::vector<HorizontalProfile> horizontal_profiles(const std::vector<const FieldAccumulator*>& used,
                                                   const OutletStudy& o, const std::vector<double>& heights) {
  std::vector<HorizontalProfile> out;
  const double d0 = o.geometry.outlet_width, vscale = 1.0 / std::sqrt(o.gravity * d0);
  for (double c : heights) {
    HorizontalProfile p;
    p.z_over_d0 = c;
    std::vector<std::vector<ProfilePoint>> lines;
    for (const FieldAccumulator* f : used)
      lines.push_back(horizontal_profile(*f, c * d0, epsilon_index(*f, o.statistics.epsilon),
                                         o.statistics.min_samples));
    const std::size_t columns = lines.empty() ? 0 : lines[0].size();
    for (std::size_t i = 0; i < columns; ++i) {
      ProfileSample s;
      s.x_over_d0 = lines[0][i].u / d0;
      std::vector<double> vz, packing, free_fall, contacts;
      for (const auto& line : lines) {
        const ProfilePoint& q = line[i];
        packing.push_back(q.packing);
        if (!q.valid) continue;
        vz.push_back(q.vz * vscale), free_fall.push_back(q.free_fall), contacts.push_back(q.contacts);
      }
      s.vz = ensemble_mean(vz), s.packing = ensemble_mean(packing);
      s.free_fall = ensemble_mean(free_fall), s.contacts = ensemble_mean(contacts);
      p.points.push_back(s);
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<CenterlineSample> centerline_profile(const std::vector<const FieldAccumulator*>& used,
                                                 const OutletStudy& o) {
  std::vector<CenterlineSample> out;
  if (used.empty()) return out;
  const FieldGrid& g = used[0]->grid();
  const double d0 = o.geometry.outlet_width, vscale = 1.0 / std::sqrt(o.gravity * d0);
  const double h = o.ensemble_arches.empty() ? kNoValue : o.ensemble_arches[0].height;
  const int i = g.centre_column();
  for (int k = 0; k < g.nz; ++k) {
    CenterlineSample s;
    const double z = g.z_centre(k);
    s.z_over_d0 = z / d0;
    std::vector<double> vz, free_fall;
    for (const FieldAccumulator* f : used) {
      const CellAverages c = f->cell(i, k);
      if (c.samples < o.statistics.min_samples) continue;
      vz.push_back(c.vz * vscale);
      free_fall.push_back(c.free_fall.at(epsilon_index(*f, o.statistics.epsilon)));
    }
    s.vz = ensemble_mean(vz), s.free_fall = ensemble_mean(free_fall);
    s.free_fall_prediction = std::isfinite(h) && z < h ? -std::sqrt(2 * (h - z) / d0) : kNoValue;
    out.push_back(s);
  }
  return out;
}

}  // namespace

OutletStudy summarize_outlet(const OutletGeometry& geometry, const Scene& scene, const std::vector<SeedRun>& runs,
                             const std::vector<double>& profile_heights) {
  OutletStudy o;
  o.geometry = geometry;
  const HopperSpec& h = *scene.hopper;
  o.diameter = h.sizes.largest();
  o.grain_density = scene.materials[h.grain_material].density;
  o.gravity = std::sqrt(glm::dot(scene.gravity, scene.gravity));
  o.statistics = scene.statistics;
  std::vector<const FieldAccumulator*> used;
  std::array<std::vector<Polyline>, kArchDefinitions> contours;  // the used seeds' arches
  double block_errors = 0;
  for (const SeedRun& run : runs) {
    std::vector<ArchResult> arches;
    o.seeds.push_back(seed_result(run, scene, o.gravity, arches));
    if (o.seeds.back().status != SeedStatus::Steady) continue;
    ++o.used;
    used.push_back(run.fields);
    block_errors += o.seeds.back().rate_error;
    for (int a = 0; a < kArchDefinitions; ++a)
      if (arches[a].arch) contours[a].push_back(*arches[a].arch);
  }
  o.mean_block_error = o.used ? block_errors / o.used : kNoValue;
  o.rate = over_used(o.seeds, [](const SeedResult& s) { return s.rate; });
  o.window_rate = over_used(o.seeds, [](const SeedResult& s) { return s.window_rate; });
  o.field_rate = over_used(o.seeds, [](const SeedResult& s) { return s.field_rate; });
  o.bulk_density = over_used(o.seeds, [](const SeedResult& s) { return s.bulk_density; });
  o.bed_depth = over_used(o.seeds, [](const SeedResult& s) { return s.bed_depth; });
  o.flux_difference = over_used(o.seeds, [](const SeedResult& s) {
    return s.window_rate > 0 ? (s.field_rate - s.window_rate) / s.window_rate : kNoValue;
  });
  for (int a = 0; a < kArchDefinitions; ++a)
    o.arch_height[a] = over_used(o.seeds, [a](const SeedResult& s) { return s.arch_height[a]; });
  if (used.empty()) return o;

  // The statistical arch: the arch of the ensemble-averaged fields, and the band of the seeds' own.
  const double half = 0.5 * geometry.outlet_width;
  o.fields = std::make_unique<FieldAccumulator>(summed_fields(used));
  o.ensemble_arches = find_arches(*o.fields, o.statistics, half, o.gravity);
  std::vector<double> xs;
  constexpr int kBandPoints = 41;
  for (int j = 0; j < kBandPoints; ++j) xs.push_back(-half + 2 * half * j / (kBandPoints - 1));
  for (int a = 0; a < kArchDefinitions; ++a) o.bands[a] = arch_band(contours[a], xs);
  o.profiles = horizontal_profiles(used, o, profile_heights);
  o.centerline = centerline_profile(used, o);
  return o;
}

}  // namespace sg
