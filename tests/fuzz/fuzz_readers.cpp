// libFuzzer harness for the molecule and volume readers (the surface readers, with their write -> read
// round trips, are fuzz_io.cpp). The environment variable GAMER_FUZZ_READER names the reader (pdb, pqr,
// mmcif, mrc, tiff, npy, raw; any name of checked_readers.h works); each input is that reader's file.
// A reader may only succeed with a valid result or throw gamer::FileError: anything else escapes and
// libFuzzer reports it. The readers take paths, so each input goes to an in-memory file (memfd).
// Build and run: tests/fuzz/run_readers.sh
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "checked_readers.h"
#include "gamer/error.h"

namespace {

struct Input {
  std::string reader;
  int fd = -1;
  std::string path;
};

const Input& input() {
  static const Input in = [] {
    Input i;
    const char* r = std::getenv("GAMER_FUZZ_READER");
    i.reader = r ? r : "";
    bool known = false;
    for (const auto& n : gamer::fuzz::reader_names()) known |= n == i.reader;
    if (!known) {
      std::fprintf(stderr, "fuzz_readers: set GAMER_FUZZ_READER to one of:");
      for (const auto& n : gamer::fuzz::reader_names()) std::fprintf(stderr, " %s", n.c_str());
      std::fprintf(stderr, "\n");
      std::exit(2);
    }
    i.fd = memfd_create("gamer_fuzz_input", 0);
    if (i.fd < 0) {
      std::perror("memfd_create");
      std::exit(2);
    }
    i.path = "/proc/self/fd/" + std::to_string(i.fd);
    return i;
  }();
  return in;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Input& in = input();
  if (ftruncate(in.fd, 0) != 0 || pwrite(in.fd, data, size, 0) != ssize_t(size)) std::abort();
  try {
    gamer::fuzz::read_checked(in.reader, in.path);
  } catch (const gamer::FileError&) {
  }
  return 0;
}
