// TetGen 1.5.0's terminatetetgen() (inline in tetgen.h, emitted weak in libtet) frees the mesh and
// then throws; the mesh's destructor frees it a second time while the exception unwinds, which
// crashes. libtet calls the function through its PLT, so this strong definition, exported by the
// executable, takes its place: it only throws, and the destructor frees the mesh once.
//
// tetgen.h is deliberately not included here: its inline definition would clash with this one.

class tetgenmesh;

void terminatetetgen(tetgenmesh* mesh, int code);

void terminatetetgen(tetgenmesh* /*mesh*/, int code) { throw code; }

namespace core::detail {

// Referenced by tetrahedralize.cpp so that the linker always takes this object out of the static
// library (nothing else names it: libtet defines its own weak copy).
bool tetgen_terminate_is_replaced() { return true; }

}  // namespace core::detail
