#include "formats/nastran.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <system_error>
#include <vector>

#include "formats/deck_text_detail.h"
#include "libcore/errors.h"

namespace formats {
namespace {

using detail::DeckText;

enum class Field { blank, integer, real };

struct Value {
  Field kind = Field::blank;
  long long integer = 0;
  double real = 0;
};

// Writes one card, small field when every value fits 8 columns exactly, else
// large field. Fields are formatted into fixed buffers: a deck has millions of cards.
class CardWriter {
 public:
  explicit CardWriter(DeckText& text) : text_(text) {}

  void card(std::string_view name, std::initializer_list<Value> values) { card(name, values.begin(), values.size()); }
  void card(std::string_view name, const std::vector<Value>& values) { card(name, values.data(), values.size()); }

  void card(std::string_view name, const Value* values, std::size_t n) {
    if (n > kMaxFields) throw core::OutputError("a card of more than 16 fields: " + std::string(name));
    if (is_small_integers(values, n)) {  // the common case (CTETRA, PSOLID): no reals at all
      pad(name, 8);
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0 && i % 8 == 0) text_ << "\n+       ";
        if (values[i].kind == Field::blank) {
          text_.blanks(8);
        } else {
          char digits[24];
          const auto end = std::to_chars(digits, digits + sizeof digits, values[i].integer).ptr;
          text_.blanks(8 - static_cast<int>(end - digits))
              << std::string_view(digits, static_cast<std::size_t>(end - digits));
        }
      }
      text_ << '\n';
      return;
    }
    // Each real's shortest texts serve both widths; small field only needs to know they fit.
    for (std::size_t i = 0; i < n; ++i)
      if (values[i].kind == Field::real)
        detail::shortest_real(values[i].real, detail::RealStyle::nastran, shortest_[i]);
    bool fits_small = true;
    for (std::size_t i = 0; i < n && fits_small; ++i) fits_small = format_exact(values[i], shortest_[i], 8, fields_[i]);
    if (fits_small) {
      write_fields(name, n, 8, 8, "+");
      return;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!format(values[i], shortest_[i], 16, fields_[i])) {
        if (fields_[i].size > 16) throw core::OutputError("a value does not fit 16 columns: " + fields_[i].view());
        text_.count_rounded(1);
      }
    write_fields(std::string(name) + "*", n, 16, 4, "*");
  }

 private:
  static constexpr std::size_t kMaxFields = 16;

  struct FieldText {
    char text[detail::kRealTextRoom];
    int size = 0;
    std::string view() const { return std::string(text, static_cast<std::size_t>(size)); }
  };

  static bool is_small_integers(const Value* values, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const Value& v = values[i];
      if (v.kind == Field::real || (v.kind == Field::integer && (v.integer > 99999999 || v.integer < -9999999)))
        return false;
    }
    return true;
  }

  //! `v` in at most `width` columns into `out`; false when it does not fit exactly (out then holds
  //! the rounded text for a real, the full text for an integer).
  static bool format(const Value& v, const detail::ShortestReal& shortest, int width, FieldText& out) {
    out.size = 0;
    if (v.kind == Field::blank) return true;
    if (v.kind == Field::integer) {
      out.size = static_cast<int>(std::to_chars(out.text, out.text + sizeof out.text, v.integer).ptr - out.text);
      return out.size <= width;
    }
    bool is_exact = true;
    out.size = detail::real_text_into(v.real, shortest, width, detail::RealStyle::nastran, out.text, is_exact);
    return is_exact;
  }
  //! As format(), without the rounded text when a real does not fit exactly (false then).
  static bool format_exact(const Value& v, const detail::ShortestReal& shortest, int width, FieldText& out) {
    if (v.kind != Field::real) return format(v, shortest, width, out);
    out.size = detail::exact_real_into(shortest, width, out.text);
    return out.size >= 0;
  }

  // Fields 2-9 (8 of `width` columns) on the first line, then continuation
  // lines starting with `marker`; large field puts 4 fields per line.
  void write_fields(std::string_view name, std::size_t n, int width, std::size_t per_line, std::string_view marker) {
    pad(name, 8);
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0 && i % per_line == 0) {
        text_ << '\n';
        pad(marker, 8);
      }
      text_.blanks(width - fields_[i].size)
          << std::string_view(fields_[i].text, static_cast<std::size_t>(fields_[i].size));
    }
    text_ << '\n';
  }
  void pad(std::string_view s, int width) {
    text_ << s;
    text_.blanks(width - static_cast<int>(s.size()));
  }

  DeckText& text_;
  std::array<FieldText, kMaxFields> fields_;
  std::array<detail::ShortestReal, kMaxFields> shortest_;
};

Value integer(long long v) { return {Field::integer, v, 0}; }
Value real(double v) { return {Field::real, 0, v}; }

}  // namespace

std::string nastran_real(double value, int width, bool& is_exact) {
  return detail::real_text(value, width, detail::RealStyle::nastran, is_exact);
}

void write_nastran_deck(const core::TetMesh& mesh, const core::fem::FeModel* model, const std::string& path,
                        core::io::OutputSet& outputs, const TetWriteOptions& options) {
  if (!model) throw core::OutputError("a Nastran deck needs the mesh's FE model", {path});
  if (mesh.n_points() > 99999999 || mesh.n_tets() > 99999999)
    throw core::OutputError(
        "more than 99999999 nodes or elements do not fit "
        "Nastran's 8-column ids",
        {path});
  DeckText text(outputs.add(path).stream());
  CardWriter cards(text);
  text << "$ Nastran bulk data written by medmesh\n";
  if (!options.provenance.empty()) detail::comment_lines(text, "$ ", options.provenance);
  text << "$ units: " << core::fem::units_text(options.units) << '\n';
  bool labels_are_ids = true;
  for (const auto& r : model->regions) labels_are_ids = labels_are_ids && r.label >= 1;
  // Property per region, or per material when materials come per element.
  std::vector<long long> region_pid(model->regions.size());
  for (std::size_t i = 0; i < model->regions.size(); ++i) {
    const auto& r = model->regions[i];
    region_pid[i] = labels_are_ids ? r.label : static_cast<long long>(i) + 1;
    text << "$ region " << std::to_string(r.label) << ": " << r.element_set() << ", ";
    text.integer(static_cast<long long>(r.count)) << " elements";
    if (!model->has_element_materials()) text << ", PSOLID " << std::to_string(region_pid[i]);
    text << '\n';
  }
  text << "BEGIN BULK\n";
  const double scale = core::fem::length_scale(options.units);
  // Cards in pieces formatted side by side (detail::write_pieces), each with its own CardWriter.
  constexpr std::size_t kPerPiece = 8192;
  const std::size_t n_points = mesh.n_points();
  detail::write_pieces(
      text, (n_points + kPerPiece - 1) / kPerPiece, options.threads, [&](std::size_t k, DeckText& piece) {
        CardWriter grids(piece);
        for (std::size_t i = k * kPerPiece; i < std::min(n_points, (k + 1) * kPerPiece); ++i) {
          const core::Vec3& p = mesh.points[i];
          grids.card(
              "GRID",
              {integer(static_cast<long long>(i) + 1), {}, real(p.x * scale), real(p.y * scale), real(p.z * scale)});
        }
      });
  // The elements region by region, each after its comment line, in pieces that never span regions.
  struct Piece {
    std::size_t region, begin, end;  // model->elements[begin, end)
  };
  std::vector<Piece> pieces;
  for (std::size_t r = 0; r < model->regions.size(); ++r) {
    const auto& region = model->regions[r];
    for (std::size_t i = region.first; i < region.first + region.count; i += kPerPiece)
      pieces.push_back({r, i, std::min(i + kPerPiece, region.first + region.count)});
  }
  detail::write_pieces(text, pieces.size(), options.threads, [&](std::size_t k, DeckText& piece) {
    const Piece& p = pieces[k];
    const auto& r = model->regions[p.region];
    if (p.begin == r.first) piece << "$ " << r.element_set() << '\n';
    CardWriter elements(piece);
    std::array<Value, 12> element;  // EID, PID, 4 corners, 6 midside nodes
    for (std::size_t i = p.begin; i < p.end; ++i) {
      const auto t = static_cast<std::size_t>(model->elements[i]);
      const long long pid = model->has_element_materials() ? model->element_material[t] + 1LL : region_pid[p.region];
      std::size_t n = 0;
      element[n++] = integer(static_cast<long long>(t) + 1);
      element[n++] = integer(pid);
      for (int v : mesh.tets[t]) element[n++] = integer(v + 1LL);
      if (mesh.is_quadratic())
        for (int v : mesh.midside[t]) element[n++] = integer(v + 1LL);
      elements.card("CTETRA", element.data(), n);
    }
  });
  auto material_card = [&cards](long long id, const core::fem::Material& m) {
    std::vector<Value> fields = {integer(id), real(m.youngs_modulus), {}, real(m.poisson_ratio)};
    if (m.density > 0) fields.push_back(real(m.density));
    cards.card("MAT1", fields);
  };
  if (model->has_element_materials()) {
    for (const auto& set : model->material_sets) {
      text << "$ " << set.name << '\n';
      cards.card("PSOLID", {integer(set.material + 1LL), integer(set.material + 1LL)});
      material_card(set.material + 1LL, model->materials[set.material]);
    }
  } else if (model->has_materials()) {
    for (std::size_t ri = 0; ri < model->regions.size(); ++ri) {
      const auto& m = model->materials[model->regions[ri].material];
      text << "$ " << model->regions[ri].element_set() << ": material " << m.name << '\n';
      cards.card("PSOLID", {integer(region_pid[ri]), integer(region_pid[ri])});
      material_card(region_pid[ri], m);
    }
  } else {
    for (std::size_t ri = 0; ri < model->regions.size(); ++ri) {
      text << "$ " << model->regions[ri].element_set() << " (no material given)\n";
      cards.card("PSOLID", {integer(region_pid[ri]), integer(region_pid[ri])});
    }
  }
  text << "ENDDATA\n";
  text.flush();
  detail::warn_rounded(text.rounded(), "Nastran's 16 columns", path, options.rounded_reals);
}

}  // namespace formats
