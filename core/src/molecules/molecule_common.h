#pragma once
// Shared helpers of the molecule readers (not installed): field parsing with file:line errors and
// the record filter (model, altloc, chains, HETATM, water, hydrogens).
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>
#include <string>
#include <tuple>

#include "gamer/error.h"
#include "gamer/molecules/molecule.h"

namespace gamer::detail {

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

inline std::string upper(std::string s) {
  for (auto& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

inline double parse_double(const std::string& field, const std::string& path, std::size_t line,
                           const char* what) {
  const std::string t = trim(field);
  if (t.empty()) throw FileError(path, line, std::string("missing ") + what);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw FileError(path, line, std::string("bad ") + what + " '" + t + "'");
  return v;
}

// Integer with an optional trailing insertion code ("52A" -> 52).
inline int parse_int(const std::string& field, const std::string& path, std::size_t line, const char* what,
                     bool allow_suffix = false) {
  const std::string t = trim(field);
  if (t.empty()) throw FileError(path, line, std::string("missing ") + what);
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (end == t.c_str() || errno == ERANGE || (*end != '\0' && !(allow_suffix && std::isalpha(*end) && end[1] == 0)))
    throw FileError(path, line, std::string("bad ") + what + " '" + t + "'");
  return int(v);
}

inline std::ifstream open_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, 0, "cannot open file");
  return in;
}

// Reads the next line of a text file into `line` without a Windows '\r' and counts it in `lineno`
// (1 = the first line); false at the end of the file.
inline bool next_line(std::istream& in, std::string& line, std::size_t& lineno) {
  if (!std::getline(in, line)) return false;
  ++lineno;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

inline bool is_water(const std::string& resname) {
  return resname == "HOH" || resname == "WAT" || resname == "DOD" || resname == "H2O" || resname == "TIP3" ||
         resname == "TIP" || resname == "SOL";
}

// Decides which records to keep. Call model_start() on MODEL, model_end() on ENDMDL.
class AtomFilter {
 public:
  explicit AtomFilter(const MoleculeReadOptions& o) : o_(o) {}
  void model_start() { ++model_index_; }
  // PDB/PQR: atoms before the first MODEL record belong to model 1; MODEL records count from 1.
  bool in_model() const { return o_.model == 0 || std::max(model_index_, 1) == o_.model; }
  // mmCIF: model numbers are per atom; the o_.model-th distinct number seen is the one kept.
  bool in_model_number(int n) {
    if (o_.model == 0) return true;
    auto it = std::find(order_.begin(), order_.end(), n);
    if (it == order_.end()) {
      order_.push_back(n);
      it = order_.end() - 1;
    }
    return int(it - order_.begin()) + 1 == o_.model;
  }
  bool keep(const Atom& a, char altloc) {
    if (!a.hetatm) ++atom_records_;
    if (a.hetatm && !o_.hetatm) return skipped(skipped_hetatm_, a);
    if (is_water(a.resname) && !o_.water) return skipped(skipped_water_, a);
    if (!o_.hydrogens && (a.element == "H" || a.element == "D")) return false;
    if (!o_.chains.empty()) {
      bool found = false;
      for (const auto& c : o_.chains) found |= c == a.chain;
      if (!found) return false;
    }
    if (altloc != ' ' && altloc != '.' && altloc != '?' && !o_.all_altlocs) {
      auto key = std::make_tuple(a.chain, a.resseq, a.name);
      auto it = first_alt_.find(key);
      if (it != first_alt_.end()) return it->second == altloc;
      first_alt_.emplace(key, altloc);
    }
    return true;
  }

  // Call when the file is read. A file that has atoms, all of them in HETATM records or waters
  // that the options leave out, would give an empty molecule and only a vague "no atoms" later:
  // say which option reads them instead.
  void check_something_kept(const Molecule& mol, const std::string& path) const {
    if (!mol.atoms.empty()) return;
    if (skipped_hetatm_.count && atom_records_ == 0)
      throw FileError(path, skipped_hetatm_.first_line,
                      "no ATOM records, only " + count(skipped_hetatm_, "HETATM record") +
                          " (ligands, ions, waters), which are read only with the hetatm "
                          "option on (pygamer: hetatm=True; Blender: Import Molecule > HETATM Records)");
    if (skipped_water_.count)
      throw FileError(path, skipped_water_.first_line,
                      "every atom left is in a water (" + count(skipped_water_, "atom") +
                          " of HOH, WAT, ...), and waters are read only with the water option on "
                          "(pygamer: water=True; Blender: Import Molecule > Waters)");
  }

 private:
  struct Skipped {
    std::size_t count = 0;
    std::size_t first_line = 0;
  };
  static std::string count(const Skipped& s, const std::string& what) {
    return std::to_string(s.count) + " " + what + (s.count == 1 ? "" : "s");
  }
  static bool skipped(Skipped& s, const Atom& a) {
    if (s.count++ == 0) s.first_line = a.line;
    return false;
  }

  using Key = std::tuple<std::string, int, std::string>;
  MoleculeReadOptions o_;
  std::size_t atom_records_ = 0;  // ATOM records of the model read (HETATM ones are counted apart)
  Skipped skipped_hetatm_, skipped_water_;
  int model_index_ = 0;
  std::vector<int> order_;
  std::map<Key, char> first_alt_;
};

}  // namespace gamer::detail
