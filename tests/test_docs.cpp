// The documentation's links: every relative link of the README and of the other Markdown
// files names a file that exists and, with #anchor, a heading (or <a id>) of that file, as
// GitHub renders them. Long documents moved between files break such links silently.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Decodes one UTF-8 code point at s[i], advancing i (invalid bytes count as themselves).
char32_t next_code_point(const std::string& s, std::size_t& i) {
  const unsigned char c = static_cast<unsigned char>(s[i++]);
  int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
  char32_t cp = extra == 3 ? c & 0x07 : extra == 2 ? c & 0x0F : extra == 1 ? c & 0x1F : c;
  while (extra-- > 0 && i < s.size()) cp = (cp << 6) | (static_cast<unsigned char>(s[i++]) & 0x3F);
  return cp;
}

// GitHub drops what is not a letter, mark, number, '-' or '_'; of the non-ASCII characters
// these documents use, that is punctuation and symbols (dashes, ×, ±, arrows, ≤), not
// superscript digits or Greek letters.
bool github_drops(char32_t cp) {
  if (cp < 0x80) return !(std::isalnum(static_cast<int>(cp)) || cp == '-' || cp == '_' || cp == ' ');
  if (cp == 0xB2 || cp == 0xB3 || cp == 0xB9) return false;      // ² ³ ¹
  if (cp <= 0xBF || cp == 0xD7 || cp == 0xF7) return true;       // Latin-1 punctuation, ×, ÷
  if (cp >= 0x2000 && cp <= 0x206F) return true;                 // general punctuation: — – … ’
  return (cp >= 0x2190 && cp <= 0x22FF) || (cp >= 0x2500 && cp <= 0x27FF);  // arrows, maths, boxes
}

std::string github_anchor(const std::string& heading) {
  std::string out;
  for (std::size_t i = 0; i < heading.size();) {
    const std::size_t start = i;
    const char32_t cp = next_code_point(heading, i);
    if (github_drops(cp)) continue;
    if (cp == ' ') out += '-';
    else if (cp < 0x80) out += static_cast<char>(std::tolower(static_cast<int>(cp)));
    else out += heading.substr(start, i - start);
  }
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The file's lines outside fenced code blocks.
std::vector<std::string> lines_outside_fences(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  bool fenced = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) fenced = !fenced;
    else if (!fenced) lines.push_back(line);
  }
  return lines;
}

std::set<std::string> anchors_of(const std::string& text) {
  std::set<std::string> anchors;
  static const std::regex heading("^#{1,6} +(.*)$"), html_id("<a id=\"([^\"]+)\">");
  std::map<std::string, int> seen;  // GitHub numbers repeated headings: name, name-1, ...
  for (const std::string& line : lines_outside_fences(text)) {
    std::smatch m;
    if (std::regex_match(line, m, heading)) {
      const std::string a = github_anchor(m[1].str());
      const int n = seen[a]++;
      anchors.insert(n == 0 ? a : a + "-" + std::to_string(n));
    }
    for (auto it = std::sregex_iterator(line.begin(), line.end(), html_id); it != std::sregex_iterator(); ++it)
      anchors.insert((*it)[1].str());
  }
  return anchors;
}

// Every broken relative link of the Markdown file `file`, one message each.
std::vector<std::string> broken_links(const fs::path& file) {
  std::vector<std::string> broken;
  const std::string text = read_text(file);
  std::map<std::string, std::set<std::string>> anchors_by_file;  // each linked file parsed once
  static const std::regex link("\\]\\(([^)\\s]+)\\)"), inline_code("`[^`]*`");
  for (const std::string& raw : lines_outside_fences(text)) {
    const std::string line = std::regex_replace(raw, inline_code, "");
    for (auto it = std::sregex_iterator(line.begin(), line.end(), link); it != std::sregex_iterator(); ++it) {
      const std::string target = (*it)[1].str();
      if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 || target.rfind("mailto:", 0) == 0)
        continue;
      const std::size_t hash = target.find('#');
      const std::string path = target.substr(0, hash);
      const fs::path resolved = path.empty() ? file : file.parent_path() / path;
      if (!fs::exists(resolved)) {
        broken.push_back(file.string() + ": no file " + target);
        continue;
      }
      if (hash == std::string::npos) continue;
      const std::string anchor = target.substr(hash + 1);
      const std::string key = fs::weakly_canonical(resolved).string();
      if (!anchors_by_file.count(key)) anchors_by_file[key] = anchors_of(read_text(resolved));
      if (!anchors_by_file[key].count(anchor)) broken.push_back(file.string() + ": no anchor " + target);
    }
  }
  return broken;
}

std::vector<fs::path> markdown_files() {
  std::vector<fs::path> files;
  const fs::path root(NLOS_SOURCE_DIR);
  for (const char* folder : {"", "docs", "host", "shaders", "assets", "engine", "tools", "tests"}) {
    const fs::path dir = root / folder;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".md") files.push_back(entry.path());
  }
  return files;
}

}  // namespace

TEST(Docs, AnchorsFollowGithubsRule) {
  EXPECT_EQ(github_anchor("Scenes beyond the paper's"), "scenes-beyond-the-papers");
  EXPECT_EQ(github_anchor("What the engine does, in order"), "what-the-engine-does-in-order");
  EXPECT_EQ(github_anchor("`nlos reconstruct`"), "nlos-reconstruct");
  EXPECT_EQ(github_anchor("nlos — confocal NLOS"), "nlos--confocal-nlos");
  EXPECT_EQ(github_anchor("Other captures (the eighth and ninth hold-out sets)"),
            "other-captures-the-eighth-and-ninth-hold-out-sets");
  EXPECT_EQ(github_anchor("t² and t⁴ × 2"), "t²-and-t⁴--2");
}

TEST(Docs, ABrokenLinkIsFound) {
  const fs::path dir = fs::temp_directory_path() / "nlos-docs-test";
  fs::create_directories(dir);
  std::ofstream(dir / "other.md") << "# Present heading\n";
  std::ofstream(dir / "page.md") << "# Page\n\n[fine](#page) [fine](other.md#present-heading) [gone](#absent)\n"
                                    "[gone](other.md#absent) [gone](missing.md)\n```\n[in code](#not-checked)\n```\n";
  const auto broken = broken_links(dir / "page.md");
  ASSERT_EQ(broken.size(), 3u);
  EXPECT_NE(broken[0].find("no anchor #absent"), std::string::npos) << broken[0];
  EXPECT_NE(broken[1].find("no anchor other.md#absent"), std::string::npos) << broken[1];
  EXPECT_NE(broken[2].find("no file missing.md"), std::string::npos) << broken[2];
}

TEST(Docs, EveryRelativeLinkResolves) {
  const auto files = markdown_files();
  ASSERT_GE(files.size(), 2u) << "README.md and docs/ expected";
  for (const auto& file : files)
    for (const std::string& message : broken_links(file)) ADD_FAILURE() << message;
}
