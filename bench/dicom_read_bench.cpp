// Times formats::scan_dicom and formats::read_dicom_volume (the sparse read dcm2vol does) on one DICOM
// series (bench/dicom runs it
// under GNU time for the peak memory). Prints one JSON object:
// {"files":, "voxels":, "pixel_bytes":, "dense_bytes":, "scan_s":, "read_s":, "checksum":}
#include <chrono>
#include <cstdio>
#include <string>

#include "formats/dicom.h"
#include "libcore/errors.h"
#include "libcore/volume/volume.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dicom_read_bench SERIES_FOLDER\n");
    return 1;
  }
  using clock = std::chrono::steady_clock;
  try {
    const auto start = clock::now();
    const formats::DicomScan scan = formats::scan_dicom({argv[1]});
    const auto scanned = clock::now();
    const core::Volume volume = formats::read_dicom_volume(scan, 1, {});
    const auto read = clock::now();
    // A checksum keeps the read from being optimised away and shows the values are there.
    double checksum = 0;
    const core::GridGeometry& g = volume.geometry();
    for (int k = 0; k < g.size[2]; k += 7)
      for (int j = 0; j < g.size[1]; j += 13)
        for (int i = 0; i < g.size[0]; i += 17) checksum += volume.value(i, j, k);
    const std::size_t voxels = g.voxel_count();
    std::printf("{\"files\": %zu, \"voxels\": %zu, \"pixel_bytes\": %zu, \"dense_bytes\": %zu, \"scan_s\": %.4f, \"read_s\": %.4f, "
                "\"checksum\": %.1f}\n",
                scan.files[0].size(), voxels, voxels * 2, voxels * sizeof(float),
                std::chrono::duration<double>(scanned - start).count(), std::chrono::duration<double>(read - scanned).count(),
                checksum);
  } catch (const core::Error& e) {
    std::fprintf(stderr, "dicom_read_bench: error: %s\n", e.message().c_str());
    return 2;
  }
  return 0;
}
