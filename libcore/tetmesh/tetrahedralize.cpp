// The only translation unit that sees TetGen: its types stay here.
#define TETLIBRARY
#include <tetgen.h>

#include "libcore/tetmesh/tetrahedralize.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "libcore/errors.h"
#include "libcore/util/child_process.h"

namespace core {

namespace detail {
bool tetgen_terminate_is_replaced();       // tetgen_terminate.cpp
bool tetgen_queue_restart_is_installed();  // tetgen_queue_restart.cpp
}  // namespace detail

namespace {

// Redirects file descriptor 1 into a pipe while TetGen printf()s, so that stdout stays clean for
// data and --json. A thread drains the pipe (TetGen can print more than a pipe holds) and copies
// the text to stderr as it comes when asked.
class StdoutCapture {
 public:
  explicit StdoutCapture(bool is_echoed) {
    std::cout.flush();
    std::fflush(stdout);
    int fds[2];
    if (pipe(fds) != 0) throw ProcessingError("cannot capture TetGen's log: " + std::string(std::strerror(errno)));
    saved_stdout_ = dup(STDOUT_FILENO);
    if (saved_stdout_ < 0 || dup2(fds[1], STDOUT_FILENO) < 0) {
      const std::string why = std::strerror(errno);
      close(fds[0]);
      close(fds[1]);
      if (saved_stdout_ >= 0) close(saved_stdout_);
      throw ProcessingError("cannot capture TetGen's log: " + why);
    }
    close(fds[1]);  // fd 1 is now the only write end: the reader sees EOF once it is restored
    try {
      start_reader(fds[0], is_echoed);
    } catch (...) {
      dup2(saved_stdout_, STDOUT_FILENO);
      close(saved_stdout_);
      saved_stdout_ = -1;
      close(fds[0]);
      throw;
    }
  }
  ~StdoutCapture() { finish(); }
  StdoutCapture(const StdoutCapture&) = delete;
  StdoutCapture& operator=(const StdoutCapture&) = delete;

  //! Restores stdout and returns everything TetGen printed.
  std::string finish() {
    if (saved_stdout_ >= 0) {
      std::fflush(stdout);
      dup2(saved_stdout_, STDOUT_FILENO);
      close(saved_stdout_);
      saved_stdout_ = -1;
      reader_.join();
    }
    return text_;
  }

 private:
  void start_reader(int read_end, bool is_echoed) {
    reader_ = std::thread([this, fd = read_end, is_echoed] {
      char buffer[4096];
      for (;;) {
        const ssize_t n = read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        text_.append(buffer, static_cast<std::size_t>(n));
        if (is_echoed) {
          std::fwrite(buffer, 1, static_cast<std::size_t>(n), stderr);
          std::fflush(stderr);
        }
      }
      close(fd);
    });
  }

  int saved_stdout_ = -1;
  std::thread reader_;
  std::string text_;  // written by the reader thread only, read after join()
};

int checked_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX / 3))
    throw ProcessingError(std::string("too many ") + what + " for TetGen: " + std::to_string(n));
  return static_cast<int>(n);
}

// tetgenio owns its arrays (its destructor delete[]s them), so they are allocated with new[].
void fill_input(const Plc& plc, tetgenio& in) {
  in.firstnumber = 0;
  in.mesh_dim = 3;
  const int n = checked_count(plc.points.size(), "points");
  in.numberofpoints = n;
  in.pointlist = new REAL[static_cast<std::size_t>(3 * n)];
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    in.pointlist[3 * i] = plc.points[i].x;
    in.pointlist[3 * i + 1] = plc.points[i].y;
    in.pointlist[3 * i + 2] = plc.points[i].z;
  }
  if (plc.n_point_attributes > 0) {
    in.numberofpointattributes = plc.n_point_attributes;
    in.pointattributelist = new REAL[plc.point_attributes.size()];
    std::copy(plc.point_attributes.begin(), plc.point_attributes.end(), in.pointattributelist);
  }
  if (!plc.point_marker.empty()) {
    in.pointmarkerlist = new int[plc.point_marker.size()];
    std::copy(plc.point_marker.begin(), plc.point_marker.end(), in.pointmarkerlist);
  }

  in.numberoffacets = checked_count(plc.facets.size(), "facets");
  in.facetlist = new tetgenio::facet[plc.facets.size()];
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    const PlcFacet& source = plc.facets[f];
    facet.polygonlist = new tetgenio::polygon[source.polygons.size()];
    facet.numberofpolygons = static_cast<int>(source.polygons.size());
    for (std::size_t p = 0; p < source.polygons.size(); ++p) {
      tetgenio::polygon& polygon = facet.polygonlist[p];
      tetgenio::init(&polygon);
      polygon.vertexlist = new int[source.polygons[p].size()];
      polygon.numberofvertices = static_cast<int>(source.polygons[p].size());
      std::copy(source.polygons[p].begin(), source.polygons[p].end(), polygon.vertexlist);
    }
    if (!source.holes.empty()) {
      facet.holelist = new REAL[3 * source.holes.size()];
      facet.numberofholes = static_cast<int>(source.holes.size());
      for (std::size_t h = 0; h < source.holes.size(); ++h) {
        facet.holelist[3 * h] = source.holes[h].x;
        facet.holelist[3 * h + 1] = source.holes[h].y;
        facet.holelist[3 * h + 2] = source.holes[h].z;
      }
    }
  }
  if (plc.has_facet_markers) {
    in.facetmarkerlist = new int[plc.facets.size()];
    for (std::size_t f = 0; f < plc.facets.size(); ++f) in.facetmarkerlist[f] = plc.facets[f].marker;
  }

  if (!plc.holes.empty()) {
    in.numberofholes = checked_count(plc.holes.size(), "holes");
    in.holelist = new REAL[3 * plc.holes.size()];
    for (std::size_t h = 0; h < plc.holes.size(); ++h) {
      in.holelist[3 * h] = plc.holes[h].x;
      in.holelist[3 * h + 1] = plc.holes[h].y;
      in.holelist[3 * h + 2] = plc.holes[h].z;
    }
  }
  if (!plc.regions.empty()) {
    in.numberofregions = checked_count(plc.regions.size(), "regions");
    in.regionlist = new REAL[5 * plc.regions.size()];
    for (std::size_t r = 0; r < plc.regions.size(); ++r) {
      REAL* row = in.regionlist + 5 * r;
      row[0] = plc.regions[r].seed.x;
      row[1] = plc.regions[r].seed.y;
      row[2] = plc.regions[r].seed.z;
      row[3] = plc.regions[r].attribute;
      row[4] = plc.regions[r].max_volume;
    }
  }
}

TetMesh take_output(const tetgenio& out) {
  TetMesh mesh;
  const int base = out.firstnumber;
  const auto n_points = static_cast<std::size_t>(out.numberofpoints);
  mesh.points.resize(n_points);
  for (std::size_t i = 0; i < n_points; ++i)
    mesh.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  if (out.numberofpointattributes > 0 && out.pointattributelist) {
    mesh.n_point_attributes = out.numberofpointattributes;
    mesh.point_attributes.assign(
        out.pointattributelist,
        out.pointattributelist + n_points * static_cast<std::size_t>(out.numberofpointattributes));
  }
  if (out.pointmarkerlist) mesh.point_marker.assign(out.pointmarkerlist, out.pointmarkerlist + n_points);

  const auto n_tets = static_cast<std::size_t>(out.numberoftetrahedra);
  const auto corners = static_cast<std::size_t>(out.numberofcorners);
  mesh.tets.resize(n_tets);
  for (std::size_t t = 0; t < n_tets; ++t)
    for (std::size_t c = 0; c < 4; ++c) mesh.tets[t][c] = out.tetrahedronlist[t * corners + c] - base;
  if (out.numberoftetrahedronattributes > 0 && out.tetrahedronattributelist) {
    mesh.n_tet_attributes = out.numberoftetrahedronattributes;
    mesh.tet_attributes.assign(
        out.tetrahedronattributelist,
        out.tetrahedronattributelist + n_tets * static_cast<std::size_t>(out.numberoftetrahedronattributes));
  }

  const auto n_faces = static_cast<std::size_t>(out.numberoftrifaces);
  if (out.trifacelist) {
    mesh.faces.resize(n_faces);
    for (std::size_t f = 0; f < n_faces; ++f)
      for (std::size_t c = 0; c < 3; ++c) mesh.faces[f][c] = out.trifacelist[3 * f + c] - base;
    if (out.trifacemarkerlist) mesh.face_marker.assign(out.trifacemarkerlist, out.trifacemarkerlist + n_faces);
  }
  return mesh;
}

std::string snake_case(std::string label) {
  for (char& c : label)
    c = (c == ' ' || c == '-') ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return label;
}

long count_after(const std::string& line, const std::string& label) {
  return line.compare(0, label.size(), label) == 0 ? std::strtol(line.c_str() + label.size(), nullptr, 10) : -1;
}

// TetGen's log: "Refinement seconds:  0.022" per phase (indented lines are verbose sub-phases),
// then its statistics. Steiner counts are printed only when positive.
void parse_log(const std::string& log, TetgenResult& result) {
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    if (line == "Statistics:") result.steiner_inside = result.steiner_on_facets = result.steiner_on_segments = 0;
    std::string trimmed = line.substr(std::min(line.find_first_not_of(' '), line.size()));
    if (long n = count_after(trimmed, "Steiner points inside domain:"); n >= 0) result.steiner_inside = n;
    if (long n = count_after(trimmed, "Steiner points on facets:"); n >= 0) result.steiner_on_facets = n;
    if (long n = count_after(trimmed, "Steiner points on segments:"); n >= 0) result.steiner_on_segments = n;
    const std::size_t at = line.find(" seconds:");
    if (at == std::string::npos || at == 0 || line[0] == ' ') continue;
    result.phases.push_back({snake_case(line.substr(0, at)), std::strtod(line.c_str() + at + 9, nullptr)});
  }
}

// The line TetGen printed about its failure, if any ("Error:  ...", "!! ...").
std::string error_line(const std::string& log) {
  std::istringstream lines(log);
  std::string line, found;
  while (std::getline(lines, line)) {
    const std::size_t start = line.find_first_not_of(" !");
    if (start == std::string::npos) continue;
    const std::string text = line.substr(start);
    if (text.compare(0, 5, "Error") == 0 || line.compare(0, 2, "!!") == 0) found = text;
  }
  while (!found.empty() && (found.back() == '.' || found.back() == ' ' || found.back() == '\r')) found.pop_back();
  return found;
}

}  // namespace

std::string tetgen_error_words(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "internal error (a TetGen bug)";
    case 3:
      return "a self-intersection of the input surface was detected";
    case 4:
      return "a very small input feature size was detected (points or facets closer than the tolerance, TetGen's -T)";
    case 5:
      return "two very close input facets were detected (try 'Y' to add no Steiner points on the boundary)";
    case 10:
      return "an input error was detected";
    default:
      return "error code " + std::to_string(code);
  }
}

namespace {

// What a child's TetGen run sends back: its failure code (0 = none), then the mesh's arrays.
class Bytes {
 public:
  template <class T>
  void put(const std::vector<T>& v) {
    put_value(static_cast<std::uint64_t>(v.size()));
    text_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  template <class T>
  void put_value(T value) {
    text_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  std::string take() { return std::move(text_); }

 private:
  std::string text_;
};

class BytesReader {
 public:
  explicit BytesReader(const std::string& text) : text_(text) {}
  template <class T>
  void get(std::vector<T>& v) {
    v.resize(get_value<std::uint64_t>());
    read(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  T get_value() {
    T value{};
    read(&value, sizeof value);
    return value;
  }

 private:
  void read(void* to, std::size_t size) {
    if (size > text_.size() - at_) throw ProcessingError("TetGen's mesh came back cut short");
    std::memcpy(to, text_.data() + at_, size);
    at_ += size;
  }
  const std::string& text_;
  std::size_t at_ = 0;
};

std::string mesh_bytes(int failure, const TetMesh& mesh) {
  Bytes bytes;
  bytes.put_value(failure);
  bytes.put_value(mesh.n_point_attributes);
  bytes.put_value(mesh.n_tet_attributes);
  bytes.put(mesh.points);
  bytes.put(mesh.point_attributes);
  bytes.put(mesh.point_marker);
  bytes.put(mesh.tets);
  bytes.put(mesh.tet_attributes);
  bytes.put(mesh.faces);
  bytes.put(mesh.face_marker);
  return bytes.take();
}

int read_mesh_bytes(const std::string& text, TetMesh& mesh) {
  BytesReader bytes(text);
  const int failure = bytes.get_value<int>();
  mesh.n_point_attributes = bytes.get_value<int>();
  mesh.n_tet_attributes = bytes.get_value<int>();
  bytes.get(mesh.points);
  bytes.get(mesh.point_attributes);
  bytes.get(mesh.point_marker);
  bytes.get(mesh.tets);
  bytes.get(mesh.tet_attributes);
  bytes.get(mesh.faces);
  bytes.get(mesh.face_marker);
  return failure;
}

// One TetGen run, in a child process: a failed assertion inside libtet (Debian builds it with
// assertions on) ends the child with SIGABRT, not the tool, which can try again.
struct Run {
  TetMesh mesh;
  int failure = 0;  // TetGen's error code, or -signal when the child died of one
  std::string log;  // TetGen's output and, from the child's stderr, the assertion's message
  double seconds = 0;
  std::size_t peak_memory_bytes = 0;
};

Run run_tetgen(const Plc& plc, const std::string& switch_text, bool is_verbose) {
  Run run;
  const auto start = std::chrono::steady_clock::now();
  ChildOutcome outcome;
  {
    StdoutCapture capture(is_verbose);
    outcome = run_in_child([&] {
      ::dup2(STDOUT_FILENO, STDERR_FILENO);  // an assertion's message joins TetGen's log
      tetgenio in, out;
      fill_input(plc, in);
      tetgenbehavior behavior;
      std::vector<char> switches(switch_text.begin(), switch_text.end());
      switches.push_back('\0');
      int failure = 0;
      try {
        if (!behavior.parse_commandline(switches.data())) failure = 10;
        if (failure == 0) tetrahedralize(&behavior, &in, &out);
      } catch (int code) {
        failure = code;
      }
      return mesh_bytes(failure, failure == 0 ? take_output(out) : TetMesh{});
    });
    run.log = capture.finish();
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_memory_bytes = outcome.peak_memory_bytes;
  if (outcome.signal != 0) {
    run.failure = -outcome.signal;
  } else if (!outcome.is_finished) {
    throw ProcessingError("tetgen's process ended without a mesh (exit code " + std::to_string(outcome.exit_code) +
                          (outcome.exit_code == 1 ? ": out of memory?" : "") + ")");
  } else {
    run.failure = read_mesh_bytes(outcome.bytes, run.mesh);
  }
  return run;
}

// "internal check failed in fillcavity (tetgen.cxx:16432)" from glibc's assertion message.
std::string assertion_words(const std::string& log) {
  const std::size_t at = log.find("Assertion `");
  if (at == std::string::npos) return "an internal check failed";
  const std::size_t line_start = log.rfind('\n', at) == std::string::npos ? 0 : log.rfind('\n', at) + 1;
  const std::string line = log.substr(line_start, at - line_start);
  std::string where;
  if (const std::size_t file = line.find("tetgen.cxx:"); file != std::string::npos)
    where = line.substr(file, line.find(':', file + 11) - file);
  std::string function;
  if (const std::size_t f = line.find("tetgenmesh::"); f != std::string::npos)
    function = line.substr(f + 12, line.find('(', f) - f - 12);
  return "an internal check failed" + (function.empty() ? "" : " in " + function) +
         (where.empty() ? "" : " (" + where + ")");
}

std::string failure_words(const Run& run) {
  if (run.failure == -SIGABRT) return assertion_words(run.log);
  if (run.failure < 0) return std::string("it crashed (") + strsignal(-run.failure) + ")";
  std::string words = tetgen_error_words(run.failure);
  if (const std::string line = error_line(run.log); !line.empty()) words += "; tetgen: " + line;
  return words;
}

// Out of memory and bad input or switches fail again whatever is tried.
bool is_worth_retrying(int failure) { return failure != 1 && failure != 10; }

// Every point moved by up to `size` along each axis, by a hash of its index: the same input always
// gets the same moves.
Plc perturbed(const Plc& plc, double size) {
  Plc moved = plc;
  for (std::size_t i = 0; i < moved.points.size(); ++i) {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL * (i + 1);
    const auto unit = [&h] {  // splitmix64's mix, to [-1, 1)
      h ^= h >> 31, h *= 0xBF58476D1CE4E5B9ULL, h ^= h >> 27, h *= 0x94D049BB133111EBULL, h ^= h >> 33;
      return static_cast<double>(h >> 11) / static_cast<double>(1ULL << 53) * 2 - 1;
    };
    Vec3& p = moved.points[i];
    p.x += size * unit();
    p.y += size * unit();
    p.z += size * unit();
  }
  return moved;
}

double diagonal(const Plc& plc) {
  Vec3 lo = plc.points[0], hi = plc.points[0];
  for (const Vec3& p : plc.points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return std::sqrt(dot(hi - lo, hi - lo));
}

}  // namespace

TetgenResult tetrahedralize(const Plc& plc, const TetgenParams& params, const std::string& name) {
  detail::tetgen_terminate_is_replaced();
  if (!detail::tetgen_queue_restart_is_installed())
    throw ProcessingError("cannot find TetGen's memory pools in libtet");
  const std::string asked = tetgen_switches(params);
  if (plc.points.empty() || plc.facets.empty())
    throw InputError("nothing to tetrahedralize: no points or no facets", {name});
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    bool is_empty = plc.facets[f].polygons.empty();
    for (const auto& polygon : plc.facets[f].polygons) is_empty = is_empty || polygon.empty();
    // TetGen reads past the end of an empty polygon instead of refusing it.
    if (is_empty) throw InputError("facet " + std::to_string(f) + " has an empty polygon", {name});
  }

  // What is tried, in order, until one succeeds (see TetgenParams::is_retried).
  const double size = kTetgenPerturbation * diagonal(plc);
  const auto with = [&asked](const std::string& extra) {
    std::string s = asked;
    for (const char c : extra)
      if (s.find(c) == std::string::npos) s += c;
    return s;
  };
  std::vector<TetgenAttempt> plan = {{asked, 0, {}}};
  if (params.is_retried)
    for (const TetgenAttempt& a : {TetgenAttempt{with("M"), 0, {}}, TetgenAttempt{asked, size, {}},
                                   TetgenAttempt{with("Y"), 0, {}}, TetgenAttempt{with("MY"), size, {}}})
      if (std::none_of(plan.begin(), plan.end(), [&a](const TetgenAttempt& p) {
            return p.switches == a.switches && p.perturbation == a.perturbation;
          }))
        plan.push_back(a);

  TetgenResult result;
  std::optional<Plc> moved;
  for (TetgenAttempt& attempt : plan) {
    if (attempt.perturbation > 0 && !moved) moved = perturbed(plc, attempt.perturbation);
    Run run = run_tetgen(attempt.perturbation > 0 ? *moved : plc, attempt.switches, params.is_verbose);
    result.seconds += run.seconds;
    result.peak_memory_bytes = std::max(result.peak_memory_bytes, run.peak_memory_bytes);
    if (run.failure != 0) {
      attempt.failure = failure_words(run);
      attempt.code = run.failure;
      result.failed_attempts.push_back(attempt);
      if (is_worth_retrying(run.failure)) continue;
      break;
    }
    result.switches = attempt.switches;
    result.perturbation = attempt.perturbation;
    result.log = std::move(run.log);
    parse_log(result.log, result);
    if (run.mesh.tets.empty())
      throw ProcessingError("tetgen made no tetrahedra: the surface encloses no volume", {name});
    result.mesh = std::move(run.mesh);
    return result;
  }
  std::string message = "tetgen failed: " + result.failed_attempts[0].failure;
  if (result.failed_attempts.size() > 1)
    message += "; " + std::to_string(result.failed_attempts.size() - 1) +
               " other tries (other switches, a tiny perturbation of the points) failed too";
  throw TetgenFailure(message, {name}, std::move(result.failed_attempts));
}

bool TetgenFailure::found_self_intersection() const {
  return std::any_of(attempts.begin(), attempts.end(), [](const TetgenAttempt& a) { return a.code == 3; });
}

}  // namespace core
