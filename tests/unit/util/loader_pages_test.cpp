// release_loader_pages: the read-only first segments of the loaded objects (their symbol and string
// tables) leave the process's resident set, measured independently in /proc/self/smaps, and the
// loader still finds symbols afterwards (the pages fault back in).
#include "libcore/util/loader_pages.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

// Resident kB of the read-only mappings that start at offset 0 of a shared object: where the linker
// puts the ELF header, the hash, symbol and string tables and the relocation records.
long resident_table_kb() {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool is_table = false;
  long kb = 0;
  while (std::getline(smaps, line)) {
    std::istringstream fields(line);
    std::string range, perms, offset, device, inode, path;
    if (line.find('-') < line.find(' ') && (fields >> range >> perms >> offset >> device >> inode)) {
      fields >> path;
      is_table = perms == "r--p" && offset == "00000000" && path.find(".so") != std::string::npos;
      continue;
    }
    if (is_table && line.compare(0, 4, "Rss:") == 0) kb += std::stol(line.substr(4));
  }
  return kb;
}

}  // namespace

TEST(ReleaseLoaderPages, TheSymbolTablesLeaveTheResidentSet) {
  // Touch the tables as binding does: look a few symbols up by name.
  for (const char* name : {"malloc", "_ZNSt6chrono3_V212steady_clock3nowEv", "__cxa_throw"})
    ASSERT_NE(dlsym(RTLD_DEFAULT, name), nullptr) << name;
  const long before = resident_table_kb();
  ASSERT_GT(before, 0);
  const std::size_t released = core::release_loader_pages();
  const long after = resident_table_kb();
  EXPECT_GT(released, 0u);
  EXPECT_LT(after, before);
  EXPECT_GE(static_cast<long>(released / 1024), before - after);  // only what it said it released
}

TEST(ReleaseLoaderPages, TheLoaderStillWorksAfterwards) {
  core::release_loader_pages();
  // Symbol look-ups read the released string tables again: they fault back in from the file.
  void* found = dlsym(RTLD_DEFAULT, "_ZNSt6chrono3_V212steady_clock3nowEv");
  ASSERT_NE(found, nullptr);
  Dl_info info{};
  ASSERT_NE(dladdr(found, &info), 0);
  EXPECT_NE(std::string(info.dli_sname ? info.dli_sname : ""), "");
  // Unwinding reads other segments (.eh_frame), which stay.
  EXPECT_THROW(throw std::runtime_error("after release"), std::runtime_error);
  // Twice is as harmless as once.
  core::release_loader_pages();
  EXPECT_NE(dlsym(RTLD_DEFAULT, "malloc"), nullptr);
}
