#pragma once
// A deliberately small XML reader, enough for the VTK files grancal writes (.vtp, .pvd):
// elements, attributes in double or single quotes, text, comments, the <?xml ?> prolog.
// No DTDs, namespaces or CDATA. Every element remembers the line it starts on so that
// callers can report errors as file:line.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace grancal::io::xml {

// Deepest element nesting parse() accepts (VTK files nest 5 levels); deeper is refused as
// malformed rather than recursing without bound.
inline constexpr int max_depth = 64;

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside this element (entities decoded)
  int line = 0;      // 1-based line of the opening tag
  int text_line = 0;  // line where the text starts
  std::vector<std::unique_ptr<Element>> children;

  const Element* child(const std::string& child_name) const;  // first child of that name, or nullptr
  std::vector<const Element*> children_named(const std::string& child_name) const;
  std::optional<std::string> attribute(const std::string& key) const;
};

// Parses a whole document; throws grancal::InputError(file, line) on malformed XML
// (including nesting deeper than max_depth).
std::unique_ptr<Element> parse(const std::string& content, const std::string& file);
// Reads and parses a file; throws grancal::Error if it cannot be opened.
std::unique_ptr<Element> parse_file(const std::string& path);

}  // namespace grancal::io::xml
