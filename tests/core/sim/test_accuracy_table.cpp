// The Pareto front of run time against error, the noise flag and the CSV of `sandglass accuracy`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/sim/accuracy_table.h"

namespace sg {
namespace {

AccuracyRow row(const std::string& c, double wall, double error, double uncertainty = NAN) {
  AccuracyRow r;
  r.case_name = c;
  r.backend = "cpu";
  r.precision = "double";
  r.wall_seconds = wall;
  r.error = error;
  r.uncertainty = uncertainty;
  return r;
}

TEST(AccuracyTable, FrontHoldsTheRowsNoOtherRowBeatsOnBothTimeAndError) {
  std::vector<AccuracyRow> rows = {row("impact", 1.0, 0.10),  row("impact", 2.0, -0.01), row("impact", 3.0, 0.05),
                                   row("impact", 0.5, NAN),   row("hopper_flow_rate", 4.0, 0.2),
                                   row("hopper_flow_rate", 9.0, 0.0)};
  rows[5].reference = true;  // error 0 by definition: it must not dominate anything
  mark_pareto_front(rows);
  EXPECT_TRUE(rows[0].pareto);   // the fastest with an error
  EXPECT_TRUE(rows[1].pareto);   // slower but more accurate (|−0.01| < 0.10)
  EXPECT_FALSE(rows[2].pareto);  // row 1 is faster and more accurate
  EXPECT_FALSE(rows[3].pareto);  // no error, no place on the front
  EXPECT_TRUE(rows[4].pareto);   // alone in its case once the reference is left out
  EXPECT_FALSE(rows[5].pareto);
}

TEST(AccuracyTable, ErrorWithinItsUncertaintyIsFlagged) {
  EXPECT_TRUE(row("hopper_flow_rate", 1, -0.02, 0.03).within_noise());
  EXPECT_FALSE(row("hopper_flow_rate", 1, 0.05, 0.03).within_noise());
  EXPECT_FALSE(row("impact", 1, 0.0).within_noise());  // no statistical uncertainty: never noise
}

TEST(AccuracyTable, CsvHasOneLinePerRowAndWritesNaNAsNa) {
  std::vector<AccuracyRow> rows = {row("impact", 1.5, 0.25), row("hopper_arch_height", 2.0, NAN)};
  rows[1].detail = "no arch, none found";
  mark_pareto_front(rows);
  const std::string csv = accuracy_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "case,backend,precision,dt_over_rayleigh,skin_d,rebuild,role,wall_s,cpu_s,particle_steps_per_s,value,"
            "reference_value,error,uncertainty,within_noise,pareto_front,detail");
  EXPECT_NE(csv.find("\nimpact,cpu,double,0,0,half_skin,sweep,1.5,0,0,n/a,n/a,0.25,n/a,no,yes,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("no arch; none found"), std::string::npos);  // commas in free text cannot split a row
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
}

}  // namespace
}  // namespace sg
