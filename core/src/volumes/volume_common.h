#pragma once
// Internal byte helpers of the volume readers (not installed).
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "gamer/error.h"

namespace gamer::detail {

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, 0, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff n = in.tellg();
  in.seekg(0);
  std::vector<std::uint8_t> b(std::size_t(n > 0 ? n : 0));
  if (n > 0) in.read(reinterpret_cast<char*>(b.data()), n);
  if (!in) throw FileError(path, 0, "read error");
  return b;
}

inline bool host_little() {
  const std::uint16_t x = 1;
  std::uint8_t c;
  std::memcpy(&c, &x, 1);
  return c == 1;
}

// Reads an unsigned integer of `bytes` bytes at offset (bounds-checked).
inline std::uint64_t get_uint(const std::vector<std::uint8_t>& b, std::uint64_t off, int bytes, bool big,
                              const std::string& path) {
  if (off + std::uint64_t(bytes) > b.size())
    throw FileError(path, 0, "truncated file: need byte " + std::to_string(off + bytes) + ", file has " +
                                 std::to_string(b.size()));
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) {
    const std::uint64_t byte = b[off + (big ? k : bytes - 1 - k)];
    v = (v << 8) | byte;
  }
  return v;
}

// Samples of an nx x ny x nz volume. A corrupt header can give sizes whose product wraps around in
// size_t (or dimensions that do not fit the grid's int): FileError names the dimensions instead.
inline std::size_t sample_count(std::uint64_t nx, std::uint64_t ny, std::uint64_t nz, const std::string& path) {
  const std::uint64_t limit = std::uint64_t(1) << 60;  // no volume has an exabyte of samples
  const auto fits = [&](std::uint64_t d) { return d >= 1 && d <= std::uint64_t(INT32_MAX); };
  if (!fits(nx) || !fits(ny) || !fits(nz) || nx * ny > limit || nx * ny > limit / nz)
    throw FileError(path, 0, "bad volume size " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                                 std::to_string(nz) + " (each 1 to 2^31 - 1, at most 2^60 samples)");
  return std::size_t(nx * ny * nz);
}

inline float half_to_float(std::uint16_t h) {
  const std::uint32_t s = (h >> 15) & 1, e = (h >> 10) & 0x1f, m = h & 0x3ff;
  float v;
  if (e == 0)
    v = std::ldexp(float(m), -24);
  else if (e == 31)
    v = m ? NAN : INFINITY;
  else
    v = std::ldexp(float(m | 0x400), int(e) - 25);
  return s ? -v : v;
}

// Converts n samples of type dtype starting at offset into floats.
inline void convert_samples(const std::vector<std::uint8_t>& b, std::uint64_t off, std::size_t n,
                            const std::string& dtype, bool big, std::vector<float>& out, const std::string& path) {
  int size = 0;
  if (dtype == "uint8" || dtype == "int8" || dtype == "bool") size = 1;
  else if (dtype == "uint16" || dtype == "int16" || dtype == "float16") size = 2;
  else if (dtype == "uint32" || dtype == "int32" || dtype == "float32") size = 4;
  else if (dtype == "float64") size = 8;
  else throw FileError(path, 0, "unsupported sample type '" + dtype + "'");
  // Compared without computing off + n * size, which a corrupt header can make wrap around.
  if (off > b.size() || std::uint64_t(n) > (b.size() - off) / size) {
    const bool fits = std::uint64_t(n) <= (UINT64_MAX - off) / size;
    throw FileError(path, 0, "truncated data: " + std::to_string(n) + " samples of " + dtype + " need " +
                                 (fits ? std::to_string(off + std::uint64_t(n) * size) : "more than 2^64") +
                                 " bytes, file has " + std::to_string(b.size()));
  }
  out.resize(n);
  const std::uint8_t* p = b.data() + off;
  for (std::size_t i = 0; i < n; ++i, p += size) {
    std::uint64_t u = 0;
    for (int k = 0; k < size; ++k) u = (u << 8) | p[big ? k : size - 1 - k];
    float v;
    if (dtype == "uint8" || dtype == "bool") v = float(std::uint8_t(u));
    else if (dtype == "int8") v = float(std::int8_t(std::uint8_t(u)));
    else if (dtype == "uint16") v = float(std::uint16_t(u));
    else if (dtype == "int16") v = float(std::int16_t(std::uint16_t(u)));
    else if (dtype == "float16") v = half_to_float(std::uint16_t(u));
    else if (dtype == "uint32") v = float(std::uint32_t(u));
    else if (dtype == "int32") v = float(std::int32_t(std::uint32_t(u)));
    else if (dtype == "float32") {
      const std::uint32_t w = std::uint32_t(u);
      std::memcpy(&v, &w, 4);
    } else {
      double d;
      std::memcpy(&d, &u, 8);
      v = float(d);
    }
    out[i] = v;
  }
}

}  // namespace gamer::detail
