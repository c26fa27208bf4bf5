// DICOM through our GDCM layer: the input's files (fuzz_support.h; a plain
// input is one .dcm file) go into the sandbox folder, which is scanned as a
// DICOM folder; every series found is read.
#include "formats/dicom.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::write_files(fuzz::as_text(data, size), "in.dcm");
  fuzz::expect_read_or_refusal([&] {
    const formats::DicomScan scan = formats::scan_dicom({fuzz::sandbox()});
    formats::DicomReadOptions options;
    options.max_voxels = fuzz::max_voxels;
    for (const auto& series : scan.series) {
      try {
        formats::read_dicom_volume(scan, series.index, options);
      } catch (const core::Error&) {
      }
    }
  });
  return 0;
}
