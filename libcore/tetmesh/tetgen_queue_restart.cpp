// TetGen 1.5.0 keeps its queues of encroached segments, encroached subfaces and bad tets in memory
// pools, and walks a queue from the pool's first slot to the highest slot ever used, live or dead.
// The refinement first queues every segment (and every tet) at once; the pool never shrinks back,
// so every later walk (one per Steiner point that encroaches a segment or a facet) costs the
// number of segments of the whole PLC: quadratic in the size of the surface. One tissue's surface
// hides it; the frog's 15 tissues as one surface (850k triangles) did not finish in 25 minutes.
//
// TetGen restarts such a pool itself only when it stops early. This replacement of
// memorypool::alloc() (libtet calls it through its PLT, so the executable's definition takes its
// place, as tetgen_terminate.cpp does for terminatetetgen) restarts an empty queue pool before
// handing out a slot: the next walk then covers only what is queued. A pool is empty only
// between two walks (TetGen frees a queued item after processing it, and queues new ones while
// an item is being processed), so no walk is cut short. Only pools of queue items (a face or a
// tet handle) whose high mark is past `kSmallQueue` are restarted: below it TetGen's order of
// work, hence its mesh, is exactly the tetgen program's (the tests compare them).

#include <dlfcn.h>

#define TETLIBRARY
#include <tetgen.h>

namespace {

// Queues up to this many items keep TetGen's own slot reuse (and so its exact results).
constexpr long kSmallQueue = 50000;

using PoolAlloc = void* (*)(tetgenmesh::memorypool*);

PoolAlloc library_alloc() {
  static const PoolAlloc alloc = reinterpret_cast<PoolAlloc>(dlsym(RTLD_NEXT, "_ZN10tetgenmesh10memorypool5allocEv"));
  return alloc;
}

}  // namespace

void* tetgenmesh::memorypool::alloc() {
  static_assert(sizeof(tetgenmesh::face) == sizeof(tetgenmesh::triface), "queue items are handles");
  if (items == 0 && maxitems > kSmallQueue && itembytes == static_cast<int>(sizeof(tetgenmesh::face))) restart();
  return library_alloc()(this);
}

namespace core::detail {

// Referenced by tetrahedralize.cpp so that the linker always takes this object out of the static
// library.
bool tetgen_queue_restart_is_installed() { return library_alloc() != nullptr; }

}  // namespace core::detail
