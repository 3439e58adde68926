// Cell-linked list (Hockney & Eastwood 1988; Monaghan 1985 for SPH): a uniform grid of cubes of
// edge >= the search radius, filled by counting sort so that the particles of a cell are
// contiguous in `order`. Shared by SPH, DEM and the couplings; periodic axes wrap.
// Invariant after build(): order[cell_start[c] .. cell_start[c+1]) are the particles of cell c.
#pragma once
#include <array>
#include <vector>
#include "engine/core/domain.h"
#include "engine/core/types.h"

namespace df {

class CellGrid {
 public:
  // cell_size >= search radius; the grid covers the domain (plus `margin` on open axes).
  void configure(const Domain& domain, double cell_size, double margin = 0.0);
  void build(const Vec3* positions, Index count);

  Index cell_of(const Vec3& p) const;
  std::array<int, 3> cell_coords(const Vec3& p) const;
  Index linear(int ix, int iy, int iz) const { return (iz * dims_[1] + iy) * dims_[0] + ix; }

  // f(cell_index) for the 27 neighbour cells of (ix,iy,iz), periodic axes wrapped, each once.
  template <class F>
  void for_each_adjacent_cell(int ix, int iy, int iz, F&& f) const;

  const std::vector<Index>& cell_start() const { return cell_start_; }
  const std::vector<Index>& order() const { return order_; }
  // Cell of each particle (by particle index) at the last build.
  const std::vector<Index>& cell_of_particle() const { return cell_of_particle_; }
  const std::array<int, 3>& dims() const { return dims_; }
  const Domain& domain() const { return domain_; }
  double cell_size() const { return cell_size_; }

 private:
  Domain domain_;
  Vec3 origin_ = Vec3::Zero();
  double cell_size_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<Index> cell_start_, order_, cell_of_particle_, fill_;
};

template <class F>
void CellGrid::for_each_adjacent_cell(int ix, int iy, int iz, F&& f) const {
  int xs[3], ys[3], zs[3];
  int nx = 0, ny = 0, nz = 0;
  auto collect = [&](int c, int axis, int* out, int& n) {
    for (int d = -1; d <= 1; ++d) {
      int v = c + d;
      if (domain_.periodic[axis]) {
        v = (v + dims_[axis]) % dims_[axis];
      } else if (v < 0 || v >= dims_[axis]) {
        continue;
      }
      bool seen = false;  // small periodic grids (dims < 3) would visit a cell twice
      for (int k = 0; k < n; ++k) seen |= (out[k] == v);
      if (!seen) out[n++] = v;
    }
  };
  collect(ix, 0, xs, nx);
  collect(iy, 1, ys, ny);
  collect(iz, 2, zs, nz);
  for (int c = 0; c < nz; ++c)
    for (int b = 0; b < ny; ++b)
      for (int a = 0; a < nx; ++a) f(linear(xs[a], ys[b], zs[c]));
}

}  // namespace df
