#include "meniscus/io/pvd_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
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

std::string xml_unescape(std::string_view text) {
  static constexpr std::pair<std::string_view, char> kEntities[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    bool replaced = false;
    if (text[i] == '&') {
      for (const auto& [entity, c] : kEntities) {
        if (text.substr(i, entity.size()) == entity) {
          out += c;
          i += entity.size();
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += text[i++];
  }
  return out;
}

// Value of name="..." inside one element's text, if present.
std::optional<std::string> attribute(std::string_view element, std::string_view name) {
  for (std::size_t at = element.find(name); at != std::string_view::npos;
       at = element.find(name, at + 1)) {
    // Whole attribute name only: "file" must not match inside "profile".
    const bool starts_word = at == 0 || element[at - 1] == ' ' || element[at - 1] == '\t' ||
                             element[at - 1] == '\n' || element[at - 1] == '\r';
    std::size_t p = at + name.size();
    while (p < element.size() && (element[p] == ' ' || element[p] == '\t')) ++p;
    if (!starts_word || p >= element.size() || element[p] != '=') continue;
    ++p;
    while (p < element.size() && (element[p] == ' ' || element[p] == '\t')) ++p;
    if (p >= element.size() || (element[p] != '"' && element[p] != '\'')) return std::nullopt;
    const char quote = element[p];
    const std::size_t end = element.find(quote, p + 1);
    if (end == std::string_view::npos) return std::nullopt;
    return xml_unescape(element.substr(p + 1, end - p - 1));
  }
  return std::nullopt;
}

}  // namespace

PvdSeries::PvdSeries(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {}

void PvdSeries::add(double time, const std::string& relative_file) {
  entries_.push_back({time, relative_file});
}

void PvdSeries::drop_after(double time) {
  std::erase_if(entries_, [time](const PvdEntry& e) { return e.time > time; });
}

std::string PvdSeries::document() const {
  std::string out;
  out.reserve(256 + entries_.size() * 96);
  out +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries_) {
    // 17 digits: the time read back on resume is exactly the time written.
    fmt::format_to(std::back_inserter(out),
                   "    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                   e.time, xml_escape(e.file));
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

void PvdSeries::write() const { write_file_atomically(path_, document()); }

PvdSeries PvdSeries::read(const std::filesystem::path& pvd_path) {
  std::ifstream in(pvd_path, std::ios::binary);
  if (!in) throw IoError(pvd_path, std::generic_category().message(errno), "read");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find("type=\"Collection\"") == std::string::npos) {
    throw IoError(pvd_path, "not a VTK Collection (.pvd) file", "read");
  }

  PvdSeries series(pvd_path);
  for (std::size_t at = text.find("<DataSet"); at != std::string::npos;
       at = text.find("<DataSet", at + 1)) {
    const std::size_t end = text.find('>', at);
    if (end == std::string::npos) throw IoError(pvd_path, "unterminated DataSet element", "read");
    const std::string_view element(text.data() + at, end - at);
    const auto timestep = attribute(element, "timestep");
    const auto file = attribute(element, "file");
    if (!timestep || !file) {
      throw IoError(pvd_path, "DataSet without timestep or file attribute", "read");
    }
    double time = 0.0;
    const char* first = timestep->data();
    const char* last = first + timestep->size();
    const auto [ptr, ec] = std::from_chars(first, last, time);
    if (ec != std::errc() || ptr != last) {
      throw IoError(pvd_path, "bad timestep \"" + *timestep + "\"", "read");
    }
    series.add(time, *file);
  }
  return series;
}

}  // namespace meniscus
