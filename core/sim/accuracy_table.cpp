#include "core/sim/accuracy_table.h"

#include <cstdio>
#include <sstream>

namespace sg {

std::string rebuild_policy_name(double trigger) {
  if (trigger == 0.5) return "half_skin";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g_skin", trigger);
  return buf;
}

namespace {

std::string number(const char* fmt, double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// CSV fields hold no commas: the detail text is the only free text.
std::string csv_text(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n') c = ';';
  return s;
}

}  // namespace

void mark_pareto_front(std::vector<AccuracyRow>& rows) {
  for (AccuracyRow& r : rows) {
    r.pareto = false;
    if (r.reference || !std::isfinite(r.error)) continue;
    bool dominated = false;
    for (const AccuracyRow& q : rows) {
      if (&q == &r || q.reference || q.case_name != r.case_name || !std::isfinite(q.error)) continue;
      if (q.wall_seconds < r.wall_seconds && std::abs(q.error) < std::abs(r.error)) {
        dominated = true;
        break;
      }
    }
    r.pareto = !dominated;
  }
}

std::string accuracy_csv(const std::vector<AccuracyRow>& rows) {
  std::ostringstream s;
  s << "case,backend,precision,dt_over_rayleigh,skin_d,rebuild,role,wall_s,cpu_s,particle_steps_per_s,value,"
       "reference_value,error,uncertainty,within_noise,pareto_front,detail\n";
  for (const AccuracyRow& r : rows) {
    s << r.case_name << ',' << r.backend << ',' << r.precision << ',' << number("%.6g", r.dt_over_rayleigh) << ','
      << number("%.6g", r.skin) << ',' << r.rebuild << ',' << (r.reference ? "reference" : "sweep") << ','
      << number("%.6g", r.wall_seconds) << ',' << number("%.6g", r.cpu_seconds) << ','
      << number("%.6g", r.particle_steps_per_second) << ','
      << number("%.10g", r.value) << ',' << number("%.10g", r.reference_value) << ',' << number("%.6g", r.error)
      << ',' << number("%.6g", r.uncertainty) << ',' << (r.within_noise() ? "yes" : "no") << ','
      << (r.pareto ? "yes" : "no") << ',' << csv_text(r.detail) << '\n';
  }
  return s.str();
}

std::string accuracy_text_table(const std::vector<AccuracyRow>& rows) {
  std::string out;
  char line[512];
  const char* fmt = "%-18s %-12s %-7s %7s %6s %-10s %9s %9s %13s %11s %11s  %-6s %s\n";
  std::snprintf(line, sizeof line, fmt, "case", "backend", "prec", "dt/T_R", "skin", "rebuild", "wall s", "cpu s",
                "particle-st/s", "error", "uncertainty", "front", "note");
  out += line;
  for (const AccuracyRow& r : rows) {
    std::string note = r.reference ? "reference run" : r.within_noise() ? "within noise: |error| <= uncertainty" : "";
    if (!r.detail.empty()) note += (note.empty() ? "" : "; ") + r.detail;
    std::snprintf(line, sizeof line, fmt, r.case_name.c_str(), r.backend.c_str(), r.precision.c_str(),
                  number("%.3g", r.dt_over_rayleigh).c_str(), number("%.3g", r.skin).c_str(), r.rebuild.c_str(),
                  number("%.3f", r.wall_seconds).c_str(), number("%.3f", r.cpu_seconds).c_str(),
                  number("%.4g", r.particle_steps_per_second).c_str(),
                  number("%+.3e", r.error).c_str(), number("%.2e", r.uncertainty).c_str(), r.pareto ? "*" : "",
                  note.c_str());
    out += line;
  }
  return out;
}

}  // namespace sg
