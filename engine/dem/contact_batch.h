// Touching sphere-sphere contacts of one thread gathered into arrays (structure of arrays), so
// that the one contact law of contact_models.h (evaluate_contact) runs over them in a single
// `omp simd` loop. DemSystem's force loop works in three passes per batch
// (dem_pair_forces.cpp): 1. scalar, find the touching pairs of a run of spheres on the half list;
// 2. vector, evaluate the law for all of them (history updated in place); 3. scalar, add the
// forces and moments to both spheres. A batch of 256 contacts (33 KB) stays in L1.
#pragma once
#include "engine/core/types.h"

namespace df {

struct ContactBatch {
  static constexpr int kCapacity = 256;
  int count = 0;
  alignas(64) Index i[kCapacity];     // owner (lower index)
  alignas(64) Index j[kCapacity];     // partner
  alignas(64) Index slot[kCapacity];  // half-list slot (history)
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity], r2[kCapacity];  // x_i - x_j
  // outputs: force on i (j gets -f), moments on i and on j, overlap / min radius
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  alignas(64) double tix[kCapacity], tiy[kCapacity], tiz[kCapacity];
  alignas(64) double tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  alignas(64) double ratio[kCapacity];
};

}  // namespace df
