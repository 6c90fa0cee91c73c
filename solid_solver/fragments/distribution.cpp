// The size distribution in one call, and its summary (see distribution.hpp).
#include "solid_solver/fragments/distribution.hpp"

#include <fmt/format.h>

namespace blast::solid::fragments {

Distribution distribution(std::span<const Fragment> fragments) {
  Distribution d;
  d.fragments = fragments.size();
  d.curve = passing_curve(fragments);
  d.p20 = percentile(d.curve, 0.2);
  d.p50 = percentile(d.curve, 0.5);
  d.p80 = percentile(d.curve, 0.8);
  d.rosin_rammler = fit_rosin_rammler(d.curve);
  d.swebrec = fit_swebrec(d.curve);
  return d;
}

std::string summary(const Distribution& d) {
  std::string s = fmt::format("{} fragments, {:.6g} kg; P20 {:.4g} m, P50 {:.4g} m, P80 {:.4g} m",
                              d.fragments, d.curve.total_mass, d.p20, d.p50, d.p80);
  const RosinRammler& rr = d.rosin_rammler;
  if (rr.status == FitStatus::ok)
    s += fmt::format("; Rosin-Rammler x50 {:.4g} m, n {:.4g} (rms {:.2g})", rr.x50, rr.n, rr.rms);
  else
    s += fmt::format("; Rosin-Rammler {}: {}", status_name(rr.status), rr.why);
  const Swebrec& sw = d.swebrec;
  if (sw.status == FitStatus::ok || sw.status == FitStatus::not_converged)
    s += fmt::format("; Swebrec x50 {:.4g} m, x_max {:.4g} m, b {:.4g} (rms {:.2g}{})", sw.x50,
                     sw.x_max, sw.b, sw.rms, sw.status == FitStatus::ok ? "" : ", not converged");
  else
    s += fmt::format("; Swebrec {}: {}", status_name(sw.status), sw.why);
  return s;
}

nlohmann::json to_json(const Distribution& d) {
  const RosinRammler& rr = d.rosin_rammler;
  const Swebrec& sw = d.swebrec;
  return {
      {"fragments", d.fragments},
      {"fragments_on_curve", d.curve.fragments},
      {"size_classes", d.curve.classes()},
      {"mass_kg", d.curve.total_mass},
      {"P20_m", d.p20},
      {"P50_m", d.p50},
      {"P80_m", d.p80},
      {"rosin_rammler",
       {{"status", status_name(rr.status)},
        {"why", rr.why},
        {"x50_m", rr.x50},
        {"n", rr.n},
        {"rms", rr.rms}}},
      {"swebrec",
       {{"status", status_name(sw.status)},
        {"why", sw.why},
        {"x50_m", sw.x50},
        {"x_max_m", sw.x_max},
        {"b", sw.b},
        {"rms", sw.rms},
        {"iterations", sw.iterations}}},
  };
}

}  // namespace blast::solid::fragments
