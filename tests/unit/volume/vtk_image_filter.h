#pragma once
//! \file For the segmentation tests: runs a VTK image filter (python3-vtk9) on a dense volume, as
//! the reference our steps must match. The volume goes to Python as raw values, becomes a vtkImageData
//! (x fastest, as ours), and the filter's output comes back with its extent, spacing and origin.

#include <array>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace test {

struct VtkImage {
  std::array<int, 3> size{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  std::array<int, 3> first{0, 0, 0};  //!< the output's extent starts here (VTK extents need not start at 0)
  std::vector<double> values;         //!< i fastest
};

//! \brief Runs `filter` on `in` held as `vtk_type` ("float32" or "int32"): Python code that reads the
//!   vtkImageData `image` and sets `result` to an algorithm's output (already updated).
//! \return false (with a test failure) when Python fails
inline bool run_vtk_filter(const VtkImage& in, const std::string& vtk_type, const std::string& filter, VtkImage& out) {
  TempDir dir;
  {
    std::string bytes;
    for (double v : in.values) {
      if (vtk_type == "int32") {
        const auto x = static_cast<std::int32_t>(v);
        bytes.append(reinterpret_cast<const char*>(&x), 4);
      } else {
        const auto x = static_cast<float>(v);
        bytes.append(reinterpret_cast<const char*>(&x), 4);
      }
    }
    write_file(dir.file("in.raw"), bytes);
  }
  std::ostringstream script;
  script.precision(17);
  script << "import numpy, vtk\n"
         << "from vtk.util import numpy_support\n"
         << "values = numpy.fromfile('" << dir.file("in.raw") << "', dtype=numpy." << vtk_type << ")\n"
         << "image = vtk.vtkImageData()\n"
         << "image.SetDimensions(" << in.size[0] << ", " << in.size[1] << ", " << in.size[2] << ")\n"
         << "image.SetSpacing(" << in.spacing[0] << ", " << in.spacing[1] << ", " << in.spacing[2] << ")\n"
         << "image.SetOrigin(" << in.origin[0] << ", " << in.origin[1] << ", " << in.origin[2] << ")\n"
         << "array = numpy_support.numpy_to_vtk(values, deep=True)\n"
         << "image.GetPointData().SetScalars(array)\n"
         << filter << "\n"
         << "out = result\n"
         << "e = out.GetExtent()\n"
         << "scalars = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).astype(numpy.float64)\n"
         << "scalars.tofile('" << dir.file("out.raw") << "')\n"
         << "numbers = list(e) + list(out.GetSpacing()) + list(out.GetOrigin())\n"
         << "open('" << dir.file("out.txt") << "', 'w').write(' '.join(repr(float(x)) for x in numbers))\n";
  if (!run_python(script.str())) return false;
  // The extent (6 numbers), spacing (3) and origin (3).
  std::istringstream description(read_file(dir.file("out.txt")));
  std::vector<double> numbers;
  for (double x; description >> x;) numbers.push_back(x);
  if (numbers.size() != 12) {
    ADD_FAILURE() << "unexpected VTK output description: " << description.str();
    return false;
  }
  for (std::size_t a = 0; a < 3; ++a) {
    out.first[a] = static_cast<int>(numbers[2 * a]);
    out.size[a] = static_cast<int>(numbers[2 * a + 1] - numbers[2 * a]) + 1;
    out.spacing[a] = numbers[6 + a];
    out.origin[a] = numbers[9 + a];
  }
  const std::string raw = read_file(dir.file("out.raw"));
  out.values.resize(raw.size() / sizeof(double));
  std::memcpy(out.values.data(), raw.data(), out.values.size() * sizeof(double));
  return true;
}

}  // namespace test
