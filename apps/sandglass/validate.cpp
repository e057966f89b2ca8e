// `sandglass validate`: Chung & Ooi (2011) impact benchmarks 1, 2, 3, 5, 6 and 7. The benchmarks and the
// reference data they read are validate_cases.h; this file runs them and reports.
//
// Index
//  [SECTION] Output       the printed table and the two CSV files
//  [SECTION] The command
#include "apps/sandglass/validate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "apps/sandglass/validate_cases.h"
#include "core/backend/backend.h"
#include "core/io/atomic_file.h"

namespace sg::app {

using namespace validation;

namespace {

// ---------------------------------------------------------------------------------------------------
// [SECTION] Output
// ---------------------------------------------------------------------------------------------------

std::string format(const char* fmt, double v) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string error_text(const Row& r) {
  if (std::isnan(r.expected)) return "n/a";
  if (std::isnan(r.measured)) return "no rebound";
  return r.kind == Tolerance::Relative ? format("%+.3f %%", 100 * r.error()) : format("%+.2e", r.error());
}
std::string tolerance_text(const Row& r) {
  if (!r.checked) return "-";
  return r.kind == Tolerance::Relative ? format("%.3g %%", 100 * r.tolerance) : format("%.2g abs", r.tolerance);
}
std::string parameter_text(const Case& c) {
  return c.parameter.empty() ? "-" : c.parameter + " = " + format("%g", c.value);
}

void print_table(const std::vector<Row>& rows) {
  const char* fmt = "%-4s %-13s %-15s %-14s %-16s %13s %13s %12s %10s  %s\n";
  std::printf(fmt, "test", "material", "normal_force", "parameter", "quantity", "measured", "expected", "error",
              "tolerance", "result");
  for (const auto& r : rows)
    std::printf(fmt, r.c.test.c_str(), r.c.material.c_str(), r.c.normal_force.c_str(), parameter_text(r.c).c_str(),
                r.quantity.c_str(), format("%.6g", r.measured).c_str(), format("%.6g", r.expected).c_str(),
                error_text(r).c_str(), tolerance_text(r).c_str(), r.result());
}

// validation.csv: one row per Row. Numbers with 10 significant digits, "n/a" where there is none (pandas
// reads it as NaN). error_kind says how `error` and `tolerance` are meant: "relative",
// (measured − expected)/|expected|, or "absolute", measured − expected in the quantity's unit.
std::string csv_number(double v) { return format("%.10g", v); }

std::string validation_csv(const std::vector<Row>& rows) {
  std::ostringstream s;
  s << "test,material,normal_force,parameter,value,quantity,measured,expected,error,tolerance,error_kind,result\n";
  for (const auto& r : rows) {
    s << r.c.test << ',' << r.c.material << ',' << r.c.normal_force << ',' << r.c.parameter << ','
      << (r.c.parameter.empty() ? "" : csv_number(r.c.value)) << ',' << r.quantity << ',' << csv_number(r.measured)
      << ',' << csv_number(r.expected) << ',' << csv_number(std::isnan(r.expected) ? kNaN : r.error()) << ','
      << (r.checked ? csv_number(r.tolerance) : "") << ','
      << (std::isnan(r.expected)          ? ""
          : r.kind == Tolerance::Relative ? "relative"
                                          : "absolute")
      << ',' << r.result() << '\n';
  }
  return s.str();
}

std::string curve_csv(const std::vector<CurvePoint>& curve) {
  std::ostringstream s;
  s << "material,psi,psi_out,Omega_out,contact_psi_out\n";
  for (const auto& p : curve)
    s << p.material << ',' << csv_number(p.psi) << ',' << csv_number(p.psi_out) << ',' << csv_number(p.omega_out) << ','
      << csv_number(p.contact_psi_out) << '\n';
  return s.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// [SECTION] The command
// ---------------------------------------------------------------------------------------------------

void add_validate_options(CLI::App& cmd, ValidateArgs& a) {
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--out", a.out, "Output folder (default sandglass-output/validation)");
  cmd.add_option("--precision", a.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  cmd.add_option("--threads", a.threads, "CPU threads (default 1: each impact scene holds one or two grains)")
      ->check(CLI::Range(1, 4096));
}

int validate_command(const ValidateArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::string out = args.out.empty() ? "sandglass-output/validation" : args.out;
  const Reference ref;
  {
    BackendOptions opt;
    opt.threads = args.threads;
    opt.precision = args.precision;
    const auto probe = make_backend(args.backend, validation_scene("chung_ooi_1_glass.toml"), opt);
    std::printf("validation   Chung & Ooi (2011) impact tests 1, 2, 3, 5, 6, 7 on the %s backend\n",
                probe->name().c_str());
  }
  std::printf("reference    embedded %s and assets/scenes/validation/*.toml\n\n", kReferenceFile);
  std::fflush(stdout);

  Rows rows;
  std::vector<CurvePoint> curve;
  BackendOptions opt;
  opt.threads = args.threads;
  opt.precision = args.precision;
  const Context cx{ref, args.backend, opt, rows};
  run_all_benchmarks(cx, curve);

  print_table(rows.rows);
  ensure_directory(out);
  write_file_atomically(out + "/validation.csv", validation_csv(rows.rows));
  write_file_atomically(out + "/chung_ooi_test5_curve.csv", curve_csv(curve));

  std::size_t pass = 0, fail = 0, info = 0;
  for (const auto& r : rows.rows) (!r.checked ? info : r.passed() ? pass : fail) += 1;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\nsummary      %zu checked cases: %zu pass, %zu fail; %zu informative rows (no closed form, or the "
              "attractive law); %.2f s wall\n",
              pass + fail, pass, fail, info, wall);
  std::printf("wrote        %s/{validation.csv, chung_ooi_test5_curve.csv}\n", out.c_str());
  if (fail > 0) {
    std::printf("FAILED       %zu case%s out of tolerance (rows marked fail above)\n", fail, fail == 1 ? "" : "s");
    return kValidationFailed;
  }
  return 0;
}

}  // namespace sg::app
