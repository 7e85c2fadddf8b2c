#include "grancal/io/xml.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "grancal/core/error.hpp"

namespace grancal::io::xml {

const Element* Element::child(const std::string& child_name) const {
  for (const auto& c : children) {
    if (c->name == child_name) return c.get();
  }
  return nullptr;
}

std::vector<const Element*> Element::children_named(const std::string& child_name) const {
  std::vector<const Element*> out;
  for (const auto& c : children) {
    if (c->name == child_name) out.push_back(c.get());
  }
  return out;
}

std::optional<std::string> Element::attribute(const std::string& key) const {
  auto it = attributes.find(key);
  if (it == attributes.end()) return std::nullopt;
  return it->second;
}

namespace {

class Parser {
 public:
  Parser(const std::string& content, const std::string& file) : s_(content), file_(file) {}

  std::unique_ptr<Element> document() {
    skip_misc();
    if (at_end() || s_[pos_] != '<') fail("expected the root element");
    auto root = element();
    skip_misc();
    if (!at_end()) fail("unexpected content after the root element");
    return root;
  }

 private:
  const std::string& s_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int depth_ = 0;

  [[noreturn]] void fail(const std::string& what) const { throw InputError({file_, line_, 0}, "XML: " + what); }
  bool at_end() const { return pos_ >= s_.size(); }
  bool starts_with(const char* p) const { return s_.compare(pos_, std::char_traits<char>::length(p), p) == 0; }
  void advance() {
    if (s_[pos_] == '\n') ++line_;
    ++pos_;
  }
  void skip_space() {
    while (!at_end() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) advance();
  }
  void skip_until(const char* terminator) {
    while (!at_end() && !starts_with(terminator)) advance();
    if (at_end()) fail(std::string("unterminated construct, expected '") + terminator + "'");
    for (std::size_t i = 0; i < std::char_traits<char>::length(terminator); ++i) advance();
  }
  // Skips whitespace, comments and processing instructions between elements.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts_with("<?")) skip_until("?>");
      else if (starts_with("<!--")) skip_until("-->");
      else return;
    }
  }

  std::string name() {
    const std::size_t start = pos_;
    while (!at_end() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_' || s_[pos_] == '-' ||
                         s_[pos_] == ':' || s_[pos_] == '.')) {
      advance();
    }
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
  }

  std::string decode(const std::string& raw) {
    std::string out;
    out.reserve(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string::npos) fail("unterminated entity");
      const std::string ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else fail("unknown entity '&" + ent + ";'");
      i = semi;
    }
    return out;
  }

  void attributes(Element& e) {
    for (;;) {
      skip_space();
      if (at_end()) fail("unterminated tag <" + e.name + ">");
      if (s_[pos_] == '>' || s_[pos_] == '/') return;
      const std::string key = name();
      skip_space();
      if (at_end() || s_[pos_] != '=') fail("expected '=' after attribute '" + key + "'");
      advance();
      skip_space();
      if (at_end() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("expected a quoted value for '" + key + "'");
      const char quote = s_[pos_];
      advance();
      const std::size_t start = pos_;
      while (!at_end() && s_[pos_] != quote) advance();
      if (at_end()) fail("unterminated value of attribute '" + key + "'");
      e.attributes[key] = decode(s_.substr(start, pos_ - start));
      advance();
    }
  }

  std::unique_ptr<Element> element() {
    // elements nest by recursion (here and in the tree's destructor): bound it
    if (depth_ >= max_depth) fail("elements nested deeper than " + std::to_string(max_depth) + " levels");
    ++depth_;
    auto e = std::make_unique<Element>();
    e->line = line_;
    advance();  // '<'
    e->name = name();
    attributes(*e);
    if (s_[pos_] == '/') {
      advance();
      if (at_end() || s_[pos_] != '>') fail("expected '>' after '/' in <" + e->name + ">");
      advance();
      --depth_;
      return e;
    }
    advance();  // '>'
    content(*e);
    --depth_;
    return e;
  }

  void content(Element& e) {
    std::string raw;
    for (;;) {
      if (at_end()) fail("element <" + e.name + "> (line " + std::to_string(e.line) + ") is not closed");
      if (starts_with("<!--")) {
        skip_until("-->");
      } else if (starts_with("</")) {
        pos_ += 2;
        const std::string closing = name();
        if (closing != e.name) fail("</" + closing + "> closes <" + e.name + "> opened on line " + std::to_string(e.line));
        skip_space();
        if (at_end() || s_[pos_] != '>') fail("expected '>' in </" + closing + ">");
        advance();
        e.text = decode(raw);
        return;
      } else if (s_[pos_] == '<') {
        e.children.push_back(element());
      } else {
        if (raw.empty()) e.text_line = line_;
        raw += s_[pos_];
        advance();
      }
    }
  }
};

}  // namespace

std::unique_ptr<Element> parse(const std::string& content, const std::string& file) {
  return Parser(content, file).document();
}

std::unique_ptr<Element> parse_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error("'" + path + "' is a folder, not an XML (VTK) file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open '" + path + "' for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

}  // namespace grancal::io::xml
