#include "grancal/report/html.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "grancal/report/assets.hpp"

namespace grancal::report {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16 |
                   static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
                   static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 2]));
    out += {table[n >> 18], table[(n >> 12) & 63], table[(n >> 6) & 63], table[n & 63]};
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    auto n = static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 16;
    if (rest == 2) n |= static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += table[n >> 18];
    out += table[(n >> 12) & 63];
    out += rest == 2 ? table[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string script_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size()) {
      const bool closes = text[i + 1] == '/' && i + 8 <= text.size() &&
                          [&] {
                            static constexpr std::string_view tag = "script";
                            for (std::size_t k = 0; k < tag.size(); ++k)
                              if (std::tolower(static_cast<unsigned char>(text[i + 2 + k])) != tag[k]) return false;
                            return true;
                          }();
      if (closes || text.substr(i, 4) == "<!--") {
        out += "\\x3c";  // the same character inside a JavaScript string or regular expression
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

std::string json_script_safe(std::string_view json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (char c : json_text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);  // '<' only occurs inside strings
  return out;
}

std::optional<std::string> png_data_uri(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return std::nullopt;
  return "data:image/png;base64," + base64(bytes);
}

std::string utc_now_text() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string number_text(double v, int significant) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.{}g}", v, significant);
}

Cell text_cell(std::string_view text, std::string css) { return {escape(text), std::nullopt, std::move(css)}; }
Cell number_cell(double v, int significant) {
  return {number_text(v, significant), std::isfinite(v) ? std::optional<double>(v) : std::nullopt, "num"};
}
Cell html_cell(std::string html, std::optional<double> sort) { return {std::move(html), sort, ""}; }

Table::Table(std::vector<std::string> header, std::string id, bool sortable)
    : header_(std::move(header)), id_(std::move(id)), sortable_(sortable) {}

void Table::add(std::vector<Cell> row) { rows_.push_back(std::move(row)); }

std::string Table::html() const {
  std::string out = "<div class=\"table-wrap\"><table";
  if (!id_.empty()) out += " id=\"" + escape(id_) + "\"";
  if (sortable_) out += " class=\"sortable\"";
  out += "><thead><tr>";
  for (std::size_t k = 0; k < header_.size(); ++k) {
    const bool numeric = !rows_.empty() && k < rows_.front().size() && rows_.front()[k].css == "num";  // aligned like its numbers
    const std::string& h = header_[k];
    out += numeric ? "<th class=\"num\">" : "<th>";
    out += sortable_ ? "<button type=\"button\">" + escape(h) + "</button></th>" : escape(h) + "</th>";
  }
  out += "</tr></thead><tbody>\n";
  for (const auto& row : rows_) {
    out += "<tr>";
    for (const Cell& c : row) {
      out += "<td";
      if (!c.css.empty()) out += " class=\"" + escape(c.css) + "\"";
      if (c.sort) out += fmt::format(" data-sort=\"{:.17g}\"", *c.sort);
      out += ">" + c.html + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

Page::Page(std::string title, std::string subtitle) : title_(std::move(title)), subtitle_(std::move(subtitle)) {}

void Page::set_status(std::string kind, std::string text) {
  status_kind_ = std::move(kind);
  status_text_ = std::move(text);
}

void Page::add_cards(const std::vector<Card>& cards) {
  cards_html_ += "<div class=\"cards\">";
  for (const Card& c : cards)
    cards_html_ += "<div class=\"card\"><div class=\"label\">" + escape(c.label) + "</div><div class=\"value\">" +
                   escape(c.value) + "</div>" + (c.note.empty() ? "" : "<div class=\"note\">" + escape(c.note) + "</div>") +
                   "</div>";
  cards_html_ += "</div>\n";
}

void Page::add_section(const std::string& title, const std::string& body_html, const std::string& id) {
  body_ += "<section" + (id.empty() ? std::string() : " id=\"" + escape(id) + "\"") + "><h2>" + escape(title) + "</h2>\n" +
           body_html + "</section>\n";
}

std::string Page::plot(const std::string& id, nlohmann::json spec, const std::string& caption) {
  plots_[id] = std::move(spec);
  std::string out = "<figure class=\"plot\"><div class=\"vega\" id=\"plot-" + escape(id) + "\" data-plot=\"" + escape(id) + "\">";
  if (!plot_library().available)
    out += "<p class=\"missing\">plot not available: this grancal was built without the plotting library "
           "(run scripts/assets.sh, then rebuild)</p>";
  out += "</div>";
  if (!caption.empty()) out += "<figcaption>" + caption + "</figcaption>";
  return out + "</figure>\n";
}

std::string Page::figure(const std::string& data_uri, const std::string& caption, const std::string& alt) {
  return "<figure class=\"image\"><img src=\"" + data_uri + "\" alt=\"" + escape(alt) + "\"><figcaption>" + caption +
         "</figcaption></figure>\n";
}

namespace {

constexpr const char* kStyle = R"css(
:root { --ink: #1d2733; --muted: #5b6878; --line: #d8dee6; --bg: #f5f7fa; --ok: #1f7a4d; --warn: #9a6700; --bad: #b42318; --accent: #2563eb; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: var(--ink); background: var(--bg); }
header { background: #16212e; color: #fff; padding: 18px 32px 16px; }
header h1 { margin: 0; font-size: 24px; font-weight: 600; }
header .sub { color: #b8c4d2; margin-top: 4px; font-size: 14px; }
main { max-width: 1180px; margin: 0 auto; padding: 18px 24px 40px; }
.status { border-radius: 8px; padding: 10px 14px; margin: 0 0 16px; font-weight: 500; border: 1px solid; }
.status.ok { background: #e8f5ee; border-color: #a7d7bd; color: var(--ok); }
.status.warn { background: #fff6e0; border-color: #f0d089; color: var(--warn); }
.status.bad { background: #fdecea; border-color: #f1b2ac; color: var(--bad); }
.cards { display: grid; grid-template-columns: repeat(auto-fill, minmax(170px, 1fr)); gap: 10px; margin-bottom: 16px; }
.card { background: #fff; border: 1px solid var(--line); border-radius: 8px; padding: 10px 14px; }
.card .label { color: var(--muted); font-size: 12px; text-transform: uppercase; letter-spacing: .04em; }
.card .value { font-size: 21px; font-weight: 600; margin-top: 2px; font-variant-numeric: tabular-nums; }
.card .note { color: var(--muted); font-size: 12px; }
section { background: #fff; border: 1px solid var(--line); border-radius: 8px; padding: 6px 20px 16px; margin-bottom: 16px; break-inside: avoid; }
section h2 { font-size: 17px; margin: 12px 0 10px; }
section h3 { font-size: 15px; margin: 14px 0 6px; }
.grid2 { display: grid; grid-template-columns: repeat(auto-fit, minmax(440px, 1fr)); gap: 8px 20px; align-items: start; }
figure { margin: 0 0 8px; }
figcaption { color: var(--muted); font-size: 13px; margin-top: 2px; }
figure.image img { max-width: min(100%, 560px); height: auto; border: 1px solid var(--line); border-radius: 6px; background: #fff; }
.frames { display: grid; grid-template-columns: repeat(auto-fill, minmax(170px, 1fr)); gap: 8px; }
.table-wrap { overflow-x: auto; }
table { border-collapse: collapse; width: auto; min-width: 50%; font-size: 13.5px; font-variant-numeric: tabular-nums; }
th, td { text-align: left; padding: 4px 10px 4px 0; border-bottom: 1px solid #edf0f4; vertical-align: top; }
th { color: var(--muted); font-weight: 600; font-size: 12.5px; border-bottom: 1px solid var(--line); }
td.num, th.num { text-align: right; }
th, td { padding-left: 14px; } th:first-child, td:first-child { padding-left: 0; }
table.sortable th button { font: inherit; color: inherit; background: none; border: 0; padding: 0; cursor: pointer; }
table.sortable th[aria-sort="ascending"] button::after { content: " \25B2"; }
table.sortable th[aria-sort="descending"] button::after { content: " \25BC"; }
td.failed, span.failed { color: var(--bad); font-weight: 600; }
td.ok { color: var(--ok); }
a { color: var(--accent); }
code, pre { font: 12.5px/1.4 ui-monospace, "DejaVu Sans Mono", monospace; }
pre { background: #f3f5f8; padding: 8px 10px; border-radius: 6px; overflow-x: auto; max-height: 320px; }
table.kv { width: auto; min-width: 50%; }
.kv td:first-child { color: var(--muted); white-space: nowrap; width: 1%; padding-right: 18px; }
.missing { color: var(--muted); font-style: italic; }
.vega { min-height: 40px; }
.statement { font-size: 15px; background: #f3f6fb; border-left: 4px solid var(--accent); padding: 8px 12px; margin: 6px 0 10px; }
footer { color: var(--muted); font-size: 12px; text-align: center; padding: 12px; }
@media print { body { background: #fff; } header { background: #fff; color: #000; border-bottom: 2px solid #000; }
  header .sub { color: #333; } section, .card { border-color: #bbb; } main { max-width: none; } .vega-embed summary { display: none; } }
)css";

// Renders every plot with vega-embed (SVG, so that print is sharp), makes tables sortable,
// and records the outcome on <body data-plots="..."> for the browser test.
constexpr const char* kScript = R"js(
(function () {
  function sortTable(table, col, th) {
    var dir = th.getAttribute('aria-sort') === 'ascending' ? 'descending' : 'ascending';
    table.querySelectorAll('th').forEach(function (h) { h.removeAttribute('aria-sort'); });
    th.setAttribute('aria-sort', dir);
    var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows), sign = dir === 'ascending' ? 1 : -1;
    rows.sort(function (a, b) {
      var x = a.cells[col], y = b.cells[col];
      var xs = x && x.dataset.sort, ys = y && y.dataset.sort;
      if (xs !== undefined && ys !== undefined) return sign * (parseFloat(xs) - parseFloat(ys));
      if (xs !== undefined) return -1;
      if (ys !== undefined) return 1;
      return sign * (x ? x.textContent : '').localeCompare(y ? y.textContent : '', undefined, { numeric: true });
    });
    rows.forEach(function (r) { body.appendChild(r); });
  }
  document.querySelectorAll('table.sortable').forEach(function (table) {
    table.querySelectorAll('th').forEach(function (th, col) {
      th.querySelector('button').addEventListener('click', function () { sortTable(table, col, th); });
    });
  });
  var specs = JSON.parse(document.getElementById('grancal-plots').textContent);
  window.grancalViews = {};
  if (typeof vegaEmbed === 'undefined') { document.body.dataset.plots = 'unavailable'; return; }
  var jobs = Object.keys(specs).map(function (id) {
    return vegaEmbed('#plot-' + id, specs[id], { renderer: 'svg', actions: false, tooltip: { theme: 'light' } })
      .then(function (r) { window.grancalViews[id] = r.view; });
  });
  Promise.all(jobs).then(function () { document.body.dataset.plots = 'ready'; },
                         function (e) { document.body.dataset.plots = 'failed'; console.error(e); });
})();
)js";

}  // namespace

std::string Page::render() const {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                    "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  if (refresh_s_ > 0) out += fmt::format("<meta http-equiv=\"refresh\" content=\"{}\">\n", refresh_s_);
  out += "<meta name=\"generator\" content=\"grancal " GRANCAL_VERSION "\">\n";
  out += "<title>" + escape(title_) + "</title>\n<style>" + std::string(kStyle) + "</style>\n";
  const PlotLibrary& lib = plot_library();
  if (lib.available)
    for (std::string_view s : lib.scripts) out += "<script>" + script_safe(s) + "</script>\n";
  out += "</head>\n<body>\n<header><h1>" + escape(title_) + "</h1><div class=\"sub\">" + escape(subtitle_) + "</div></header>\n<main>\n";
  if (!status_text_.empty()) out += "<div class=\"status " + status_kind_ + "\" id=\"status\">" + escape(status_text_) + "</div>\n";
  out += cards_html_ + body_;
  out += "</main>\n<footer>written by grancal " GRANCAL_VERSION " on " + utc_now_text();
  if (lib.available) out += "; plots: " + escape(lib.versions);
  out += "</footer>\n<script type=\"application/json\" id=\"grancal-plots\">" + json_script_safe(plots_.dump()) + "</script>\n";
  out += "<script>" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace grancal::report
