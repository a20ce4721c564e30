// Tetrahedralization of nested domains with TetGen 1.5, run in a forked child (see
// gamer/tetrahedralize.h).
#include <Eigen/Geometry>
#include <fcntl.h>
#include <omp.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>
#include <new>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <tetgen.h>

#include "gamer/error.h"
#include "gamer/intersections.h"
#include "gamer/region_point.h"
#include "gamer/tetrahedralize.h"
#include "tet_domain_volume.h"

namespace gamer {

namespace testing {
namespace {
std::atomic<ChildFault> g_fault{ChildFault::none};
}
void set_tetgen_child_fault(ChildFault fault) { g_fault = fault; }
}  // namespace testing

std::string tetgen_error_message(int code) {
  switch (code) {
    case 1: return "TetGen ran out of memory (error 1)";
    case 2: return "TetGen hit an internal error (error 2); the input may be degenerate";
    case 3: return "TetGen detected a self-intersection of the input surfaces (error 3)";
    case 4: return "TetGen detected a very small input feature size (error 4): vertices or faces closer "
                   "than its tolerance; lower TetOptions::epsilon or clean up the surface";
    case 5: return "TetGen detected two very close input facets (error 5); keep_input_surface (Y) may "
                   "help, or remove the near-duplicate faces";
    case 10: return "TetGen detected an input error (error 10): the PLC is invalid";
    default: return "TetGen failed with error code " + std::to_string(code);
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt_real(double x) {
  char buf[64];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

// The welded piecewise linear complex handed to TetGen.
struct Plc {
  std::vector<Vec3> vertices;
  std::vector<Triangle> faces;
  std::vector<int> markers;
  // The first (domain, face) each PLC face came from, for messages.
  std::vector<std::pair<Index, Index>> origin;
  std::vector<std::vector<Index>> domain_faces;  // per domain: its faces as PLC face indices
  std::vector<std::vector<bool>> domain_flipped;  // per domain face: the PLC face has the other orientation
  std::vector<double> regions;                   // x y z attribute maxvolume per region
  std::vector<double> holes;                     // x y z per hole
  bool region_volumes = false;
};

struct CoordHash {
  std::size_t operator()(const Vec3& v) const {
    std::uint64_t h = 1469598103934665603ull;
    for (int i = 0; i < 3; ++i) {
      double x = v[i] == 0.0 ? 0.0 : v[i];  // -0 == 0
      std::uint64_t bits;
      std::memcpy(&bits, &x, 8);
      h = (h ^ bits) * 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<std::size_t>(h);
  }
};
struct TriHash {
  std::size_t operator()(const Triangle& t) const {
    return (std::size_t(t[0]) * 73856093u) ^ (std::size_t(t[1]) * 19349663u) ^ (std::size_t(t[2]) * 83492791u);
  }
};
Triangle sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

std::string face_name(const Plc& plc, Index f) {
  return "face " + std::to_string(plc.origin[f].second) + " of domain " + std::to_string(plc.origin[f].first);
}

Plc build_plc(const std::vector<Domain>& domains) {
  Plc plc;
  std::size_t nv = 0, nf = 0;
  for (const Domain& d : domains) {
    nv += d.surface.vertices.size();
    nf += d.surface.faces.size();
  }
  std::unordered_map<Vec3, Index, CoordHash> vmap;
  vmap.reserve(nv);
  plc.vertices.reserve(nv);
  std::unordered_map<Triangle, Index, TriHash> fmap;
  fmap.reserve(nf);
  plc.faces.reserve(nf);
  plc.markers.reserve(nf);
  plc.origin.reserve(nf);
  plc.domain_faces.resize(domains.size());
  plc.domain_flipped.resize(domains.size());
  std::vector<Index> remap;
  std::vector<Index> last_user, last_face;  // per PLC face: the last domain (and its face) that used it
  last_user.reserve(nf);
  last_face.reserve(nf);
  for (std::size_t d = 0; d < domains.size(); ++d) {
    const SurfaceArrays& s = domains[d].surface;
    if (!s.markers.empty() && s.markers.size() != s.faces.size())
      throw MeshError("domain " + std::to_string(d) + ": " + std::to_string(s.markers.size()) +
                      " face markers for " + std::to_string(s.faces.size()) + " faces");
    if (s.faces.empty()) throw MeshError("domain " + std::to_string(d) + " has no faces");
    detail::check_encloses_volume(s, "domain " + std::to_string(d));
    remap.resize(s.vertices.size());
    for (std::size_t v = 0; v < s.vertices.size(); ++v) {
      const Vec3& p = s.vertices[v];
      if (!p.allFinite())
        throw MeshError("domain " + std::to_string(d) + ": vertex " + std::to_string(v) + " is not finite");
      auto [it, inserted] = vmap.try_emplace(p, static_cast<Index>(plc.vertices.size()));
      if (inserted) plc.vertices.push_back(p);
      remap[v] = it->second;
    }
    plc.domain_faces[d].reserve(s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
      Triangle t = s.faces[f];
      for (Index& i : t) {
        if (i >= s.vertices.size())
          throw MeshError("domain " + std::to_string(d) + ": face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(i) + " of " + std::to_string(s.vertices.size()));
        i = remap[i];
      }
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        throw MeshError("domain " + std::to_string(d) + ": face " + std::to_string(f) +
                        " is degenerate (two of its vertices coincide)");
      const Triangle key = sorted(t);
      const int marker = s.markers.empty() ? kUnmarked : s.markers[f];
      auto [it, inserted] = fmap.try_emplace(key, static_cast<Index>(plc.faces.size()));
      if (inserted) {
        plc.faces.push_back(t);
        plc.markers.push_back(marker);
        plc.origin.emplace_back(static_cast<Index>(d), static_cast<Index>(f));
        last_user.push_back(static_cast<Index>(d));
        last_face.push_back(static_cast<Index>(f));
      } else if (last_user[it->second] == d) {
        throw MeshError("domain " + std::to_string(d) + ": faces " + std::to_string(last_face[it->second]) + " and " +
                        std::to_string(f) + " are duplicates (same three vertices)");
      } else if (plc.markers[it->second] == kUnmarked) {
        plc.markers[it->second] = marker;  // a shared interface face: the first non-zero marker wins
      }
      last_user[it->second] = static_cast<Index>(d);
      last_face[it->second] = static_cast<Index>(f);
      plc.domain_faces[d].push_back(it->second);
      // Same orientation iff t is a cyclic rotation of the stored face.
      const Triangle& st = plc.faces[it->second];
      const int k0 = st[0] == t[0] ? 0 : st[1] == t[0] ? 1 : 2;
      plc.domain_flipped[d].push_back(st[(k0 + 1) % 3] != t[1]);
    }
  }
  return plc;
}

// Closed, manifold and consistently oriented, per domain.
void check_plc_topology(const std::vector<Domain>& domains, const Plc& plc) {
  // Closed and manifold, per domain: every edge in exactly two of the domain's faces.
  for (std::size_t d = 0; d < domains.size(); ++d) {
    // (edge key, local face * 2 + direction bit)
    std::vector<std::pair<std::uint64_t, std::uint64_t>> edges;
    const auto& fl = plc.domain_faces[d];
    edges.reserve(fl.size() * 3);
    for (std::size_t f = 0; f < fl.size(); ++f) {
      Triangle t = plc.faces[fl[f]];
      if (plc.domain_flipped[d][f]) std::swap(t[1], t[2]);
      for (int k = 0; k < 3; ++k) {
        const Index u = t[k], w = t[(k + 1) % 3];
        const std::uint64_t a = std::min(u, w), b = std::max(u, w);
        edges.emplace_back((a << 32) | b, std::uint64_t(f) * 2 + (u < w));
      }
    }
    std::sort(edges.begin(), edges.end());
    std::vector<std::string> open, nonmanifold, flipped;
    for (std::size_t s = 0; s < edges.size();) {
      std::size_t e = s;
      while (e < edges.size() && edges[e].first == edges[s].first) ++e;
      const std::size_t count = e - s;
      const Index a = Index(edges[s].first >> 32), b = Index(edges[s].first & 0xffffffffu);
      const std::string edge = "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") of face";
      if (count == 1 && open.size() < 5) open.push_back(edge + " " + std::to_string(edges[s].second / 2));
      if (count > 2 && nonmanifold.size() < 5) {
        std::string faces;
        for (std::size_t k = s; k < e; ++k) faces += (k > s ? ", " : "s ") + std::to_string(edges[k].second / 2);
        nonmanifold.push_back(edge + faces);
      }
      if (count == 2 && (edges[s].second & 1) == (edges[s + 1].second & 1) && flipped.size() < 5)
        flipped.push_back(edge + "s " + std::to_string(edges[s].second / 2) + " and " +
                          std::to_string(edges[s + 1].second / 2));
      s = e;
    }
    const auto join = [](const std::vector<std::string>& v) {
      std::string r;
      for (const auto& s : v) r += (r.empty() ? "" : "; ") + s;
      return r;
    };
    if (!open.empty())
      throw MeshError("domain " + std::to_string(d) + " is not closed: boundary " + join(open) +
                      " (vertex numbers are after welding equal coordinates)");
    if (!nonmanifold.empty())
      throw MeshError("domain " + std::to_string(d) + " is not manifold: " + join(nonmanifold) +
                      " (vertex numbers are after welding equal coordinates)");
    if (!flipped.empty())
      throw MeshError("domain " + std::to_string(d) + " is not consistently oriented: " + join(flipped) +
                      " run the edge in the same direction (orient each component's faces all outward or all "
                      "inward; vertex numbers are after welding equal coordinates)");
  }
}

// Degenerate faces, intersections and near coincidences over all faces of all domains.
void check_plc_geometry(const Plc& plc, double relative_tolerance) {
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    const Triangle& t = plc.faces[f];
    if (predicates::triangle_degenerate(plc.vertices[t[0]], plc.vertices[t[1]], plc.vertices[t[2]]))
      throw MeshError(face_name(plc, Index(f)) + " is degenerate (zero area)");
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& v : plc.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  SelfIntersectionOptions so;
  so.max_pairs = 8;
  so.tolerance = relative_tolerance * (hi - lo).norm();
  const std::vector<FacePair> pairs = intersecting_face_pairs(SurfaceArrays{plc.vertices, plc.faces, {}}, so);
  if (pairs.empty()) return;
  bool any_hit = false;
  for (const FacePair& p : pairs) any_hit |= p.intersect;
  std::string msg;
  int listed = 0;
  for (const FacePair& p : pairs) {
    if (p.intersect != any_hit || listed == 5) continue;
    ++listed;
    const Index df = plc.origin[p.f].first, dg = plc.origin[p.g].first;
    std::string what;
    if (df == dg)
      what = "domain " + std::to_string(df) + (any_hit ? " is self-intersecting" : " has nearly coincident faces") +
             ": faces " + std::to_string(plc.origin[p.f].second) + " and " + std::to_string(plc.origin[p.g].second);
    else
      what = "the surfaces of domains " + std::to_string(df) + " and " + std::to_string(dg) +
             (any_hit ? " cross" : " nearly touch") + ": " + face_name(plc, p.f) +
             (any_hit ? " intersects " : " is within the tolerance of ") + face_name(plc, p.g);
    msg += (msg.empty() ? "" : "; ") + what;
  }
  if (!any_hit) msg += " (closer than " + fmt_real(so.tolerance) + ", coincidence_tolerance * bbox diagonal)";
  throw MeshError(msg);
}

// ---------------------------------------------------------------------------------------------------
// TetGen input and output.

void fill_tetgenio(const Plc& plc, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(plc.vertices.size());
  in.pointlist = new REAL[plc.vertices.size() * 3];
  std::memcpy(in.pointlist, plc.vertices.data(), plc.vertices.size() * 3 * sizeof(double));
  in.numberoffacets = static_cast<int>(plc.faces.size());
  in.facetlist = new tetgenio::facet[plc.faces.size()];
  in.facetmarkerlist = new int[plc.faces.size()];
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(fc.polygonlist);
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) fc.polygonlist[0].vertexlist[k] = static_cast<int>(plc.faces[f][k]);
    in.facetmarkerlist[f] = plc.markers[f];
  }
  in.numberofregions = static_cast<int>(plc.regions.size() / 5);
  if (in.numberofregions) {
    in.regionlist = new REAL[plc.regions.size()];
    std::copy(plc.regions.begin(), plc.regions.end(), in.regionlist);
  }
  in.numberofholes = static_cast<int>(plc.holes.size() / 3);
  if (in.numberofholes) {
    in.holelist = new REAL[plc.holes.size()];
    std::copy(plc.holes.begin(), plc.holes.end(), in.holelist);
  }
}

const Vec3& point_of(const tetgenio& out, int i) { return *reinterpret_cast<const Vec3*>(out.pointlist + 3 * i); }

// Cell c with positive orientation (corners 2 and 3 swapped when TetGen's is negative).
Tetrahedron oriented_cell(const tetgenio& out, int c) {
  const int* t = out.tetrahedronlist + static_cast<std::size_t>(c) * out.numberofcorners;
  Tetrahedron cell{Index(t[0]), Index(t[1]), Index(t[2]), Index(t[3])};
  if (predicates::orient3d(point_of(out, t[0]), point_of(out, t[1]), point_of(out, t[2]), point_of(out, t[3])) < 0)
    std::swap(cell[2], cell[3]);
  return cell;
}

// The six midside nodes of a 10-node cell in the edge order of TetResult::edge_nodes, matched to the
// edges by position (TetGen places them at the edge midpoints).
std::array<Index, 6> edge_nodes_of(const tetgenio& out, int c, const Tetrahedron& cell) {
  const int* extra = out.tetrahedronlist + static_cast<std::size_t>(c) * out.numberofcorners + 4;
  std::array<Index, 6> result{};
  for (int e = 0; e < 6; ++e) {
    const Vec3 mid =
        0.5 * (point_of(out, int(cell[kEdgeNodeOrder[e][0]])) + point_of(out, int(cell[kEdgeNodeOrder[e][1]])));
    double best = 1e300;
    for (int k = 0; k < 6; ++k) {
      const double d = (point_of(out, extra[k]) - mid).squaredNorm();
      if (d < best) {
        best = d;
        result[e] = Index(extra[k]);
      }
    }
  }
  return result;
}

int cell_marker(const tetgenio& out, int c) {
  if (out.numberoftetrahedronattributes == 0) return kUnmarked;
  return static_cast<int>(std::lround(out.tetrahedronattributelist[std::size_t(c) * out.numberoftetrahedronattributes]));
}

void convert_in_process(const tetgenio& out, TetResult& r) {
  TetArrays& m = r.mesh;
  m.vertices.resize(std::size_t(out.numberofpoints));
  for (std::size_t v = 0; v < m.vertices.size(); ++v) m.vertices[v] = point_of(out, int(v));
  const std::size_t nc = std::size_t(out.numberoftetrahedra);
  m.cells.resize(nc);
  m.cell_markers.resize(nc);
  if (out.numberofcorners == 10) r.edge_nodes.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    m.cells[c] = oriented_cell(out, int(c));
    m.cell_markers[c] = cell_marker(out, int(c));
    if (out.numberofcorners == 10) r.edge_nodes[c] = edge_nodes_of(out, int(c), m.cells[c]);
  }
  const std::size_t nf = std::size_t(out.numberoftrifaces);
  m.faces.resize(nf);
  m.face_markers.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) m.faces[f][k] = Index(out.trifacelist[3 * f + k]);
    m.face_markers[f] = out.trifacemarkerlist ? out.trifacemarkerlist[f] : kUnmarked;
  }
}

// ---------------------------------------------------------------------------------------------------
// The child process and the wire format of its answer.

constexpr std::uint64_t kMagic = 0x47414d4552544554ull;  // "GAMERTET"
struct WireHeader {
  std::uint64_t magic = kMagic;
  std::int32_t status = 0;  // 0 ok, 1 TetGen threw an int, 2 std::exception, 3 out of memory
  std::int32_t code = 0;
  std::uint64_t nv = 0, nc = 0, nf = 0;
  std::uint32_t edge_nodes = 0;
  std::uint32_t msg_len = 0;
  double tetgen_seconds = 0;
};

bool write_all(int fd, const void* data, std::size_t len) {
  const char* p = static_cast<const char*>(data);
  while (len > 0) {
    const ssize_t w = ::write(fd, p, std::min<std::size_t>(len, 1 << 20));
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    len -= std::size_t(w);
  }
  return true;
}

// Streams the result in chunks so that the child needs no second copy of the output.
void send_result(int fd, const tetgenio& out, double tetgen_seconds) {
  WireHeader h;
  h.nv = std::uint64_t(out.numberofpoints);
  h.nc = std::uint64_t(out.numberoftetrahedra);
  h.nf = std::uint64_t(out.numberoftrifaces);
  h.edge_nodes = out.numberofcorners == 10;
  h.tetgen_seconds = tetgen_seconds;
  if (!write_all(fd, &h, sizeof h)) _exit(40);
  if (!write_all(fd, out.pointlist, h.nv * 3 * sizeof(double))) _exit(41);
  constexpr std::size_t kChunk = 1 << 16;
  std::vector<Tetrahedron> cells;
  std::vector<int> markers;
  std::vector<std::array<Index, 6>> edges;
  for (std::size_t s = 0; s < h.nc; s += kChunk) {
    cells.clear();
    for (std::size_t c = s; c < std::min<std::size_t>(h.nc, s + kChunk); ++c) cells.push_back(oriented_cell(out, int(c)));
    if (!write_all(fd, cells.data(), cells.size() * sizeof(Tetrahedron))) _exit(42);
  }
  for (std::size_t s = 0; s < h.nc; s += kChunk) {
    markers.clear();
    for (std::size_t c = s; c < std::min<std::size_t>(h.nc, s + kChunk); ++c) markers.push_back(cell_marker(out, int(c)));
    if (!write_all(fd, markers.data(), markers.size() * sizeof(int))) _exit(43);
  }
  static_assert(sizeof(Triangle) == 3 * sizeof(int), "Triangle is three 32-bit indices");
  if (!write_all(fd, out.trifacelist, h.nf * sizeof(Triangle))) _exit(44);
  markers.assign(h.nf, kUnmarked);
  if (out.trifacemarkerlist) std::copy(out.trifacemarkerlist, out.trifacemarkerlist + h.nf, markers.begin());
  if (!write_all(fd, markers.data(), h.nf * sizeof(int))) _exit(45);
  if (h.edge_nodes) {
    for (std::size_t s = 0; s < h.nc; s += kChunk) {
      edges.clear();
      for (std::size_t c = s; c < std::min<std::size_t>(h.nc, s + kChunk); ++c)
        edges.push_back(edge_nodes_of(out, int(c), oriented_cell(out, int(c))));
      if (!write_all(fd, edges.data(), edges.size() * sizeof(edges[0]))) _exit(46);
    }
  }
}

void send_failure(int fd, int status, int code, const std::string& msg) {
  WireHeader h;
  h.status = status;
  h.code = code;
  h.msg_len = std::uint32_t(std::min<std::size_t>(msg.size(), 4096));
  write_all(fd, &h, sizeof h);
  write_all(fd, msg.data(), h.msg_len);
}

[[noreturn]] void child_main(const Plc& plc, const std::string& switches, const TetOptions& opt, int result_fd,
                             int log_fd) {
  ::dup2(log_fd, 1);
  ::dup2(log_fd, 2);
  ::close(log_fd);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // phases reach the parent as they happen
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL, SIGTERM, SIGPIPE}) std::signal(sig, SIG_DFL);
  std::signal(SIGINT, SIG_IGN);  // Ctrl-C goes to the caller, which cancels through the callback
  if (opt.memory_limit) {
    // Limit what TetGen may add to the address space the child inherited.
    unsigned long pages = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%lu", &pages) != 1) pages = 0;
      std::fclose(f);
    }
    const rlim_t limit = rlim_t(pages) * rlim_t(::sysconf(_SC_PAGESIZE)) + opt.memory_limit;
    rlimit lim{limit, limit};
    ::setrlimit(RLIMIT_AS, &lim);
  }
  try {
    switch (testing::g_fault.load()) {
      case testing::ChildFault::abort: std::abort();
      case testing::ChildFault::segfault: std::raise(SIGSEGV); break;
      case testing::ChildFault::hang:
        for (;;) ::pause();
      case testing::ChildFault::exit_nonzero: _exit(7);
      case testing::ChildFault::out_of_memory: throw std::bad_alloc();
      case testing::ChildFault::throw_int: throw 2;
      case testing::ChildFault::none: break;
    }
    tetgenio in, out;
    fill_tetgenio(plc, in);
    tetgenbehavior b;
    std::vector<char> sw(switches.begin(), switches.end());
    sw.push_back('\0');
    if (!b.parse_commandline(sw.data())) throw 10;
    const auto t0 = Clock::now();
    ::tetrahedralize(&b, &in, &out);
    const double secs = seconds_since(t0);
    std::fflush(stdout);
    send_result(result_fd, out, secs);
  } catch (int code) {
    std::fflush(stdout);
    send_failure(result_fd, 1, code, tetgen_error_message(code));
  } catch (const std::bad_alloc&) {
    send_failure(result_fd, 3, 0, "TetGen ran out of memory");
  } catch (const std::exception& e) {
    send_failure(result_fd, 2, 0, e.what());
  }
  ::close(result_fd);
  _exit(0);
}

// Progress phases from TetGen's log lines (TetGen 1.5 prints these headings without -Q).
double phase_of(const std::string& line, std::string* label) {
  static const std::pair<const char*, double> kPhases[] = {
      {"Delaunizing", 0.15},  {"Creating surface mesh", 0.25}, {"Recovering boundaries", 0.3},
      {"Removing exterior", 0.4}, {"Recovering Delaunayness", 0.45}, {"Refining mesh", 0.5},
      {"Smoothing", 0.7}, {"Optimizing", 0.75}, {"Improving", 0.75}, {"Jettisoning", 0.8}, {"Writing", 0.85}};
  for (const auto& [key, frac] : kPhases)
    if (line.rfind(key, 0) == 0) {
      *label = key;
      return frac;
    }
  return -1;
}

struct Sink {
  char* data;
  std::size_t len;
};

// Runs TetGen in a forked child. `while_child_runs` is called in the caller right after the fork (the
// geometric checks run there, concurrently with TetGen); if it throws, the child is killed.
void run_isolated(Plc& plc, const std::string& switches, const TetOptions& opt, const ProgressCallback& progress,
                  TetResult& r, const std::function<void()>& while_child_runs) {
  int res_pipe[2], log_pipe[2];
  if (::pipe2(res_pipe, O_CLOEXEC) != 0 || ::pipe2(log_pipe, O_CLOEXEC) != 0)
    throw MeshError(std::string("cannot create a pipe for the TetGen child: ") + std::strerror(errno));
  std::fflush(nullptr);
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    unsigned long size = 0, resident = 0;
    if (std::fscanf(f, "%lu %lu", &size, &resident) == 2)
      r.stats.rss_at_fork_kb = long(resident * (unsigned long)(::sysconf(_SC_PAGESIZE)) / 1024);
    std::fclose(f);
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {res_pipe[0], res_pipe[1], log_pipe[0], log_pipe[1]}) ::close(fd);
    throw MeshError(std::string("cannot fork the TetGen child: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(res_pipe[0]);
    ::close(log_pipe[0]);
    child_main(plc, switches, opt, res_pipe[1], log_pipe[1]);
  }
  ::close(res_pipe[1]);
  ::close(log_pipe[1]);
  if (while_child_runs) {
    try {
      while_child_runs();
    } catch (...) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      ::close(res_pipe[0]);
      ::close(log_pipe[0]);
      throw;
    }
  }
  plc = Plc();  // the child has its own copy; free ours
  const int rfd = res_pipe[0], lfd = log_pipe[0];
  ::fcntl(rfd, F_SETFL, O_NONBLOCK);
  ::fcntl(lfd, F_SETFL, O_NONBLOCK);

  bool reaped = false;
  const auto kill_child = [&] {
    reaped = true;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    ::close(rfd);
    ::close(lfd);
  };

  WireHeader header;
  std::vector<Sink> sinks{{reinterpret_cast<char*>(&header), sizeof header}};
  std::size_t sink = 0, filled = 0;
  bool header_done = false, result_eof = false, log_eof = false;
  std::string message, line, log;
  const auto t_child = Clock::now();
  auto last_report = Clock::now() - std::chrono::seconds(1);
  double fraction = 0.1;
  std::string label = "starting TetGen";
  try {
    while (!(result_eof && log_eof)) {
      pollfd fds[2] = {{rfd, POLLIN, 0}, {lfd, POLLIN, 0}};
      const int n = ::poll(fds, 2, 50);
      if (n < 0 && errno != EINTR) throw MeshError(std::string("poll failed: ") + std::strerror(errno));
      // Log: progress phases, and the text itself when asked for.
      if (!log_eof) {
        char buf[8192];
        for (;;) {
          const ssize_t got = ::read(lfd, buf, sizeof buf);
          if (got > 0) {
            for (ssize_t i = 0; i < got; ++i) {
              if (buf[i] != '\n') {
                if (line.size() < 4096) line += buf[i];
                continue;
              }
              std::string lab;
              const double f = phase_of(line, &lab);
              if (f > fraction) {
                fraction = f;
                label = lab;
                last_report = Clock::now() - std::chrono::seconds(1);
              }
              if (!opt.quiet && log.size() < (1u << 20)) log += line + "\n";
              line.clear();
            }
            continue;
          }
          if (got == 0) log_eof = true;
          else if (errno == EINTR) continue;
          break;
        }
      }
      if (!result_eof) {
        for (;;) {
          if (sink == sinks.size()) {
            char extra[256];
            const ssize_t got = ::read(rfd, extra, sizeof extra);
            if (got == 0) result_eof = true;
            if (got >= 0 || errno != EINTR) break;
            continue;
          }
          Sink& s = sinks[sink];
          const ssize_t got = s.len ? ::read(rfd, s.data + filled, s.len - filled) : 0;
          if (got < 0) {
            if (errno == EINTR) continue;
            break;  // EAGAIN
          }
          if (got == 0 && s.len) {
            result_eof = true;
            break;
          }
          filled += std::size_t(got);
          if (filled < s.len) continue;
          ++sink;
          filled = 0;
          if (!header_done && sink == 1) {
            header_done = true;
            if (header.magic != kMagic) throw MeshError("the TetGen child sent a corrupt answer");
            if (header.status != 0) {
              message.resize(header.msg_len);
              sinks.push_back({message.data(), message.size()});
              continue;
            }
            TetArrays& m = r.mesh;
            m.vertices.resize(header.nv);
            m.cells.resize(header.nc);
            m.cell_markers.resize(header.nc);
            m.faces.resize(header.nf);
            m.face_markers.resize(header.nf);
            sinks.push_back({reinterpret_cast<char*>(m.vertices.data()), header.nv * 3 * sizeof(double)});
            sinks.push_back({reinterpret_cast<char*>(m.cells.data()), header.nc * sizeof(Tetrahedron)});
            sinks.push_back({reinterpret_cast<char*>(m.cell_markers.data()), header.nc * sizeof(int)});
            sinks.push_back({reinterpret_cast<char*>(m.faces.data()), header.nf * sizeof(Triangle)});
            sinks.push_back({reinterpret_cast<char*>(m.face_markers.data()), header.nf * sizeof(int)});
            if (header.edge_nodes) {
              r.edge_nodes.resize(header.nc);
              sinks.push_back({reinterpret_cast<char*>(r.edge_nodes.data()), header.nc * sizeof(r.edge_nodes[0])});
            }
            fraction = std::max(fraction, 0.9);
            label = "receiving the mesh";
          }
        }
      }
      const double elapsed = seconds_since(t_child);
      if (opt.time_limit > 0 && elapsed > opt.time_limit) {
        kill_child();
        throw MeshError("TetGen exceeded the time limit of " + fmt_real(opt.time_limit) +
                        " s and was stopped (last phase: " + label + ")");
      }
      if (progress && Clock::now() - last_report > std::chrono::milliseconds(100)) {
        last_report = Clock::now();
        if (!progress(fraction, label)) {
          kill_child();
          throw Cancelled();
        }
      }
    }
  } catch (...) {
    if (!reaped) kill_child();
    throw;
  }
  ::close(rfd);
  ::close(lfd);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  r.stats.child_max_rss_kb = ru.ru_maxrss;
  r.stats.log = std::move(log);
  if (!line.empty() && !opt.quiet) r.stats.log += line;
  const bool complete = header_done && sink == sinks.size();
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::string why = std::string(strsignal(sig));
    if (sig == SIGKILL) why += "; the system may have run out of memory";
    throw MeshError("TetGen crashed (signal " + std::to_string(sig) + ", " + why +
                    ") in its child process; the caller is unaffected. Last phase: " + label);
  }
  if (header_done && header.status != 0) {
    if (header.status == 3) throw MeshError("TetGen ran out of memory in its child process");
    throw MeshError(message);
  }
  if (!complete || WEXITSTATUS(status) != 0)
    throw MeshError("the TetGen child process ended (exit status " + std::to_string(WEXITSTATUS(status)) +
                    ") without a complete result");
  r.stats.tetgen_seconds = header.tetgen_seconds;
}

}  // namespace

std::string tetgen_switches(const TetOptions& o, bool regions, bool region_volumes) {
  if (o.max_radius_edge_ratio < 0 || o.min_dihedral_angle < 0 || o.min_dihedral_angle >= 70.5)
    throw MeshError("TetOptions: max_radius_edge_ratio must be >= 0 and min_dihedral_angle in [0, 70.5) degrees");
  if (o.optimization_level < 0 || o.optimization_level > 10)
    throw MeshError("TetOptions: optimization_level must be in 0..10");
  if (!(o.optimization_max_dihedral > 90 && o.optimization_max_dihedral < 180))
    throw MeshError("TetOptions: optimization_max_dihedral must be in (90, 180) degrees");
  if (o.max_volume && !(*o.max_volume > 0)) throw MeshError("TetOptions: max_volume must be > 0");
  if (!(o.epsilon > 0)) throw MeshError("TetOptions: epsilon must be > 0");
  std::string s = "pz";
  if (o.quality) s += "q" + fmt_real(o.max_radius_edge_ratio) + "/" + fmt_real(o.min_dihedral_angle);
  s += "O" + std::to_string(o.optimization_level);
  if (o.keep_input_surface) s += "Y";
  if (regions) s += "A";
  if (region_volumes) s += "a";
  if (o.max_volume) s += "a" + fmt_real(*o.max_volume);
  if (o.second_order) s += "o2";
  s += "T" + fmt_real(o.epsilon);
  s += "o/" + fmt_real(o.optimization_max_dihedral);
  if (!o.isolate || o.quiet) s += "Q";
  s += o.extra_switches;
  return s;
}

void check_tet_domains(const std::vector<Domain>& domains, double coincidence_tolerance) {
  if (domains.empty()) throw MeshError("tetrahedralize: no domains given");
  const Plc plc = build_plc(domains);
  check_plc_topology(domains, plc);
  check_plc_geometry(plc, coincidence_tolerance);
}

TetResult tetrahedralize(const std::vector<Domain>& domains, const TetOptions& options,
                         const ProgressCallback& progress) {
  const auto t0 = Clock::now();
  if (domains.empty()) throw MeshError("tetrahedralize: no domains given");
  if (progress && !progress(0.0, "checking the input")) throw Cancelled();
  TetResult r;
  Plc plc = build_plc(domains);
  // Topology first (region points need closed, consistently oriented surfaces); the geometric checks run
  // in parallel with the TetGen child when isolated, before it otherwise.
  if (options.check_input) check_plc_topology(domains, plc);
  if (options.check_input && !options.isolate) check_plc_geometry(plc, options.coincidence_tolerance);
  for (std::size_t d = 0; d < domains.size(); ++d)
    if (domains[d].max_volume && !(*domains[d].max_volume > 0))
      throw MeshError("domain " + std::to_string(d) + ": max_volume must be > 0");
  if (progress && !progress(0.05, "finding region points")) throw Cancelled();
  std::vector<std::vector<Vec3>> points;
  try {
    points = find_region_points(domains);
  } catch (const MeshError&) {
    // A region point may be missing because surfaces cross: report that cause first.
    if (options.check_input && options.isolate) check_plc_geometry(plc, options.coincidence_tolerance);
    throw;
  }
  for (std::size_t d = 0; d < domains.size(); ++d)
    for (const Vec3& p : points[d]) {
    if (domains[d].is_hole) {
      plc.holes.insert(plc.holes.end(), {p.x(), p.y(), p.z()});
      r.stats.hole_points.push_back(p);
    } else {
      const double vol = domains[d].max_volume.value_or(-1.0);
      plc.region_volumes |= domains[d].max_volume.has_value();
      plc.regions.insert(plc.regions.end(), {p.x(), p.y(), p.z(), double(domains[d].marker), vol});
      r.stats.region_points.push_back(p);
    }
    }
  for (const Domain& d : domains) (d.is_hole ? r.stats.num_holes : r.stats.num_regions) += 1;
  r.stats.input_vertices = plc.vertices.size();
  r.stats.input_faces = plc.faces.size();
  r.stats.switches = tetgen_switches(options, !plc.regions.empty(), plc.region_volumes);
  r.stats.check_seconds = seconds_since(t0);
  if (progress && !progress(0.1, "starting TetGen")) throw Cancelled();

  if (options.isolate) {
    const double check_so_far = seconds_since(t0);
    std::function<void()> deferred;
    if (options.check_input)
      deferred = [&] {
        const auto tc = Clock::now();
        // One thread: TetGen (one thread) runs in the child meanwhile, so on two cores each gets one; a
        // second checking thread would only take TetGen's core from it.
        const int threads = omp_get_max_threads();
        omp_set_num_threads(1);
        try {
          check_plc_geometry(plc, options.coincidence_tolerance);
        } catch (...) {
          omp_set_num_threads(threads);
          throw;
        }
        omp_set_num_threads(threads);
        r.stats.check_seconds = check_so_far + seconds_since(tc);
      };
    run_isolated(plc, r.stats.switches, options, progress, r, deferred);
  } else {
    tetgenio in, out;
    fill_tetgenio(plc, in);
    plc = Plc();
    tetgenbehavior b;
    std::vector<char> sw(r.stats.switches.begin(), r.stats.switches.end());
    sw.push_back('\0');
    if (!b.parse_commandline(sw.data())) throw MeshError("TetGen rejected the switches " + r.stats.switches);
    const auto t1 = Clock::now();
    try {
      ::tetrahedralize(&b, &in, &out);
    } catch (int code) {
      throw MeshError(tetgen_error_message(code));
    }
    r.stats.tetgen_seconds = seconds_since(t1);
    convert_in_process(out, r);
  }
  if (r.mesh.cells.empty())
    throw MeshError("TetGen produced no tetrahedra (switches " + r.stats.switches +
                    "): the domains may be open, or every region a hole");
  r.mesh.vertex_markers = boundary_vertex_markers(r.mesh.vertices.size(), r.mesh.faces, r.mesh.face_markers,
                                                  options.unmarked_boundary_vertex_marker, r.mesh.cells, r.edge_nodes);
  if (options.quality)
    r.stats.bounds = check_tet_bounds(r.mesh, options.min_dihedral_angle, options.max_radius_edge_ratio,
                                      options.keep_input_surface);
  r.stats.num_vertices = r.mesh.vertices.size();
  r.stats.num_cells = r.mesh.cells.size();
  r.stats.num_faces = r.mesh.faces.size();
  r.stats.total_seconds = seconds_since(t0);
  if (progress && !progress(1.0, "done")) throw Cancelled();
  return r;
}

}  // namespace gamer
