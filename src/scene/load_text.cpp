#include "scene/load_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"

namespace penumbra {

std::string LoadWarning::text() const {
  return (line > 0 ? file + ":" + std::to_string(line) : file) + ": warning: " + message;
}

namespace detail {
namespace {

void appendUtf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

/// UTF-16 (big or little endian, after the BOM) to UTF-8; unpaired surrogates become U+FFFD.
std::string utf16ToUtf8(const std::string& bytes, size_t start, bool bigEndian) {
  std::string out;
  auto unit = [&](size_t i) {
    const unsigned a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    return bigEndian ? (a << 8 | b) : (b << 8 | a);
  };
  for (size_t i = start; i + 1 < bytes.size(); i += 2) {
    unsigned u = unit(i);
    if (u >= 0xD800 && u < 0xDC00 && i + 3 < bytes.size()) {
      const unsigned lo = unit(i + 2);
      if (lo >= 0xDC00 && lo < 0xE000) {
        appendUtf8(out, 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00));
        i += 2;
        continue;
      }
    }
    appendUtf8(out, (u >= 0xD800 && u < 0xE000) ? 0xFFFD : u);
  }
  return out;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string decode(const std::string& path, bool* converted) {
  std::string bytes = readBytes(path);
  if (converted) *converted = false;
  if (bytes.size() >= 3 && bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) return bytes.substr(3);
  if (bytes.size() >= 2 && (bytes.compare(0, 2, "\xFE\xFF") == 0 || bytes.compare(0, 2, "\xFF\xFE") == 0)) {
    if (converted) *converted = true;
    return utf16ToUtf8(bytes, 2, bytes[0] == '\xFE');
  }
  return bytes;
}

}  // namespace

std::string readText(const std::string& path) { return decode(path, nullptr); }

std::vector<TextLine> readLines(const std::string& path, bool continuation, bool* converted, int* lastLine) {
  const std::string text = decode(path, converted);
  std::vector<TextLine> lines;
  int number = 1;       // physical line of text[i]
  int logicalStart = 1; // first physical line of the logical line being read
  std::string cur;
  auto endLine = [&]() {
    if (continuation && !cur.empty() && cur.back() == '\\') {
      cur.back() = ' ';
    } else {
      lines.push_back({logicalStart, cur});
      cur.clear();
      logicalStart = number + 1;
    }
    ++number;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      endLine();
    } else if (c == '\r') {
      if (i + 1 < text.size() && text[i + 1] == '\n') ++i;  // CRLF
      endLine();
    } else if (c == '\0') {
      throw InputError(path, number, "NUL byte: this is not a text file (or an unsupported encoding)");
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) lines.push_back({logicalStart, cur});
  if (lastLine) *lastLine = text.empty() ? 0 : (text.back() == '\n' || text.back() == '\r' ? number - 1 : number);
  return lines;
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  size_t i = 0;
  const size_t n = line.size();
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; };
  while (i < n) {
    while (i < n && space(line[i])) ++i;
    if (i >= n || line[i] == '#') break;
    size_t j = i;
    while (j < n && !space(line[j])) ++j;
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string restAfterKeyword(const std::string& line) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; };
  size_t i = 0;
  while (i < line.size() && space(line[i])) ++i;
  while (i < line.size() && !space(line[i])) ++i;  // the keyword
  while (i < line.size() && space(line[i])) ++i;
  size_t end = line.find('#', i);
  if (end == std::string::npos) end = line.size();
  while (end > i && space(line[end - 1])) --end;
  return line.substr(i, end - i);
}

std::optional<double> parseDouble(const std::string& token, NumberError* error) {
  *error = NumberError::kNone;
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no '+'
  if (begin == end || *begin == '+') {
    *error = NumberError::kNotANumber;
    return std::nullopt;
  }
  double v = 0;
  const std::from_chars_result r = std::from_chars(begin, end, v);
  if (r.ec == std::errc::invalid_argument || r.ptr != end) {
    *error = NumberError::kNotANumber;
    return std::nullopt;
  }
  if (r.ec == std::errc::result_out_of_range) {
    // Underflow to zero is harmless; overflow is not a usable number.
    const std::string digits(begin, end);
    if (std::fabs(std::strtod(digits.c_str(), nullptr)) < 1) return 0.0;
    *error = NumberError::kNotFinite;
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    *error = NumberError::kNotFinite;
    return std::nullopt;
  }
  return v;
}

void WarningSink::add(const std::string& kind, const std::string& file, int line, const std::string& singular,
                      const std::string& plural, const std::string& what, int count) {
  auto it = m_index.find(kind);
  if (it == m_index.end()) {
    Entry e;
    e.w.kind = kind;
    e.w.file = file;
    e.w.line = line;
    e.singular = singular;
    e.plural = plural;
    e.what = what;
    m_index[kind] = m_entries.size();
    m_entries.push_back(e);
    it = m_index.find(kind);
  }
  m_entries[it->second].w.count += count;
}

void WarningSink::setDetail(const std::string& kind, const std::string& detail) {
  auto it = m_index.find(kind);
  if (it != m_index.end()) m_entries[it->second].detail = detail;
}

std::vector<LoadWarning> WarningSink::finish() const {
  std::vector<LoadWarning> out;
  for (const Entry& e : m_entries) {
    LoadWarning w = e.w;
    w.message = e.singular.empty() ? e.what
                                   : std::to_string(w.count) + " " + (w.count == 1 ? e.singular : e.plural) +
                                         (e.what.empty() ? "" : ": " + e.what);
    if (!e.detail.empty()) w.message += " (" + e.detail + ")";
    out.push_back(w);
  }
  return out;
}

constexpr int kMaxJsonDepth = 32;

void checkJsonDepth(const std::string& path, const std::string& text) {
  int depth = 0, line = 1;
  bool inString = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth)
        throw InputError(path, line, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
}

int lineOfByte(const std::string& text, size_t byte) {
  int line = 1;
  for (size_t i = 0; i < std::min(byte, text.size()); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

void checkJsonText(const std::string& path, const std::string& text) {
  checkJsonDepth(path, text);
  try {
    const nlohmann::json parsed = nlohmann::json::parse(text);
    (void)parsed;
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    size_t pos = what.find("syntax error");
    throw InputError(path, lineOfByte(text, e.byte > 0 ? e.byte - 1 : 0),
                     "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace detail
}  // namespace penumbra
