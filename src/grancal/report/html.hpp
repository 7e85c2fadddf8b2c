#pragma once
// HTML building blocks of the report pages: escaping, base64 images, tables that sort, and
// the page itself (styles, the plotting library, the plot specs as JSON, one file).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace grancal::report {

std::string escape(std::string_view text);  // for element text and attribute values
std::string base64(std::string_view bytes);
// Makes text safe inside <script>: "</script" (any case) and "<!--" cannot end or confuse it.
std::string script_safe(std::string_view text);
// The same for JSON text inside <script type="application/json">: every '<' becomes \u003c.
std::string json_script_safe(std::string_view json_text);
// "data:image/png;base64,..." of a PNG file; nullopt if it cannot be read or is not a PNG.
std::optional<std::string> png_data_uri(const std::filesystem::path& file);

std::string number_text(double v, int significant = 4);  // "-" for NaN
std::string utc_now_text();                               // "2026-12-15 21:50:03 UTC"

struct Cell {
  std::string html;
  std::optional<double> sort;  // numeric sort key (else the text sorts)
  std::string css;             // class of the cell
};
Cell text_cell(std::string_view text, std::string css = "");
Cell number_cell(double v, int significant = 4);
Cell html_cell(std::string html, std::optional<double> sort = std::nullopt);

class Table {
 public:
  explicit Table(std::vector<std::string> header, std::string id = "", bool sortable = false);
  void add(std::vector<Cell> row);
  std::size_t rows() const { return rows_.size(); }
  std::string html() const;

 private:
  std::vector<std::string> header_;
  std::string id_;
  bool sortable_;
  std::vector<std::vector<Cell>> rows_;
};

// A key figure at the top of a page.
struct Card {
  std::string label, value, note;
};

class Page {
 public:
  Page(std::string title, std::string subtitle);
  // Status banner: kind is "ok", "warn" or "bad".
  void set_status(std::string kind, std::string text);
  // Reload the page from disk every `seconds` (a progress page); 0 = never.
  void set_refresh(int seconds) { refresh_s_ = seconds; }
  void add_cards(const std::vector<Card>& cards);
  void add_section(const std::string& title, const std::string& body_html, const std::string& id = "");
  // Registers a Vega-Lite spec and returns the placeholder that shows it.
  std::string plot(const std::string& id, nlohmann::json spec, const std::string& caption = "");
  std::string figure(const std::string& data_uri, const std::string& caption, const std::string& alt);
  std::string render() const;

 private:
  std::string title_, subtitle_, status_kind_, status_text_, cards_html_, body_;
  int refresh_s_ = 0;
  nlohmann::json plots_ = nlohmann::json::object();
};

}  // namespace grancal::report
