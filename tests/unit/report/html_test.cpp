#include "grancal/report/html.hpp"

#include <gtest/gtest.h>

#include "unit/report/test_util.hpp"

namespace grancal::report {
namespace {

TEST(Base64, MatchesTheRfc4648TestVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(Escape, ReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  EXPECT_EQ(escape("plain 1.5 deg"), "plain 1.5 deg");
}

TEST(ScriptSafe, NeitherScriptEndNorCommentOpenerSurvives) {
  EXPECT_EQ(script_safe("a</SCRIPT>b<!--c<d"), "a\\x3c/SCRIPT>b\\x3c!--c<d");
  EXPECT_EQ(script_safe("x</scrip"), "x</scrip");  // too short to close the tag
  const std::string j = json_script_safe(R"({"t":"</script><b>"})");
  EXPECT_EQ(j.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(j)["t"], "</script><b>");
}

TEST(PngDataUri, EncodesPngFilesOnly) {
  test::ScratchDir d("png");
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "rest";
  EXPECT_EQ(png_data_uri(d.write("a.png", png)).value(), "data:image/png;base64," + base64(png));
  EXPECT_FALSE(png_data_uri(d.write("b.png", "GIF89a")).has_value());
  EXPECT_FALSE(png_data_uri(d.path() / "missing.png").has_value());
}

TEST(Table, SortableTablesCarryNumericSortKeys) {
  Table t({"run", "angle"}, "runs", true);
  t.add({text_cell("a<b"), number_cell(41.25)});
  t.add({text_cell("c"), number_cell(std::nan(""))});
  const std::string h = t.html();
  EXPECT_NE(h.find("class=\"sortable\""), std::string::npos);
  EXPECT_NE(h.find("data-sort=\"41.25\""), std::string::npos);
  EXPECT_NE(h.find("a&lt;b"), std::string::npos);
  EXPECT_NE(h.find(">-</td>"), std::string::npos);  // NaN shows as "-", without a sort key
  EXPECT_EQ(t.rows(), 2u);
}

TEST(Page, IsOneFileWithItsPlotSpecsAndNoExternalReference) {
  Page p("Run <x>", "sub");
  p.set_status("ok", "Finished");
  p.add_section("A", p.plot("one", {{"mark", "point"}, {"data", {{"values", {{{"label", "</script>"}}}}}}}));
  p.set_refresh(7);
  const std::string h = p.render();
  EXPECT_NE(h.find("<title>Run &lt;x&gt;</title>"), std::string::npos);
  EXPECT_NE(h.find("<meta http-equiv=\"refresh\" content=\"7\">"), std::string::npos);
  EXPECT_NE(h.find("id=\"plot-one\""), std::string::npos);
  const nlohmann::json plots = test::plots_of(h);
  ASSERT_TRUE(plots.is_object());
  EXPECT_EQ(plots["one"]["data"]["values"][0]["label"], "</script>");
  std::string outside_scripts;  // the markup and styles, without the inlined library
  for (std::size_t at = 0; at < h.size();) {
    const auto open = h.find("<script", at);
    outside_scripts += h.substr(at, open == std::string::npos ? std::string::npos : open - at);
    if (open == std::string::npos) break;
    at = h.find("</script>", open) + 9;
  }
  for (const char* external : {"src=\"http", "href=\"http", "<link ", "@import", "url(http", "src=\"//"})
    EXPECT_EQ(outside_scripts.find(external), std::string::npos) << external;
  EXPECT_EQ(h.find("<script src"), std::string::npos);
}

}  // namespace
}  // namespace grancal::report
