#include "formats/inp_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <string_view>
#include <unordered_map>

#include "formats/text_detail.h"
#include "libcore/errors.h"
#include "libcore/io/log.h"

namespace formats {
namespace {

constexpr int max_include_depth = 16;

// The comma-separated fields of a line, trimmed; a trailing comma gives no
// empty last field.
std::vector<std::string_view> fields_of(std::string_view line, bool& ends_with_comma) {
  std::vector<std::string_view> fields;
  line = detail::trim_view(line);
  ends_with_comma = !line.empty() && line.back() == ',';
  if (ends_with_comma) line.remove_suffix(1);
  while (true) {
    const auto comma = line.find(',');
    fields.push_back(detail::trim_view(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return fields;
}

struct Keyword {
  std::string name;                           // upper case, inner blanks removed ("SOLIDSECTION")
  std::map<std::string, std::string> params;  // upper-case keys; values as written
  bool has(const std::string& key) const { return params.count(key) != 0; }
  std::string get(const std::string& key) const {
    const auto it = params.find(key);
    return it == params.end() ? std::string() : it->second;
  }
};

Keyword parse_keyword(std::string_view line) {
  bool unused = false;
  const std::vector<std::string_view> fields = fields_of(line.substr(1), unused);
  Keyword k;
  for (const char c : detail::uppercase(fields[0]))
    if (c != ' ' && c != '\t') k.name += c;
  for (std::size_t i = 1; i < fields.size(); ++i) {
    const auto eq = fields[i].find('=');
    const std::string key = detail::uppercase(detail::trim_view(fields[i].substr(0, eq)));
    std::string value =
        eq == std::string_view::npos ? std::string() : std::string(detail::trim_view(fields[i].substr(eq + 1)));
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    if (!key.empty()) k.params[key] = value;
  }
  return k;
}

// Nodes per element of the tet types we read: C3D4 and C3D10 and their hybrid
// (H), modified (M), incompatible (I) and coupled temperature (T) variants; 0
// for any other type.
int tet_nodes_of(const std::string& type) {
  const std::string t = detail::uppercase(type);
  auto is_variant = [&](const std::string& base) {
    if (t.compare(0, base.size(), base) != 0) return false;
    return t.find_first_not_of("HMIT", base.size()) == std::string::npos;
  };
  if (is_variant("C3D10")) return 10;
  if (is_variant("C3D4")) return 4;
  return 0;
}

struct Element {
  std::int64_t id = 0;
  int n_nodes = 4;
  std::array<std::int64_t, 10> nodes{};
};

struct ElementSet {
  std::string name;  // as first written
  std::vector<std::int64_t> ids;
};

class InpParser {
 public:
  void read_file(const std::string& path, int depth) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::InputError("cannot open the deck", {path});
    std::string line;
    std::int64_t number = 0;
    block_ = Block::none;
    while (std::getline(in, line)) {
      ++number;
      where_ = core::Location::at_line(path, number);
      const std::string_view text = detail::trim_view(line);
      if (text.empty() || text.compare(0, 2, "**") == 0) continue;
      if (text.front() == '*') {
        finish_element();
        keyword(parse_keyword(text), path, depth);
      } else {
        data(text);
      }
    }
    if (in.bad()) throw core::InputError("cannot read the deck", {path});
    where_ = core::Location::at_line(path, number);
    finish_element();
    block_ = Block::none;
  }

  core::TetMesh mesh(std::vector<InpRegion>* regions);

 private:
  enum class Block { none, node, element, elset, skipped_element };

  [[noreturn]] void fail(const std::string& what) const { throw core::ParseError(what, where_); }

  std::int64_t integer(std::string_view s, const char* what) const {
    std::int64_t v = 0;
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (error != std::errc() || end != s.data() + s.size())
      fail("expected an integer " + std::string(what) + ", got '" + std::string(s) + "'");
    return v;
  }
  double real(std::string_view s) const {
    double v = 0;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (error != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
      fail("expected a finite coordinate, got '" + std::string(s) + "'");
    return v;
  }

  void keyword(const Keyword& k, const std::string& path, int depth) {
    block_ = Block::none;
    if (k.name == "NODE") {
      block_ = Block::node;
    } else if (k.name == "ELEMENT") {
      element_nodes_ = tet_nodes_of(k.get("TYPE"));
      if (element_nodes_ == 0) {
        ++skipped_[detail::uppercase(k.get("TYPE"))];
        block_ = Block::skipped_element;
        return;
      }
      block_ = Block::element;
      element_set_ = k.has("ELSET") ? &set_named(k.get("ELSET")) : nullptr;
      if (element_set_) note_first(element_elsets_, element_set_->name);
    } else if (k.name == "ELSET") {
      if (!k.has("ELSET")) fail("*ELSET without ELSET=");
      block_ = Block::elset;
      current_set_ = &set_named(k.get("ELSET"));
      is_generate_ = k.has("GENERATE");
    } else if (k.name == "SOLIDSECTION") {
      if (k.has("ELSET")) note_first(section_elsets_, set_named(k.get("ELSET")).name);
    } else if (k.name == "PART") {
      if (++parts_ > 1)
        fail(
            "more than one *PART: node and element ids of parts may repeat, "
            "so this deck is not one mesh");
    } else if (k.name == "INCLUDE") {
      if (depth + 1 >= max_include_depth) fail("*INCLUDE nested deeper than " + std::to_string(max_include_depth));
      std::string input = k.get("INPUT");
      if (input.empty()) fail("*INCLUDE without INPUT=");
      const auto slash = path.find_last_of('/');
      if (input.front() != '/' && slash != std::string::npos) input = path.substr(0, slash + 1) + input;
      const core::Location here = where_;
      read_file(input, depth + 1);
      where_ = here;
    }
  }

  void data(std::string_view text) {
    bool continues = false;
    const std::vector<std::string_view> f = fields_of(text, continues);
    switch (block_) {
      case Block::node: {
        if (f.size() < 4) fail("expected node id, x, y, z");
        const std::int64_t id = integer(f[0], "node id");
        if (!node_index_.emplace(id, points_.size()).second) fail("node " + std::to_string(id) + " defined twice");
        points_.push_back({real(f[1]), real(f[2]), real(f[3])});
        break;
      }
      case Block::element:
        for (const std::string_view field : f) {
          if (field.empty()) fail("empty field in element data");
          pending_.push_back(integer(field, "in element data"));
        }
        if (pending_.size() > static_cast<std::size_t>(element_nodes_) + 1)
          fail("element has more than " + std::to_string(element_nodes_) + " nodes");
        if (pending_.size() == static_cast<std::size_t>(element_nodes_) + 1) finish_element();
        break;
      case Block::elset:
        elset_data(f);
        break;
      default:
        break;
    }
  }

  // An element is complete when it has its id and all its nodes, on one line or
  // continued.
  void finish_element() {
    if (pending_.empty()) return;
    if (pending_.size() != static_cast<std::size_t>(element_nodes_) + 1)
      fail("element " + std::to_string(pending_[0]) + " has " + std::to_string(pending_.size() - 1) +
           " nodes, expected " + std::to_string(element_nodes_));
    Element e;
    e.id = pending_[0];
    e.n_nodes = element_nodes_;
    std::copy(pending_.begin() + 1, pending_.end(), e.nodes.begin());
    pending_.clear();
    if (!elements_.empty() && elements_.front().n_nodes != e.n_nodes)
      fail("element " + std::to_string(e.id) + " mixes 4- and 10-node tetrahedra in one mesh");
    if (!element_index_.emplace(e.id, elements_.size()).second)
      fail("element " + std::to_string(e.id) + " defined twice");
    if (files_.empty() || files_.back() != where_.path) files_.push_back(where_.path);
    element_where_.emplace_back(files_.size() - 1, where_.line);
    elements_.push_back(e);
    if (element_set_) element_set_->ids.push_back(e.id);
  }

  void elset_data(const std::vector<std::string_view>& f) {
    if (is_generate_) {
      if (f.size() < 2 || f.size() > 3) fail("expected first, last[, step] for GENERATE");
      const std::int64_t first = integer(f[0], "first"), last = integer(f[1], "last");
      const std::int64_t step = f.size() == 3 ? integer(f[2], "step") : 1;
      if (step <= 0 || last < first || (last - first) / step > 100000000) fail("bad GENERATE range");
      for (std::int64_t id = first; id <= last; id += step) current_set_->ids.push_back(id);
      return;
    }
    for (const std::string_view field : f) {
      if (field.empty()) continue;
      if ((field.front() >= '0' && field.front() <= '9') || field.front() == '-') {
        current_set_->ids.push_back(integer(field, "element id"));
        continue;
      }
      const auto it = sets_.find(detail::uppercase(field));
      if (it == sets_.end()) fail("unknown element set '" + std::string(field) + "'");
      const std::vector<std::int64_t> members = it->second.ids;  // a copy: the set may be this one
      current_set_->ids.insert(current_set_->ids.end(), members.begin(), members.end());
    }
  }

  ElementSet& set_named(const std::string& name) {
    if (name.empty()) fail("empty set name");
    auto [it, is_new] = sets_.try_emplace(detail::uppercase(name));
    if (is_new) {
      it->second.name = name;
      set_order_.push_back(it->first);
    }
    return it->second;
  }
  static void note_first(std::vector<std::string>& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  }

  std::vector<core::Vec3> points_;
  std::unordered_map<std::int64_t, std::size_t> node_index_, element_index_;
  std::vector<Element> elements_;
  std::vector<std::string> files_;                                   // the deck and its includes, for errors
  std::vector<std::pair<std::size_t, std::int64_t>> element_where_;  // file and line of each element
  std::map<std::string, ElementSet> sets_;                           // by upper-case name
  std::vector<std::string> set_order_, element_elsets_, section_elsets_;
  std::map<std::string, std::size_t> skipped_;
  Block block_ = Block::none;
  int element_nodes_ = 4, parts_ = 0;
  std::vector<std::int64_t> pending_;
  ElementSet* element_set_ = nullptr;
  ElementSet* current_set_ = nullptr;
  bool is_generate_ = false;
  core::Location where_;
};

// The region sets: TISSUE_<name> sets, else the solid sections' sets, else the
// *ELEMENT ELSETs.
std::vector<std::pair<int, const ElementSet*>> region_sets(const std::map<std::string, ElementSet>& sets,
                                                           const std::vector<std::string>& set_order,
                                                           const std::vector<std::string>& sections,
                                                           const std::vector<std::string>& element_elsets) {
  std::vector<std::pair<int, const ElementSet*>> chosen;
  int next = 1;
  for (const std::string& key : set_order) {
    if (key.compare(0, 7, "TISSUE_") != 0) continue;
    const ElementSet& set = sets.at(key);
    const std::string suffix = set.name.substr(7);
    int number = 0;
    const auto [end, error] = std::from_chars(suffix.data(), suffix.data() + suffix.size(), number);
    const bool is_number = error == std::errc() && end == suffix.data() + suffix.size() && !suffix.empty();
    chosen.emplace_back(is_number ? number : next++, &set);
  }
  if (!chosen.empty()) return chosen;
  for (const auto* list : {&sections, &element_elsets}) {
    for (std::size_t i = 0; i < list->size(); ++i)
      chosen.emplace_back(static_cast<int>(i + 1), &sets.at(detail::uppercase((*list)[i])));
    if (!chosen.empty()) return chosen;
  }
  return chosen;
}

}  // namespace

core::TetMesh InpParser::mesh(std::vector<InpRegion>* regions) {
  core::TetMesh mesh;
  mesh.points = std::move(points_);
  const bool is_quadratic = !elements_.empty() && elements_.front().n_nodes == 10;
  mesh.tets.reserve(elements_.size());
  if (is_quadratic) mesh.midside.reserve(elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const Element& element = elements_[e];
    std::array<int, 10> index{};
    for (int k = 0; k < element.n_nodes; ++k) {
      const auto it = node_index_.find(element.nodes[static_cast<std::size_t>(k)]);
      if (it == node_index_.end())
        throw core::ParseError("element " + std::to_string(element.id) + " names node " +
                                   std::to_string(element.nodes[static_cast<std::size_t>(k)]) +
                                   ", which is not defined",
                               core::Location::at_line(files_[element_where_[e].first], element_where_[e].second));
      index[static_cast<std::size_t>(k)] = static_cast<int>(it->second);
    }
    mesh.tets.push_back({index[0], index[1], index[2], index[3]});
    if (is_quadratic) mesh.midside.push_back({index[4], index[5], index[6], index[7], index[8], index[9]});
  }
  const auto chosen = region_sets(sets_, set_order_, section_elsets_, element_elsets_);
  if (!chosen.empty()) {
    mesh.n_tet_attributes = 1;
    mesh.tet_attributes.assign(mesh.tets.size(), 0.0);
    std::vector<char> is_assigned(mesh.tets.size(), 0);
    for (const auto& [region, set] : chosen) {
      if (regions) regions->push_back({region, set->name});
      // TISSUE_<name> sets name their regions (tet2fem writes them so); other sets by themselves.
      const bool is_tissue = detail::uppercase(set->name).compare(0, 7, "TISSUE_") == 0;
      mesh.region_names[region] = is_tissue ? set->name.substr(7) : set->name;
      for (const std::int64_t id : set->ids) {
        const auto it = element_index_.find(id);
        // Sets may name elements of other types (skipped) or ids of other
        // parts: not tets of ours.
        if (it == element_index_.end() || is_assigned[it->second]) continue;
        is_assigned[it->second] = 1;
        mesh.tet_attributes[it->second] = region;
      }
    }
  }
  if (!skipped_.empty()) {
    std::string list;
    for (const auto& [type, count] : skipped_)
      list += (list.empty() ? "" : ", ") + std::to_string(count) + " *ELEMENT block" + (count == 1 ? "" : "s") +
              " of type " + type;
    core::log::warn("skipped elements that are not C3D4/C3D10 tetrahedra (" + list + ") in " + where_.path);
  }
  return mesh;
}

core::TetMesh read_inp_file(const std::string& path, std::vector<InpRegion>* regions) {
  InpParser parser;
  parser.read_file(path, 0);
  return parser.mesh(regions);
}

}  // namespace formats
