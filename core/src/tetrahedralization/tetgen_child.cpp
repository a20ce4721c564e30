// The TetGen child process: its main, the wire format of its answer, and the parent's side that
// reads it with progress, time limit and cancellation (see tetgen_child.h).
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

#include "gamer/error.h"
#include "tetrahedralization/tetgen_child.h"

#include "tetrahedralization/size_field.h"
#include "tetrahedralization/tetgen_io.h"

namespace gamer {

namespace testing {
namespace {
std::atomic<ChildFault> g_fault{ChildFault::none};
}
void set_tetgen_child_fault(ChildFault fault) { g_fault = fault; }
}  // namespace testing

namespace {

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
    run_tetgen(b, in, out, opt, size_field_sources(plc, opt));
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

}  // namespace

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
        throw MeshError("TetGen exceeded the time limit of " + round_trip_real(opt.time_limit) +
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

}  // namespace gamer
