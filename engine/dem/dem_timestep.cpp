// Rayleigh and Hertz time-step limits; see dem_timestep.h.
#include "engine/dem/dem_timestep.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace df {

double rayleigh_time_step(double radius, double density, double youngs_modulus, double poisson) {
  const double shear = youngs_modulus / (2.0 * (1.0 + poisson));
  return M_PI * radius * std::sqrt(density / shear) / (0.1631 * poisson + 0.8766);
}

double hertz_max_overlap(double r_eff, double m_eff, double e_eff, double speed) {
  return std::pow(15.0 * m_eff * speed * speed / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
}

double hertz_collision_time(double r_eff, double m_eff, double e_eff, double speed) {
  // 2 * int_0^1 dx / sqrt(1 - x^{5/2}) = 0.8 B(2/5, 1/2) = 2.9432
  const double factor = 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return factor * hertz_max_overlap(r_eff, m_eff, e_eff, speed) / speed;
}

std::vector<double> smallest_radius_by_material(const DemParticles& p, int nmat) {
  std::vector<double> rmin(nmat, std::numeric_limits<double>::max());
  for (Index i = 0; i < p.size(); ++i)
    rmin[p.material[i]] = std::min(rmin[p.material[i]], p.radius[i]);
  return rmin;
}

double dem_critical_time_step(const std::vector<double>& rmin,
                              const std::vector<MaterialSpec>& materials,
                              const std::vector<PairParameters>& pair, int nmat,
                              const std::vector<PairParameters>& wall_pair, int nwall,
                              double speed) {
  double dt = std::numeric_limits<double>::max();
  for (int m = 0; m < nmat; ++m) {
    if (rmin[m] == std::numeric_limits<double>::max()) continue;
    const MaterialSpec& mat = materials[m];
    const double r = rmin[m];
    const double mass = mat.density * 4.0 / 3.0 * M_PI * r * r * r;
    dt = std::min(dt, rayleigh_time_step(r, mat.density, mat.youngs_modulus, mat.poisson));
    const double th_pair = hertz_collision_time(0.5 * r, 0.5 * mass, pair[m * nmat + m].e_eff, speed);
    dt = std::min(dt, 0.5 * th_pair);
    for (int w = 0; w < nwall; ++w)
      dt = std::min(dt, 0.5 * hertz_collision_time(r, mass, wall_pair[m * nwall + w].e_eff, speed));
  }
  return dt;
}

}  // namespace df
