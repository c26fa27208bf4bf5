#include "libcore/util/loader_pages.h"

#if defined(__linux__)
#include <elf.h>
#include <link.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <cstdint>

namespace core {

#if defined(__linux__)
namespace {

// The address of the object's dynamic string table (DT_STRTAB); 0 when it has none, or when the
// loader wrote into its read-only segments (text relocations: those pages are private copies now).
// glibc relocates the dynamic section's addresses in place; where it does not, a value below the load
// base is relative to it.
std::uintptr_t string_table_of(const dl_phdr_info& info) {
  std::uintptr_t strings = 0;
  for (int p = 0; p < info.dlpi_phnum; ++p) {
    const ElfW(Phdr)& header = info.dlpi_phdr[p];
    if (header.p_type != PT_DYNAMIC) continue;
    const auto* dynamic = reinterpret_cast<const ElfW(Dyn)*>(info.dlpi_addr + header.p_vaddr);
    for (; dynamic->d_tag != DT_NULL; ++dynamic) {
      if (dynamic->d_tag == DT_TEXTREL || (dynamic->d_tag == DT_FLAGS && (dynamic->d_un.d_val & DF_TEXTREL) != 0))
        return 0;
      if (dynamic->d_tag == DT_STRTAB) {
        const std::uintptr_t address = dynamic->d_un.d_ptr;
        strings = address < info.dlpi_addr ? info.dlpi_addr + address : address;
      }
    }
  }
  return strings;
}

int release_one(dl_phdr_info* info, std::size_t, void* total) {
  const std::uintptr_t strings = string_table_of(*info);
  if (strings == 0) return 0;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  for (int p = 0; p < info->dlpi_phnum; ++p) {
    const ElfW(Phdr)& header = info->dlpi_phdr[p];
    // Read-only data only: never code (it runs) nor a writable or relocated segment (its pages are
    // private copies that MADV_DONTNEED would throw away).
    if (header.p_type != PT_LOAD || header.p_flags != PF_R) continue;
    const std::uintptr_t begin = info->dlpi_addr + header.p_vaddr, end = begin + header.p_filesz;
    if (strings < begin || strings >= end) continue;
    const std::uintptr_t first = (begin + page - 1) / page * page, last = end / page * page;  // whole pages
    if (last > first && madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED) == 0)
      *static_cast<std::size_t*>(total) += last - first;
  }
  return 0;
}

}  // namespace

std::size_t release_loader_pages() {
  std::size_t total = 0;
  dl_iterate_phdr(release_one, &total);
  return total;
}
#else
std::size_t release_loader_pages() { return 0; }
#endif

}  // namespace core
