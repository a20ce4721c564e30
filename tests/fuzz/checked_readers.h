#pragma once
// Every file reader of the core by a short name, with the invariants a successful read must satisfy.
// Shared by the libFuzzer harness (fuzz_readers.cpp) and the replay of the regression files
// (tests/cpp/test_fuzz_regressions.cpp), so both hold the readers to the same contract: a read either
// succeeds with a valid result or throws gamer::FileError.
#include <stdexcept>
#include <string>
#include <vector>

namespace gamer::fuzz {

// A successful read returned something invalid (a bug in the reader, never the file's fault).
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// The names read_checked() accepts: off obj ply stl mesh vtk pdb pqr mmcif mrc tiff npy raw.
const std::vector<std::string>& reader_names();

// Reads `path` with the reader `reader` and checks the result. Lets FileError through; throws
// InvariantError when the result is invalid and std::invalid_argument for an unknown reader name.
// raw: the file starts with its RawOptions, raw_prefix_bytes of them: nx, ny, nz (int32 little-endian),
// the dtype (a byte indexing raw_dtypes(), an index past the end names an unsupported type), big-endian
// (a byte, odd = yes), and header_bytes beyond the prefix (uint64 little-endian).
void read_checked(const std::string& reader, const std::string& path);

constexpr std::size_t raw_prefix_bytes = 22;
const std::vector<std::string>& raw_dtypes();

}  // namespace gamer::fuzz
