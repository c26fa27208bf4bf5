// nifti volumes through formats::read_nifti_volume (what the tools read): the input's files (fuzz_support.h)
// go into the sandbox folder, the first one is the header (a plain input is one
// .nii file), the others are data files it may name. Paths in headers that lead
// out of the sandbox reach only files the fuzzer cannot write.
#include "formats/nifti.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_files(fuzz::as_text(data, size), "in.nii");
  formats::VolumeReadOptions options;
  options.max_voxels = fuzz::max_voxels;
  options.frame = size > 0 ? data[size - 1] % 3 - 1 : -1;  // -1 (one frame), 0 or 1
  fuzz::expect_read_or_refusal([&] { formats::read_nifti_volume(path, options); });
  return 0;
}
