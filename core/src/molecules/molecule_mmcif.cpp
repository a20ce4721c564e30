// mmCIF reader: the atom_site loop (PDBx/mmCIF dictionary; CIF 1.1 token syntax: quoted strings,
// semicolon text fields, '#' comments, '.' and '?' for absent values).
#include <map>
#include <vector>

#include "gamer/molecules/molecule.h"
#include "molecules/molecule_common.h"

namespace gamer {

namespace {
struct Token {
  std::string text;
  std::size_t line;
  bool quoted;
};

std::vector<Token> tokenize(std::istream& in, const std::string& path) {
  std::vector<Token> out;
  std::string line;
  std::size_t lineno = 0;
  while (detail::next_line(in, line, lineno)) {
    if (!line.empty() && line[0] == ';') {  // text field up to a line starting with ';'
      const std::size_t start = lineno;
      std::string text = line.substr(1);
      bool closed = false;
      while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line[0] == ';') {
          closed = true;
          break;
        }
        text += "\n" + line;
      }
      if (!closed) throw FileError(path, start, "unterminated ';' text field");
      out.push_back({text, start, true});
      continue;
    }
    std::size_t i = 0;
    while (i < line.size()) {
      const char c = line[i];
      if (c == ' ' || c == '\t') {
        ++i;
        continue;
      }
      if (c == '#') break;
      if (c == '\'' || c == '"') {
        // Closing quote: the same quote followed by whitespace or end of line.
        std::size_t j = i + 1;
        while (j < line.size() && !(line[j] == c && (j + 1 == line.size() || line[j + 1] == ' ' || line[j + 1] == '\t'))) ++j;
        if (j >= line.size()) throw FileError(path, lineno, std::string("unterminated ") + c + " quote");
        out.push_back({line.substr(i + 1, j - i - 1), lineno, true});
        i = j + 1;
        continue;
      }
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      out.push_back({line.substr(i, j - i), lineno, false});
      i = j;
    }
  }
  return out;
}
}  // namespace

Molecule read_mmcif(const std::string& path, const MoleculeReadOptions& options) {
  using namespace detail;
  auto in = open_text(path);
  const auto tok = tokenize(in, path);
  Molecule mol;
  mol.path = path;
  mol.format = "cif";
  AtomFilter filter(options);
  bool found = false;
  for (std::size_t i = 0; i < tok.size(); ++i) {
    if (tok[i].quoted || upper(tok[i].text) != "LOOP_") continue;
    std::vector<std::string> tags;
    std::size_t j = i + 1;
    while (j < tok.size() && !tok[j].quoted && !tok[j].text.empty() && tok[j].text[0] == '_') tags.push_back(tok[j++].text);
    if (tags.empty() || tags[0].rfind("_atom_site.", 0) != 0) continue;
    found = true;
    std::map<std::string, int> col;
    for (std::size_t k = 0; k < tags.size(); ++k) {
      if (tags[k].rfind("_atom_site.", 0) != 0)  // a loop holds one category
        throw FileError(path, tok[i + 1 + k].line, "atom_site loop has the tag " + tags[k] + " of another category");
      col[tags[k].substr(11)] = int(k);
    }
    auto need = [&](const char* name) {
      auto it = col.find(name);
      if (it == col.end())
        throw FileError(path, tok[i].line, std::string("atom_site loop has no _atom_site.") + name);
      return it->second;
    };
    auto opt = [&](std::initializer_list<const char*> names) {
      for (auto n : names) {
        auto it = col.find(n);
        if (it != col.end()) return it->second;
      }
      return -1;
    };
    const int cx = need("Cartn_x"), cy = need("Cartn_y"), cz = need("Cartn_z");
    const int cgroup = opt({"group_PDB"}), ctype = opt({"type_symbol"}),
              cname = opt({"auth_atom_id", "label_atom_id"}), calt = opt({"label_alt_id"}),
              cres = opt({"auth_comp_id", "label_comp_id"}), cchain = opt({"auth_asym_id", "label_asym_id"}),
              cseq = opt({"auth_seq_id", "label_seq_id"}), cocc = opt({"occupancy"}),
              cmodel = opt({"pdbx_PDB_model_num"}), cid = opt({"id"}), ccharge = opt({"pdbx_formal_charge"});
    if (cname < 0) throw FileError(path, tok[i].line, "atom_site loop has no atom names (auth_atom_id/label_atom_id)");
    const std::size_t n = tags.size();
    std::size_t k = j;
    for (; k + n <= tok.size(); k += n) {
      const Token& first = tok[k];
      if (!first.quoted && (upper(first.text) == "LOOP_" || first.text[0] == '_' || upper(first.text).rfind("DATA_", 0) == 0))
        break;
      auto val = [&](int c) -> std::string {
        if (c < 0) return "";
        const Token& t = tok[k + c];
        if (!t.quoted && (t.text == "." || t.text == "?")) return "";
        return t.text;
      };
      // A row must lie on consecutive lines starting at its first token; a short row shows as a
      // keyword or tag inside it.
      for (std::size_t q = 1; q < n; ++q)
        if (!tok[k + q].quoted && (tok[k + q].text[0] == '_' || upper(tok[k + q].text) == "LOOP_"))
          throw FileError(path, tok[k + q].line, "atom_site row has " + std::to_string(q) + " values, expected " +
                                                     std::to_string(n));
      const std::size_t line = first.line;
      Atom a;
      a.line = line;
      const std::string group = upper(val(cgroup));
      a.hetatm = group == "HETATM";
      a.name = val(cname);
      if (a.name.empty()) throw FileError(path, tok[k + cname].line, "atom_site row has no atom name ('.' or '?')");
      a.resname = val(cres);
      a.chain = val(cchain);
      const std::string seq = val(cseq);
      a.resseq = seq.empty() ? 0 : parse_int(seq, path, line, "atom_site seq_id");
      a.position = Vec3(parse_double(val(cx), path, tok[k + cx].line, "atom_site Cartn_x"),
                        parse_double(val(cy), path, tok[k + cy].line, "atom_site Cartn_y"),
                        parse_double(val(cz), path, tok[k + cz].line, "atom_site Cartn_z"));
      const std::string occ = val(cocc);
      if (!occ.empty()) a.occupancy = parse_double(occ, path, line, "atom_site occupancy");
      const std::string chg = val(ccharge);
      if (!chg.empty()) a.charge = parse_double(chg, path, line, "atom_site pdbx_formal_charge");
      const std::string id = val(cid);
      a.serial = id.empty() ? 0 : std::atoi(id.c_str());
      a.element = upper(val(ctype));
      if (a.element.empty()) a.element = element_from_atom_name(a.name, a.resname, false);
      if (a.element.empty()) throw FileError(path, line, "cannot tell the element of atom '" + a.name + "'");
      const std::string model = val(cmodel);
      const int m = model.empty() ? 1 : parse_int(model, path, line, "atom_site pdbx_PDB_model_num");
      if (!filter.in_model_number(m)) continue;
      const std::string alt = val(calt);
      if (filter.keep(a, alt.empty() ? ' ' : alt[0])) mol.atoms.push_back(std::move(a));
    }
    if (k < tok.size() && k + n > tok.size()) {
      bool stop = !tok[k].quoted && (upper(tok[k].text) == "LOOP_" || tok[k].text[0] == '_');
      if (!stop)
        throw FileError(path, tok[k].line, "atom_site loop ends with an incomplete row (" +
                                               std::to_string(tok.size() - k) + " of " + std::to_string(n) + " values)");
    }
    break;
  }
  if (!found) throw FileError(path, 0, "no atom_site loop (loop_ with _atom_site.* tags)");
  filter.check_something_kept(mol, path);
  return mol;
}

}  // namespace gamer
