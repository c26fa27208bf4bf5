#include "formats/fem_tables.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "formats/text_detail.h"
#include "libcore/errors.h"

namespace formats {
namespace {

using detail::trim;

std::vector<std::string> split_csv(const std::string& line, const core::Location& where) {
  std::vector<std::string> fields;
  std::string field;
  bool in_quotes = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty()) {
      in_quotes = was_quoted = true;
      field.clear();
    } else if (c == ',') {
      fields.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (in_quotes) throw core::ParseError("unterminated quoted field", where);
  fields.push_back(was_quoted ? field : trim(field));
  return fields;
}

bool parse_label(const std::string& text, int& label) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE || value < -2147483647L || value > 2147483647L) return false;
  label = static_cast<int>(value);
  return true;
}

double parse_number(const std::string& text, const std::string& what, const core::Location& where) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value))
    throw core::ParseError("bad " + what + " '" + text + "'", where);
  return value;
}

// Calls `record(fields, where)` for every data line of the table.
template <class Record>
void read_table(const std::string& path, Record record) {
  std::ifstream in(path);
  if (!in) throw core::InputError("cannot open the table", {path});
  std::string line;
  std::int64_t number = 0;
  bool is_first = true;
  while (std::getline(in, line)) {
    ++number;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    const core::Location where = core::Location::at_line(path, number);
    const std::vector<std::string> fields = split_csv(text, where);
    int label = 0;
    if (!parse_label(fields[0], label)) {
      if (is_first) {  // a header line
        is_first = false;
        continue;
      }
      throw core::ParseError("bad label '" + fields[0] + "' (expected an integer)", where);
    }
    is_first = false;
    record(label, fields, where);
  }
  if (in.bad()) throw core::InputError("cannot read the table", {path});
}

}  // namespace

std::map<int, std::string> read_region_names_csv(const std::string& path) {
  std::map<int, std::string> names;
  read_table(path, [&names](int label, const std::vector<std::string>& fields, const core::Location& where) {
    if (fields.size() != 2)
      throw core::ParseError("expected 'label,name', got " + std::to_string(fields.size()) + " fields", where);
    if (fields[1].empty()) throw core::ParseError("empty name for label " + std::to_string(label), where);
    if (!names.emplace(label, fields[1]).second)
      throw core::ParseError("label " + std::to_string(label) + " named twice", where);
  });
  return names;
}

std::map<int, core::fem::Material> read_materials_csv(const std::string& path) {
  std::map<int, core::fem::Material> materials;
  read_table(path, [&materials](int label, const std::vector<std::string>& fields, const core::Location& where) {
    if (fields.size() != 4 && fields.size() != 5)
      throw core::ParseError("expected 'label,name,E,nu,density', got " + std::to_string(fields.size()) + " fields",
                             where);
    core::fem::Material m;
    m.name = fields[1];
    m.youngs_modulus = parse_number(fields[2], "young's modulus", where);
    m.poisson_ratio = parse_number(fields[3], "poisson's ratio", where);
    if (fields.size() == 5 && !fields[4].empty()) m.density = parse_number(fields[4], "density", where);
    try {
      core::fem::check_material(m, "label " + std::to_string(label));
    } catch (const core::UsageError& e) {
      throw core::ParseError(e.what(), where);  // a value of the input table: bad input, not usage
    }
    if (!materials.emplace(label, m).second)
      throw core::ParseError("label " + std::to_string(label) + " has two materials", where);
  });
  return materials;
}

}  // namespace formats
