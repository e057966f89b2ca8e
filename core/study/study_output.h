// The files of a study (`sandglass study`, docs/study.md), each written atomically into its folder:
//   DIR/study.md          the table a person reads first, the fits, the notes
//   DIR/study.csv         one row per outlet: geometry, seeds, W, ρ_b, h and h/D0 per definition, flux check
//   DIR/study.json        everything: the run, each outlet's geometry and replicas, the fits
//   DIR/profiles.csv      horizontal profiles at the chosen heights, normalised, mean ± se over seeds
//   DIR/centerline.csv    the centre line, normalised, against the free fall from the arch
//   DIR/replicas.csv      one row per replica (replica_output.h)
//   DIR/outlet_<n>d/      fields.csv, arch.csv, centerline.csv of the ensemble-averaged fields,
//                         arch_band.csv (the seeds' contours) and seed_<S>/ with that replica's run files
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/study/outlet_statistics.h"
#include "core/study/study_fits.h"

namespace sg {

struct StudyReport {
  std::string scene, scene_file, backend;
  int threads = 0;          // per rank
  int ranks = 1;            // MPI ranks the replicas were split over
  bool three_d = false;     // a silo's study (r–z fields, the 3D law)
  double diameter = 0;      // d, the largest grain diameter, m
  double thickness = 0;     // T of a quasi-2D hopper, m
  double end_time = 0;      // s
  double settle_time = 0;   // s (the outlet opens then)
  double steady_after = 0;  // s after the opening before the fields' window starts
  std::vector<std::uint64_t> seeds;
  double size_factor = kStudySizeFactor;
  std::vector<double> profile_heights;  // in units of D0
  std::vector<OutletStudy> outlets;
  StudyFits fits;
  // The run of every replica at once.
  double wall_seconds = 0;
  std::uint64_t steps = 0;
  double particle_steps_per_second = 0;
  std::int64_t grains = 0;         // over all replicas
  std::vector<std::string> notes;  // the geometry's changes and the run's warnings
};

// "seed_7": a replica's folder inside its outlet's.
std::string seed_dir_name(std::uint64_t seed);

std::string study_csv(const StudyReport& r);
std::string study_json(const StudyReport& r);
std::string profiles_csv(const StudyReport& r);
std::string study_centerline_csv(const StudyReport& r);
std::string arch_band_csv(const OutletStudy& o);
std::string study_markdown(const StudyReport& r);  // study_report.cpp

// Every file above except the replicas' own (RunOutput writes those) and replicas.csv.
void write_study_files(const std::string& dir, const StudyReport& r);

}  // namespace sg
