// `sandglass validate`, run as a user runs it: exit code, a passing row for every case of the Chung & Ooi
// benchmarks in validation.csv, and the test-5 curve in chung_ooi_test5_curve.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "support/cli.h"
#include "support/gpu_skip.h"

namespace sg {
namespace {

// A CSV file (no quoted fields) as rows of named columns.
using CsvRow = std::map<std::string, std::string>;
std::vector<CsvRow> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<CsvRow> rows;
  std::vector<std::string> header;
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream s(l);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.push_back("");
    return f;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    CsvRow r;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) r[header[k]] = f[k];
    rows.push_back(r);
  }
  return rows;
}

// One required case: the row of validation.csv that must be there and pass.
struct Required {
  std::string test, material, normal_force, quantity;
  double value;  // NaN: the case varies nothing
};

std::vector<Required> required_cases() {
  const double none = std::nan("");
  std::vector<Required> req;
  for (const char* m : {"glass", "limestone"})
    for (const char* q : {"delta_max_um", "f_max_kN", "t_c_us", "rebound_ratio"})
      req.push_back({"1", m, "non_attractive", q, none});
  for (const char* m : {"al_alloy", "mg_alloy"})
    for (const char* q : {"delta_max_um", "f_max_kN", "t_c_us"}) req.push_back({"2", m, "non_attractive", q, none});
  for (const char* m : {"al_oxide", "cast_iron"})
    for (const char* law : {"non_attractive", "attractive"})
      for (int k = 1; k <= 10; ++k) req.push_back({"3", m, law, "rebound_ratio", k / 10.0});
  for (const char* m : {"steel", "polyethylene"})
    for (double psi : {7.0, 8.0, 10.0, 15.0, 20.0})
      for (const char* q : {"psi_out", "Omega_out"}) req.push_back({"5", m, "non_attractive", q, psi});
  for (const char* m : {"al_alloy", "nylon"})
    for (double w : {10.0, 20.0, 40.0})
      for (const char* q : {"vt_out_m_s", "spin_out_rad_s", "vn_out_m_s"})
        req.push_back({"6", m, "non_attractive", q, w});
  for (const char* m : {"al_alloy", "copper"}) {
    for (const char* q : {"spin0_out_rad_s", "spin1_out_rad_s", "vt0_out_m_s", "vt1_out_m_s", "rebound_ratio"})
      req.push_back({"7a", m, "non_attractive", q, 10.0});
    for (double w : {10.0, 20.0})
      for (const char* q : {"vt0_out_m_s", "vt1_out_m_s", "spin0_out_rad_s", "spin1_out_rad_s", "rebound_ratio"})
        req.push_back({"7b", m, "non_attractive", q, w});
  }
  return req;
}

bool matches(const CsvRow& r, const Required& q) {
  if (r.at("test") != q.test || r.at("material") != q.material || r.at("normal_force") != q.normal_force ||
      r.at("quantity") != q.quantity)
    return false;
  if (std::isnan(q.value)) return r.at("value").empty();
  return !r.at("value").empty() && std::abs(std::stod(r.at("value")) - q.value) < 1e-9;
}

class Validate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(test::fresh_temp_dir("validate_cpu"));
    result_ = new test::CliResult(test::run_sandglass("validate --backend cpu --threads 2 --out " + *out_));
  }
  static void TearDownTestSuite() {
    delete out_;
    delete result_;
  }
  static std::string* out_;
  static test::CliResult* result_;
};
std::string* Validate::out_ = nullptr;
test::CliResult* Validate::result_ = nullptr;

TEST_F(Validate, ExitsZeroAndSaysEveryCasePasses) {
  EXPECT_EQ(result_->code, 0) << result_->output;
  EXPECT_NE(result_->output.find(" 0 fail;"), std::string::npos) << result_->output;
  EXPECT_NE(result_->output.find("on the cpu backend"), std::string::npos) << result_->output;
  // Atomic writes leave no temporary files behind.
  EXPECT_NE(std::system(("ls '" + *out_ + "' | grep -q '\\.tmp\\.'").c_str()), 0);
}

// Every required case has exactly one row in DIR/validation.csv, and it passes.
void expect_every_required_case_passes(const std::string& dir) {
  const auto rows = read_csv(dir + "/validation.csv");
  ASSERT_GT(rows.size(), 150u);
  for (const auto& q : required_cases()) {
    int found = 0;
    for (const auto& r : rows)
      if (matches(r, q)) {
        ++found;
        EXPECT_EQ(r.at("result"), "pass")
            << "test " << q.test << " " << q.material << " " << q.normal_force << " " << q.quantity << " at " << q.value
            << ": measured " << r.at("measured") << ", expected " << r.at("expected");
      }
    EXPECT_EQ(found, 1) << "test " << q.test << " " << q.material << " " << q.normal_force << " " << q.quantity
                        << " at " << q.value;
  }
}

TEST_F(Validate, EveryRequiredCaseHasAPassingRow) {
  expect_every_required_case_passes(*out_);
  const auto rows = read_csv(*out_ + "/validation.csv");
  // Only rows without a closed form (test 5 below gross sliding) or of the attractive law in tests 6
  // and 7b are informative; nothing fails.
  for (const auto& r : rows) {
    EXPECT_NE(r.at("result"), "fail") << r.at("test") << " " << r.at("material") << " " << r.at("quantity");
    if (r.at("result") != "info") continue;
    const bool no_closed_form = r.at("test") == "5" && std::stod(r.at("value")) < 7.0 && r.at("expected") == "n/a";
    const bool attractive = (r.at("test") == "6" || r.at("test") == "7b") && r.at("normal_force") == "attractive";
    EXPECT_TRUE(no_closed_form || attractive) << r.at("test") << " " << r.at("material") << " " << r.at("quantity");
  }
}

// The attractive law's pull near separation loads the friction cap: the spinning grains leave faster
// than μ(1 + e)v_n, by more than the benchmark's tolerance.
TEST_F(Validate, AttractiveLawShowsItsExtraFrictionImpulse) {
  int seen = 0;
  for (const auto& r : read_csv(*out_ + "/validation.csv"))
    if (r.at("normal_force") == "attractive" && (r.at("test") == "6" || r.at("test") == "7b")) {
      ++seen;
      EXPECT_GT(std::stod(r.at("error")), 0.02) << r.at("test") << " " << r.at("material");
      EXPECT_LT(std::stod(r.at("error")), 0.15) << r.at("test") << " " << r.at("material");
    }
  EXPECT_EQ(seen, 2 * 3 + 2 * 2);
}

TEST_F(Validate, Test5CurveCoversSlidingAndSticking) {
  const auto rows = read_csv(*out_ + "/chung_ooi_test5_curve.csv");
  for (const char* m : {"steel", "polyethylene"}) {
    std::vector<CsvRow> curve;
    for (const auto& r : rows)
      if (r.at("material") == m) curve.push_back(r);
    ASSERT_GE(curve.size(), 25u) << m;
    EXPECT_LE(std::stod(curve.front().at("psi")), 0.25) << m;
    EXPECT_GE(std::stod(curve.back().at("psi")), 20.0) << m;
    double previous_omega = -1;
    bool reversed = false;
    for (const auto& r : curve) {
      const double psi = std::stod(r.at("psi")), psi_out = std::stod(r.at("psi_out"));
      const double omega = std::stod(r.at("Omega_out")), contact = std::stod(r.at("contact_psi_out"));
      // Gross sliding, e = 1: ψ′ = ψ − 2.
      if (psi >= 8) EXPECT_NEAR(psi_out / (psi - 2), 1.0, 0.02) << m << " psi = " << psi;
      // The published shape: Ω′ rises with ψ to the plateau 5/2 (1 + e) = 5 and stays there …
      EXPECT_GE(omega, previous_omega - 1e-6) << m << " psi = " << psi;
      EXPECT_LE(omega, 5.0 * 1.02) << m << " psi = " << psi;
      previous_omega = omega;
      // … and below gross sliding the contact point leaves backwards (tangential elastic recoil).
      if (psi < 7 && contact < 0) reversed = true;
    }
    EXPECT_NEAR(previous_omega, 5.0, 0.1) << m;
    EXPECT_TRUE(reversed) << m;
  }
}

TEST(ValidateCli, BadFlagsAreRejected) {
  EXPECT_NE(test::run_sandglass("validate --backend gpu").code, 0);
  EXPECT_NE(test::run_sandglass("validate --no-such-flag").code, 0);
  // Without a GPU the CUDA backend says why instead of validating the CPU (with one:
  // CudaValidate.EveryRequiredCasePassesInFloatAndDouble).
  if (!cuda_available(nullptr)) {
    const test::CliResult r = test::run_sandglass("validate --backend cuda --out " +
                                                  test::fresh_temp_dir("validate_cuda"));
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("--backend cuda: not available"), std::string::npos) << r.output;
  }
}

// The impact benchmarks on the GPU, as a user runs them, in both precisions: every case passes with
// the tolerances of docs/validation.md (the same as the CPU's; float's are justified there).
TEST(CudaValidate, EveryRequiredCasePassesInFloatAndDouble) {
  SKIP_WITHOUT_GPU();
  for (const char* precision : {"double", "float"}) {
    const std::string out = test::fresh_temp_dir(std::string("validate_cuda_") + precision);
    const test::CliResult r = test::run_sandglass(std::string("validate --backend cuda --precision ") + precision +
                                                  " --out " + out);
    EXPECT_EQ(r.code, 0) << precision << ":\n" << r.output;
    EXPECT_NE(r.output.find(" 0 fail;"), std::string::npos) << precision << ":\n" << r.output;
    expect_every_required_case_passes(out);
  }
}

}  // namespace
}  // namespace sg
