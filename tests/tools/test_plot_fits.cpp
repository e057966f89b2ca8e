// tools/plot_fits.py, the χ² test the plots print beside every fit: its p-values against the χ²
// distribution's table, and the χ² it computes from a beverloo.json (the fixed-exponent fit's against
// fit_beverloo()'s own, for the 2D, slot and 3D forms; the free-exponent fit's, which beverloo.json does
// not record, on rates that follow a free power law exactly). Then beverloo.png of made-up sweeps whose
// legend must say whether each fit is rejected (p < 0.01). The first two need only /usr/bin/python3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/stats/beverloo.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/plot_check.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

class PlotFits : public test::TempDirTest {
 protected:
  // Runs Python `code` with tools/ on its path (no bytecode written into the checkout); its output.
  std::string python(const std::string& code) {
    std::ofstream(path("snippet.py")) << "import sys\nsys.path.insert(0, '" << test::source_dir() << "/tools')\n"
                                      << code;
    const test::CliResult r = test::run_shell("/usr/bin/python3 -B " + path("snippet.py"));
    EXPECT_EQ(r.code, 0) << r.output;
    return r.output;
  }
};

// Quasi-2D hopper, grains of 4 mm in a 12 mm gap (or a silo: three_d).
BeverlooLaw made_up_law(bool three_d, bool slot) {
  BeverlooLaw law;
  law.bulk_density = 1300;
  law.thickness = 0.012;
  law.diameter = 0.004;
  law.three_d = three_d;
  law.slot = slot;
  return law;
}

// Rates at 4, 6, 8, 12, 16 d of C (D0 − k d)^exponent (times the law's prefactor and, for the slot,
// T − k d), each off by its `bumps` entry in units of its 0.3 % error.
std::vector<OutletRate> made_up_rates(const BeverlooLaw& law, double exponent, const std::vector<double>& bumps) {
  const double C = 0.6, k = 1.4;
  std::vector<OutletRate> out;
  const double widths[] = {4, 6, 8, 12, 16};
  for (int i = 0; i < 5; ++i) {
    const double D0 = widths[i] * law.diameter;
    const double length = law.slot ? law.thickness - k * law.diameter : 1.0;
    const double w = C * law.prefactor() * length * std::pow(D0 - k * law.diameter, exponent);
    out.push_back({D0, w * (1 + 0.003 * bumps[i]), 0.003 * w});
  }
  return out;
}

TEST_F(PlotFits, PValuesFollowTheChiSquareDistribution) {
  // χ², dof and P(χ²_dof ≥ χ²) (the table's quantiles, and scipy.stats.chi2.sf for the others).
  const struct {
    double chi2;
    int dof;
    double p;
  } table[] = {{3.841458820694124, 1, 0.05},  {9.21034037197618, 2, 0.01},
               {11.070497693516351, 5, 0.05}, {15.08627246938899, 5, 0.01},
               {0.5, 3, 0.9188914116546758},  {2.0, 10, 0.9963401531726563},
               {50, 40, 0.1335748340856504},  {127.37399013725121, 5, 8.58454857177416e-26}};
  std::string code = "from plot_fits import chi2_p_value, rejected\n";
  for (const auto& t : table)
    code += "print(repr(chi2_p_value(" + std::to_string(t.chi2) + ", " + std::to_string(t.dof) + ")), rejected(" +
            std::to_string(t.chi2) + ", " + std::to_string(t.dof) + "))\n";
  code += "print(chi2_p_value(1.0, 0), rejected(1.0, 0))\n";
  std::istringstream out(python(code));
  for (const auto& t : table) {
    double p = 0;
    std::string verdict;
    ASSERT_TRUE(out >> p >> verdict) << "chi2 " << t.chi2;
    // std::to_string keeps 6 decimals of χ²: the p of the rounded χ², within 1e-6 relative.
    EXPECT_NEAR(p, t.p, 2e-6 * t.p + 1e-12) << "chi2 " << t.chi2 << ", dof " << t.dof;
    EXPECT_EQ(verdict, p < 0.01 ? "True" : "False") << "chi2 " << t.chi2;
  }
  std::string nan, verdict;
  ASSERT_TRUE(out >> nan >> verdict);
  EXPECT_EQ(nan, "nan");  // no degrees of freedom: no test
  EXPECT_EQ(verdict, "False");
}

TEST_F(PlotFits, ChiSquareOfEachFormMatchesTheFitters) {
  for (const auto& [three_d, slot] : {std::pair{false, false}, std::pair{false, true}, std::pair{true, false}}) {
    const BeverlooLaw law = made_up_law(three_d, slot);
    SCOPED_TRACE(law.form());
    // On a power law 1.6 (2.6 in 3D), not the dimensional one: the fixed fit has a large χ², the free
    // fit none.
    const std::vector<OutletRate> rates = made_up_rates(law, law.exponent() + 0.1, {0, 0, 0, 0, 0});
    const BeverlooFit fit = fit_beverloo(rates, law);
    std::ofstream(path("beverloo.json")) << beverloo_json(rates, fit, law);
    std::istringstream out(python("import json\nfrom plot_fits import beverloo_chi2\nentry = json.load(open('" +
                                  path("beverloo.json") +
                                  "'))\nprint(*beverloo_chi2(entry), *beverloo_chi2(entry, "
                                  "free=True))\n"));
    double chi2 = 0, free_chi2 = 0;
    int dof = 0, free_dof = 0;
    ASSERT_TRUE(out >> chi2 >> dof >> free_chi2 >> free_dof);
    EXPECT_GT(fit.chi2, 100.0);
    EXPECT_NEAR(chi2, fit.chi2, 1e-9 * fit.chi2);
    EXPECT_EQ(dof, fit.dof);
    EXPECT_LT(free_chi2, 1e-3) << "the free fit is exact on these rates (b = " << fit.b_free << ")";
    EXPECT_EQ(free_dof, 2);
  }
}

// A made-up sweep folder with beverloo.json of `rates` and the sweep.csv the arch plot reads.
std::string made_up_sweep(const std::string& dir, const std::vector<OutletRate>& rates, const BeverlooLaw& law,
                          BeverlooFit* fit) {
  std::filesystem::create_directories(dir);
  *fit = fit_beverloo(rates, law);
  std::ofstream(dir + "/beverloo.json") << beverloo_json(rates, *fit, law);
  std::ofstream csv(dir + "/sweep.csv");
  csv << "outlet_over_d,outlet_width_m,flow_rate_kg_s,uncertainty_kg_s,free_fall_arch_h_m\n";
  for (const auto& r : rates)
    csv << r.outlet_width / law.diameter << "," << r.outlet_width << "," << r.rate << "," << r.uncertainty << ","
        << 0.5 * r.outlet_width << "\n";
  return dir;
}

// "χ²/dof = 143.1/3 = 47.7" as the legend writes it for `fit`.
std::string chi2_text(const BeverlooFit& fit) {
  char text[96];
  std::snprintf(text, sizeof text, "χ²/dof = %.4g/%d = %.3g", fit.chi2, fit.dof, fit.chi2 / fit.dof);
  return text;
}

TEST_F(PlotFits, SweepLegendSaysWhetherEachFitIsRejected) {
  if (const std::string why = test::cannot_plot(); !why.empty()) GTEST_SKIP() << why;
  const BeverlooLaw law = made_up_law(false, false);
  BeverlooFit fit;
  // Rates on the 3/2 law within their errors: neither fit is rejected.
  const std::string good = made_up_sweep(path("good"), made_up_rates(law, 1.5, {0.5, -1, 0.8, 0.3, -0.6}), law, &fit);
  test::CliResult r = test::run_shell(test::plot_statistics_script() + " --legends " + good);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test::png_size(good + "/beverloo.png"), std::make_pair(1200, 900));
  EXPECT_NE(r.output.find("legend: Beverloo, exponent 3/2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(chi2_text(fit)), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("rejected by its χ²"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not rejected (p ≥ 0.01)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("title: good: flow rate against outlet width, 2D: $W = C"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("title: " + good), std::string::npos) << "a title that is a folder path\n" << r.output;

  // Rates on a power 1.6: the 3/2 law is rejected, the free exponent is not.
  const std::string bad = made_up_sweep(path("bad"), made_up_rates(law, 1.6, {0.5, -1, 0.8, 0.3, -0.6}), law, &fit);
  r = test::run_shell(test::plot_statistics_script() + " --legends " + bad);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::size_t fixed = r.output.find("legend: Beverloo, exponent 3/2:");
  const std::size_t free = r.output.find("legend: free exponent:");
  ASSERT_NE(fixed, std::string::npos) << r.output;
  ASSERT_NE(free, std::string::npos) << r.output;
  const std::string fixed_line = r.output.substr(fixed, r.output.find('\n', fixed) - fixed);
  const std::string free_line = r.output.substr(free, r.output.find('\n', free) - free);
  EXPECT_NE(fixed_line.find(chi2_text(fit)), std::string::npos) << fixed_line;
  EXPECT_NE(fixed_line.find(": rejected by its χ² (p < 0.01)"), std::string::npos) << fixed_line;
  double b = 0;
  ASSERT_EQ(std::sscanf(free_line.c_str() + free_line.find("b = "), "b = %lf", &b), 1) << free_line;
  EXPECT_NEAR(b, fit.b_free, 1e-3) << free_line;
  EXPECT_NEAR(b, 1.6, 0.01) << free_line;
  EXPECT_NE(free_line.find("not rejected (p ≥ 0.01)"), std::string::npos) << free_line;
  // The summary line says so too.
  EXPECT_NE(r.output.find("Beverloo (W = C rho_b T sqrt(g) (D0 - k d)^(3/2)): C = "), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sg
