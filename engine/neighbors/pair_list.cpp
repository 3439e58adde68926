// Two-pass CSR build (count, then fill) so that threads write disjoint ranges; see pair_list.h.
#include "engine/neighbors/pair_list.h"
#include <algorithm>
#include "engine/core/parallel.h"

namespace df {

namespace {
// Calls f(j) for every candidate j of target i within r2cut, primary ones first.
template <class F>
void visit_candidates(const CellGrid& grid, const Vec3* pos, Index i, double r2cut,
                      const PairListOptions& opt, bool primary_pass, F&& f) {
  const auto& start = grid.cell_start();
  const auto& order = grid.order();
  const Domain& dom = grid.domain();
  const bool target_primary = i < opt.primary_count;
  if (!primary_pass && !target_primary && !opt.secondary_targets_see_secondary) return;
  const auto c = grid.cell_coords(pos[i]);
  grid.for_each_adjacent_cell(c[0], c[1], c[2], [&](Index cell) {
    for (Index k = start[cell]; k < start[cell + 1]; ++k) {
      const Index j = order[k];
      if ((j < opt.primary_count) != primary_pass) continue;
      if (j == i && !opt.include_self) continue;
      if (dom.delta(pos[i], pos[j]).squaredNorm() <= r2cut) f(j);
    }
  });
}
}  // namespace

void PairList::build(const CellGrid& grid, const Vec3* positions, Index count,
                     const PairListOptions& opt) {
  opt_ = opt;
  domain_ = grid.domain();
  const Index nt = opt.target_end - opt.target_begin;
  const double rc = opt.radius + opt.skin;
  const double r2 = rc * rc;
  offset_.resize(nt + 1);
  split_.resize(nt);
  count_.resize(nt);
  const bool secondaries = opt.primary_count < count;  // else the second pass finds nothing
  for_each_particle_dynamic(0, nt, [&](Index t) {
    const Index i = opt.target_begin + t;
    Index n = 0;
    visit_candidates(grid, positions, i, r2, opt, true, [&](Index) { ++n; });
    if (secondaries) visit_candidates(grid, positions, i, r2, opt, false, [&](Index) { ++n; });
    count_[t] = n;
  });
  offset_[0] = 0;
  for (Index t = 0; t < nt; ++t) offset_[t + 1] = offset_[t] + count_[t];
  neighbor_.resize(offset_[nt]);
  for_each_particle_dynamic(0, nt, [&](Index t) {
    const Index i = opt.target_begin + t;
    Index k = offset_[t];
    visit_candidates(grid, positions, i, r2, opt, true, [&](Index j) { neighbor_[k++] = j; });
    split_[t] = k;
    if (secondaries)
      visit_candidates(grid, positions, i, r2, opt, false, [&](Index j) { neighbor_[k++] = j; });
  });
  built_at_.assign(positions, positions + count);
  ++builds_;
}

bool PairList::needs_rebuild(const Vec3* positions, Index count) const {
  if (Index(built_at_.size()) != count) return true;
  const double limit = 0.25 * opt_.skin * opt_.skin;  // (skin/2)^2
  const double worst = max_over_particles(0, count, [&](Index i) {
    return domain_.delta(positions[i], built_at_[i]).squaredNorm();
  });
  return worst > limit;
}

}  // namespace df
