#include "formats/meshview_page.h"

#include <string_view>

#include "libcore/errors.h"
#include "libcore/io/atomic_output.h"
#include "libcore/view/base64.h"

namespace formats {

namespace {

const std::string& asset(std::string_view name) {
  const std::string* text = embedded_asset(name);
  if (!text) throw core::OutputError("the viewer asset " + std::string(name) + " is missing from this build");
  return *text;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON inside <script>: "</" would end the element early; "<\/" means the same
// to JSON.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += '\\';
  }
  return out;
}

// A comment may not hold "--".
std::string comment_safe(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += c;
  }
  return out;
}

// Replaces the first "@KEY@" of the template; the template is ours, so a
// missing key is a build bug.
void emit_until(std::ostream& out, const std::string& page, std::size_t& at, const std::string& key) {
  const std::size_t pos = page.find("@" + key + "@", at);
  if (pos == std::string::npos) throw core::OutputError("page template has no @" + key + "@");
  out.write(page.data() + at, static_cast<std::streamsize>(pos - at));
  at = pos + key.size() + 2;
}

}  // namespace

void write_meshview_page(const core::ViewScene& scene, const PageOptions& options, std::ostream& out) {
  const std::string& page = asset("page.html");
  std::size_t at = 0;
  emit_until(out, page, at, "PROVENANCE");
  out << comment_safe(options.provenance);
  emit_until(out, page, at, "TITLE");
  out << html_escaped(options.title);
  emit_until(out, page, at, "CSS");
  out << asset("meshview.css");
  emit_until(out, page, at, "HEADER");
  out << html_escaped(options.title);
  emit_until(out, page, at, "DATA");
  nlohmann::json description = scene.description();
  description["title"] = options.title;
  description["initial"] = options.initial;
  out << "<script type=\"application/json\" id=\"meshview-description\">" << script_safe(description.dump())
      << "</script>\n";
  // Every array before the scripts. (Arrays placed after them, for the boundary to be drawn while
  // the interior is still read, made Chromium read the rest ten times slower: it then parses in
  // small slices between frames. bench/meshview measured both.) Deferred arrays are decoded by the
  // page only when a clip or threshold needs them.
  const auto& arrays = scene.arrays();
  auto emit_arrays = [&](bool deferred) {
    for (std::size_t i = 0; i < arrays.size(); ++i) {
      if (arrays[i].is_deferred != deferred) continue;
      out << "<script type=\"application/octet-stream\" id=\"meshview-array-" << i << "\" data-type=\""
          << core::name_of(arrays[i].type) << "\" data-count=\"" << arrays[i].count << "\""
          << (arrays[i].encoding.empty() ? std::string() : " data-encoding=\"" + arrays[i].encoding + "\"") << ">"
          << core::base64_encode(arrays[i].bytes.data(), arrays[i].bytes.size()) << "</script>\n";
    }
  };
  emit_arrays(false);
  emit_arrays(true);
  emit_until(out, page, at, "SCRIPTS");
  for (const char* name : {"three.js", "OrbitControls.js", "meshview.js"})
    out << "<script>\n" << asset(name) << "\n</script>\n";
  out.write(page.data() + at, static_cast<std::streamsize>(page.size() - at));
  if (!out) throw core::OutputError("cannot write the page");
}

void write_meshview_page_file(const core::ViewScene& scene, const PageOptions& options, const std::string& path) {
  core::io::AtomicOutput output(path);
  write_meshview_page(scene, options, output.stream());
  output.commit();
}

}  // namespace formats
