#include "libcore/tetmesh/tetgen_switches.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "libcore/errors.h"

namespace core {
namespace {

// Why a switch is refused: what medmesh would have to give TetGen, or what would be lost.
const char* refusal(char letter) {
  switch (letter) {
    case 'r': return "refines an existing mesh; surf2tet meshes a surface";
    case 'i': return "inserts points from a second input that medmesh does not pass";
    case 'm': return "needs a background mesh that medmesh does not pass";
    case 'd': return "only detects self-intersections and makes no mesh (the surface check does this)";
    case 'w': return "needs point weights";
    case 's': return "meshes a piecewise smooth complex, not a surface";
    case 'R': return "coarsens an existing mesh";
    case 'k': case 'g': return "writes files by itself; medmesh writes OUT.vtk";
    case 'N': case 'E': case 'F': case 'I': return "suppresses outputs that medmesh writes";
    case 'e': case 'n': case 'v': return "asks for outputs (edges, neighbours, Voronoi) that medmesh does not write";
    case 'h': case 'H': case '?': return "prints TetGen's help";
    default: return nullptr;
  }
}

bool is_accepted(char letter) { return std::strchr("pqaAYOSTMXCVQzcfDBJblLxo", letter) != nullptr; }

bool is_number_char(char c, bool with_exponent) {
  return (c >= '0' && c <= '9') || c == '.' || c == '/' || c == ',' ||
         (with_exponent && (c == 'e' || c == 'E' || c == '+' || c == '-'));
}

// Plain decimal without exponent: TetGen's parser of q takes digits and dots only.
std::string decimal(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9f", value);
  std::string s = text;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// Shortest round-trip form; TetGen's parser of a accepts exponents.
std::string general(double value) {
  char text[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

struct Scanned {
  std::string letters;   // every switch letter, in order
  bool has_fixed_volume = false;  // 'a' with a number
};

Scanned scan(const std::string& switches) {
  Scanned result;
  std::size_t i = (!switches.empty() && switches[0] == '-') ? 1 : 0;
  while (i < switches.size()) {
    const char letter = switches[i++];
    if (letter == 'o' && i < switches.size() && switches[i] == '2')
      throw UsageError("TetGen switch 'o2' (second-order tets) is not supported: medmesh keeps linear tets");
    if (const char* why = refusal(letter))
      throw UsageError(std::string("TetGen switch '") + letter + "' is not available: it " + why);
    if (!is_accepted(letter))
      throw UsageError(std::string("unknown TetGen switch '") + letter + "' in '" + switches + "'");
    const bool with_exponent = letter == 'a' || letter == 'S' || letter == 'T' || letter == 'x';
    const std::size_t start = i;
    // TetGen reads the number after 'a' only when it starts with a digit or a dot.
    if (letter != 'a' || (i < switches.size() && ((switches[i] >= '0' && switches[i] <= '9') || switches[i] == '.'))) {
      while (i < switches.size() && is_number_char(switches[i], with_exponent)) ++i;
    }
    if (letter == 'a' && i > start) result.has_fixed_volume = true;
    result.letters += letter;
  }
  return result;
}

}  // namespace

std::string tetgen_switches(const TetgenParams& params) {
  if (params.switches.find_first_of(" \t\n") != std::string::npos)
    throw UsageError("TetGen switches must be one word, without blanks: '" + params.switches + "'");
  const Scanned scanned = scan(params.switches);
  const auto has = [&scanned](char letter) { return scanned.letters.find(letter) != std::string::npos; };

  std::string result = params.switches.substr(!params.switches.empty() && params.switches[0] == '-' ? 1 : 0);
  if (!has('p')) result.insert(0, "p");

  if (params.radius_edge || params.min_dihedral) {
    if (has('q'))
      throw UsageError("the quality bound is given twice: as 'q' in the switches and as a radius-edge or dihedral bound");
    std::string q = "q";
    if (params.radius_edge) {
      if (!(*params.radius_edge > 0) || !std::isfinite(*params.radius_edge))
        throw UsageError("the radius-edge bound must be positive, got " + general(*params.radius_edge));
      q += decimal(*params.radius_edge);
    }
    if (params.min_dihedral) {
      if (!(*params.min_dihedral >= 0 && *params.min_dihedral <= 70))
        throw UsageError("the minimum dihedral angle must be in [0, 70] degrees, got " + general(*params.min_dihedral));
      q += "/" + decimal(*params.min_dihedral);
    }
    result += q;
  }
  if (params.max_volume) {
    if (scanned.has_fixed_volume)
      throw UsageError("the maximum volume is given twice: as 'a' in the switches and as a parameter");
    if (!(*params.max_volume > 0) || !std::isfinite(*params.max_volume))
      throw UsageError("the maximum tet volume must be positive, got " + general(*params.max_volume));
    result += "a" + general(*params.max_volume);
  }
  if (params.optimize) {
    if (has('O')) throw UsageError("the optimization level is given twice: as 'O' in the switches and as a parameter");
    if (*params.optimize < 0 || *params.optimize > 9)
      throw UsageError("the optimization level must be in 0..9, got " + std::to_string(*params.optimize));
    result += "O" + std::to_string(*params.optimize);
  }
  if (params.with_regions && !has('A')) result += "A";
  if (!has('z')) result += "z";
  return result;
}

}  // namespace core
