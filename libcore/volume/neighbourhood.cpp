#include "libcore/volume/neighbourhood.h"

#include <string>

#include "libcore/errors.h"

namespace core {

Connectivity3D connectivity_3d(int n) {
  if (n == 6) return Connectivity3D::faces;
  if (n == 18) return Connectivity3D::edges;
  if (n == 26) return Connectivity3D::corners;
  throw UsageError("connectivity must be 6, 18 or 26, got " + std::to_string(n));
}

}  // namespace core
