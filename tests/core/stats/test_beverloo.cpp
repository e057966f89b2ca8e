#include "core/stats/beverloo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sg {
namespace {

// Glass beads of 1 mm in a 5 mm-thick quasi-2D hopper (2D), 2 mm beads in a silo (3D).
BeverlooLaw law_2d() {
  BeverlooLaw law;
  law.bulk_density = 2500.0 * 0.6;  // kg/m³: bead density × random packing
  law.thickness = 5e-3;             // m
  law.diameter = 1e-3;              // m
  law.gravity = 9.81;               // m/s²
  return law;
}

BeverlooLaw law_3d() {
  BeverlooLaw law = law_2d();
  law.thickness = 0;  // ignored in 3D
  law.diameter = 2e-3;
  law.three_d = true;
  return law;
}

// Standard normal deviates by Box–Muller on mt19937_64, whose output the standard fixes (unlike
// std::normal_distribution's), so that the fixed seed gives the same data with any library.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::mt19937_64 rng_;
};

// Rates from the law at D0/d = first..last, with relative Gaussian noise `noise` (0: exact) and a
// stated 1-σ uncertainty `stated` × the true rate.
std::vector<OutletRate> synthetic(const BeverlooLaw& law, double C, double k, int first, int last, double noise,
                                  double stated, std::uint64_t seed) {
  Gaussian z(seed);
  std::vector<OutletRate> out;
  for (int ratio = first; ratio <= last; ++ratio) {
    const double d0 = ratio * law.diameter;
    const double w = law.rate(C, k, d0);
    out.push_back({d0, w * (1.0 + noise * z()), stated * w});
  }
  return out;
}

void expect_within_3_sigma(const BeverlooFit& fit, double C, double k, double b) {
  EXPECT_TRUE(fit.converged) << fit.note;
  EXPECT_GT(fit.C_err, 0);
  EXPECT_LT(fit.C_err, 0.1 * C);
  EXPECT_GT(fit.k_err, 0);
  EXPECT_LT(std::abs(fit.C - C), 3 * fit.C_err) << "C = " << fit.C << " ± " << fit.C_err;
  EXPECT_LT(std::abs(fit.k - k), 3 * fit.k_err) << "k = " << fit.k << " ± " << fit.k_err;
  // C and k trade off against each other: a larger annulus needs a larger coefficient.
  EXPECT_GT(fit.cov_Ck, 0);
  EXPECT_GT(fit.b_free_err, 0);
  EXPECT_LT(fit.b_free_err, 0.1 * b);
  EXPECT_LT(std::abs(fit.b_free - b), 3 * fit.b_free_err) << "b = " << fit.b_free << " ± " << fit.b_free_err;
  // 1 % noise with 1 % stated uncertainty: χ²/dof near 1.
  EXPECT_GT(fit.chi2 / fit.dof, 0.2);
  EXPECT_LT(fit.chi2 / fit.dof, 3.0);
}

TEST(Beverloo, Recovers2DConstantsFromNoisyRates) {
  const BeverlooLaw law = law_2d();
  const auto data = synthetic(law, 0.58, 1.4, 4, 16, 0.01, 0.01, 20240611);
  const BeverlooFit fit = fit_beverloo(data, law);
  EXPECT_EQ(fit.dof, 11);
  expect_within_3_sigma(fit, 0.58, 1.4, 1.5);
}

TEST(Beverloo, Recovers3DConstantsFromNoisyRates) {
  const BeverlooLaw law = law_3d();
  const auto data = synthetic(law, 0.6, 1.5, 5, 20, 0.01, 0.01, 77);
  const BeverlooFit fit = fit_beverloo(data, law.bulk_density, 0.0, law.diameter, law.gravity, true);
  EXPECT_EQ(fit.dof, 14);
  expect_within_3_sigma(fit, 0.6, 1.5, 2.5);
}

// The stated errors are honest: over many noise realisations the pulls (fit − true)/err have unit spread.
TEST(Beverloo, ErrorsMatchTheScatterOverManyRealisations) {
  const BeverlooLaw law = law_2d();
  constexpr int kRuns = 400;
  double pull_c = 0, pull_k = 0, pull_b = 0;
  for (int run = 0; run < kRuns; ++run) {
    const BeverlooFit fit = fit_beverloo(synthetic(law, 0.58, 1.4, 4, 16, 0.01, 0.01, 1000 + run), law);
    pull_c += std::pow((fit.C - 0.58) / fit.C_err, 2);
    pull_k += std::pow((fit.k - 1.4) / fit.k_err, 2);
    pull_b += std::pow((fit.b_free - 1.5) / fit.b_free_err, 2);
  }
  for (double sum : {pull_c, pull_k, pull_b}) {
    const double rms = std::sqrt(sum / kRuns);
    EXPECT_GT(rms, 0.8);
    EXPECT_LT(rms, 1.2);
  }
}

TEST(Beverloo, NoiselessRatesGiveExactConstants) {
  for (const BeverlooLaw& law : {law_2d(), law_3d()}) {
    const double C = law.three_d ? 0.6 : 0.58, k = law.three_d ? 1.5 : 1.4;
    const BeverlooFit fit = fit_beverloo(synthetic(law, C, k, 3, 12, 0.0, 0.01, 1), law);
    EXPECT_TRUE(fit.converged) << fit.note;
    EXPECT_NEAR(fit.C, C, 1e-8);
    EXPECT_NEAR(fit.k, k, 1e-8);
    EXPECT_LT(fit.chi2, 1e-12);
    EXPECT_NEAR(fit.b_free, law.exponent(), 1e-8);
    EXPECT_NEAR(fit.C_free, C, 1e-8);
    EXPECT_NEAR(fit.k_free, k, 1e-8);
  }
}

// The minimum: three outlets fix C and k (one dof left) and the three free-fit parameters exactly.
TEST(Beverloo, ThreeOutletsDetermineTheFreeFitExactly) {
  const BeverlooLaw law = law_2d();
  const BeverlooFit fit = fit_beverloo(synthetic(law, 0.58, 1.4, 4, 6, 0.0, 0.01, 1), law);
  EXPECT_EQ(fit.dof, 1);
  EXPECT_NEAR(fit.C, 0.58, 1e-8);
  EXPECT_NEAR(fit.b_free, 1.5, 1e-8);
  EXPECT_NE(fit.note.find("exactly determined"), std::string::npos) << fit.note;
}

// The 2D law is linear in T: twice the thickness at the same rates halves C and leaves k alone.
TEST(Beverloo, ThicknessEntersThe2DLaw) {
  BeverlooLaw law = law_2d();
  const auto data = synthetic(law, 0.58, 1.4, 4, 16, 0.0, 0.01, 1);
  law.thickness *= 2;
  const BeverlooFit fit = fit_beverloo(data, law);
  EXPECT_NEAR(fit.C, 0.29, 1e-8);
  EXPECT_NEAR(fit.k, 1.4, 1e-8);
}

// Stated σ ten and twenty times too small: χ²/dof ≫ 1, so the errors are rescaled, which makes them
// independent of the stated σ, and the note says so.
TEST(Beverloo, ErrorsAreScaledByReducedChi2AboveOne) {
  const BeverlooLaw law = law_2d();
  const BeverlooFit a = fit_beverloo(synthetic(law, 0.58, 1.4, 4, 16, 0.01, 0.001, 5), law);
  const BeverlooFit b = fit_beverloo(synthetic(law, 0.58, 1.4, 4, 16, 0.01, 0.0005, 5), law);
  EXPECT_GT(a.chi2 / a.dof, 10);
  EXPECT_NE(a.note.find("scaled"), std::string::npos) << a.note;
  EXPECT_NEAR(a.C, b.C, 1e-10);
  EXPECT_NEAR(a.C_err / b.C_err, 1.0, 1e-6);
  EXPECT_NEAR(a.k_err / b.k_err, 1.0, 1e-6);
  EXPECT_NEAR(a.b_free_err / b.b_free_err, 1.0, 1e-6);

  // Stated σ ten times too large: χ²/dof < 1, errors left as stated (not shrunk).
  const BeverlooFit c = fit_beverloo(synthetic(law, 0.58, 1.4, 4, 16, 0.01, 0.1, 5), law);
  EXPECT_LT(c.chi2 / c.dof, 1);
  EXPECT_NE(c.note.find("from the stated uncertainties"), std::string::npos) << c.note;
  EXPECT_NEAR(c.C_err / a.C_err, 0.1 / 0.001 / std::sqrt(a.chi2 / a.dof), 1e-6);
}

template <class Error>
void expect_error(const std::vector<OutletRate>& data, const BeverlooLaw& law, const std::string& needle) {
  try {
    fit_beverloo(data, law);
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Beverloo, RefusesBadInput) {
  const BeverlooLaw law = law_2d();
  const auto good = synthetic(law, 0.58, 1.4, 4, 10, 0.0, 0.01, 1);

  expect_error<std::invalid_argument>({good[0], good[1]}, law, "at least 3 outlets");
  expect_error<std::invalid_argument>({}, law, "at least 3 outlets");
  for (double bad : {0.0, -1e-3, std::nan("")}) {
    auto data = good;
    data[2].rate = bad;
    expect_error<std::invalid_argument>(data, law, "outlet 2: rate");
  }
  auto data = good;
  data[1].uncertainty = 0;
  expect_error<std::invalid_argument>(data, law, "outlet 1: uncertainty");
  data = good;
  data[0].outlet_width = -1;
  expect_error<std::invalid_argument>(data, law, "outlet 0: outlet width");
  expect_error<std::invalid_argument>({good[3], good[3], good[3]}, law, "distinct outlet widths");

  BeverlooLaw flat = law;
  flat.thickness = 0;
  expect_error<std::invalid_argument>(good, flat, "thickness");
  flat.three_d = true;  // the 3D law has no thickness
  EXPECT_NO_THROW(fit_beverloo(good, flat));
  BeverlooLaw weightless = law;
  weightless.gravity = 0;
  expect_error<std::invalid_argument>(good, weightless, "gravity");

  // Rates that fall with the width.
  data = good;
  for (std::size_t i = 0; i < data.size(); ++i) data[i].rate = good[data.size() - 1 - i].rate;
  expect_error<std::invalid_argument>(data, law, "do not grow");
}

// Rates from a law with k = 5 at D0/d = 6…12, plus a 3 d outlet with a small, loosely known rate: the
// best fit wants k d > 3 d, past the smallest outlet, which the law cannot describe.
TEST(Beverloo, RefusesWhenTheFitReachesDEqualsKd) {
  const BeverlooLaw law = law_2d();
  auto data = synthetic(law, 0.58, 5.0, 6, 12, 0.0, 0.01, 1);
  data.push_back({3 * law.diameter, 0.01 * data[0].rate, 0.5 * data[0].rate});
  try {
    fit_beverloo(data, law);
    ADD_FAILURE() << "no exception";
  } catch (const std::domain_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("D0 > k d"), std::string::npos) << what;
    EXPECT_NE(what.find("D0 = 0.003 m"), std::string::npos) << what;
  }
}

std::vector<std::string> split_text(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

TEST(Beverloo, CsvHasOneRowPerOutletWithResiduals) {
  const BeverlooLaw law = law_2d();
  const auto data = synthetic(law, 0.58, 1.4, 4, 16, 0.01, 0.01, 9);
  const BeverlooFit fit = fit_beverloo(data, law);
  const auto lines = split_text(beverloo_csv(data, fit, law), '\n');
  ASSERT_EQ(lines.size(), data.size() + 1);
  EXPECT_EQ(lines[0], "outlet_width_m,outlet_over_diameter,rate_kg_per_s,uncertainty_kg_per_s,fitted_rate_kg_per_s,"
                      "residual_kg_per_s,normalised_residual");
  double chi2 = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto cells = split_text(lines[i + 1], ',');
    ASSERT_EQ(cells.size(), 7u) << lines[i + 1];
    EXPECT_EQ(std::stod(cells[0]), data[i].outlet_width);  // 17 digits: round-trips exactly
    EXPECT_NEAR(std::stod(cells[1]), 4.0 + i, 1e-12);
    EXPECT_EQ(std::stod(cells[2]), data[i].rate);
    EXPECT_EQ(std::stod(cells[3]), data[i].uncertainty);
    const double fitted = law.rate(fit.C, fit.k, data[i].outlet_width);
    EXPECT_EQ(std::stod(cells[4]), fitted);
    EXPECT_EQ(std::stod(cells[5]), data[i].rate - fitted);
    EXPECT_NEAR(std::stod(cells[6]), (data[i].rate - fitted) / data[i].uncertainty, 1e-12);
    chi2 += std::pow(std::stod(cells[6]), 2);
  }
  // The normalised residuals are the fit's χ² terms.
  EXPECT_NEAR(chi2, fit.chi2, 1e-9 * fit.chi2);
}

TEST(Beverloo, JsonHoldsLawInputsAndFit) {
  const BeverlooLaw law = law_3d();
  const auto data = synthetic(law, 0.6, 1.5, 5, 20, 0.01, 0.01, 3);
  const BeverlooFit fit = fit_beverloo(data, law);
  const auto j = nlohmann::json::parse(beverloo_json(data, fit, law));
  EXPECT_EQ(j.at("law").at("form"), "3d");
  EXPECT_EQ(j.at("law").at("equation"), "W = C rho_b sqrt(g) (D0 - k d)^(5/2)");
  EXPECT_EQ(j.at("law").at("exponent"), 2.5);
  EXPECT_EQ(j.at("inputs").at("bulk_density_kg_per_m3"), law.bulk_density);
  EXPECT_TRUE(j.at("inputs").at("thickness_m").is_null());
  EXPECT_EQ(j.at("inputs").at("grain_diameter_m"), law.diameter);
  EXPECT_EQ(j.at("inputs").at("gravity_m_per_s2"), law.gravity);
  ASSERT_EQ(j.at("inputs").at("outlets").size(), data.size());
  EXPECT_EQ(j.at("inputs").at("outlets")[3].at("rate_kg_per_s"), data[3].rate);
  EXPECT_EQ(j.at("inputs").at("outlets")[3].at("outlet_width_m"), data[3].outlet_width);
  EXPECT_EQ(j.at("inputs").at("outlets")[3].at("uncertainty_kg_per_s"), data[3].uncertainty);
  const auto& f = j.at("fit");
  EXPECT_EQ(f.at("C"), fit.C);
  EXPECT_EQ(f.at("C_err"), fit.C_err);
  EXPECT_EQ(f.at("k"), fit.k);
  EXPECT_EQ(f.at("k_err"), fit.k_err);
  EXPECT_EQ(f.at("cov_Ck"), fit.cov_Ck);
  EXPECT_EQ(f.at("chi2"), fit.chi2);
  EXPECT_EQ(f.at("dof"), fit.dof);
  EXPECT_EQ(f.at("converged"), true);
  EXPECT_EQ(f.at("note"), fit.note);
  const auto& b = j.at("free_exponent_fit");
  EXPECT_EQ(b.at("b"), fit.b_free);
  EXPECT_EQ(b.at("b_err"), fit.b_free_err);
  EXPECT_EQ(b.at("C"), fit.C_free);
  EXPECT_EQ(b.at("k"), fit.k_free);

  // 2D: the thickness is an input.
  const BeverlooLaw law2 = law_2d();
  const auto data2 = synthetic(law2, 0.58, 1.4, 4, 16, 0.0, 0.01, 1);
  const auto j2 = nlohmann::json::parse(beverloo_json(data2, fit_beverloo(data2, law2), law2));
  EXPECT_EQ(j2.at("law").at("form"), "2d");
  EXPECT_EQ(j2.at("inputs").at("thickness_m"), law2.thickness);
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

// The slot form W = C ρ_b √g (T − k d)(D0 − k d)^{3/2}: the empty annulus comes off the slot's length
// T = 5 d too.
TEST(BeverlooSlot, RecoversItsConstantsFromNoisyRates) {
  BeverlooLaw law = law_2d();
  law.slot = true;
  EXPECT_EQ(law.form(), "slot");
  EXPECT_EQ(law.equation(), "W = C rho_b sqrt(g) (T - k d) (D0 - k d)^(3/2)");
  // The rate is the 2D form's with T replaced by T − k d.
  BeverlooLaw flat = law_2d();
  EXPECT_NEAR(law.rate(0.6, 1.4, 8e-3), flat.rate(0.6, 1.4, 8e-3) * (5e-3 - 1.4e-3) / 5e-3, 1e-15);
  EXPECT_TRUE(std::isnan(law.rate(0.6, 5.0, 8e-3))) << "T ≤ k d: no flow";
  const auto data = synthetic(law, 0.6, 1.4, 4, 16, 0.01, 0.01, 4242);
  const BeverlooFit fit = fit_beverloo(data, law);
  expect_within_3_sigma(fit, 0.6, 1.4, 1.5);
  const auto j = nlohmann::json::parse(beverloo_json(data, fit, law));
  EXPECT_EQ(j["law"]["form"], "slot");
  // Noiseless rates: exact constants, and the free fit's C and exponent are the law's.
  const BeverlooFit exact = fit_beverloo(synthetic(law, 0.6, 1.4, 3, 12, 0.0, 0.01, 1), law);
  EXPECT_NEAR(exact.C, 0.6, 1e-8);
  EXPECT_NEAR(exact.k, 1.4, 1e-8);
  EXPECT_NEAR(exact.b_free, 1.5, 1e-8);
  EXPECT_NEAR(exact.C_free, 0.6, 1e-8);
}

TEST(BeverlooSlot, IsRefusedForASilo) {
  BeverlooLaw law = law_3d();
  law.slot = true;
  ASSERT_EQ(law.validate().size(), 1u);
  EXPECT_NE(law.validate()[0].find("slot form is for quasi-2D"), std::string::npos);
}

}  // namespace
}  // namespace sg
