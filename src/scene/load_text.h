#pragma once
/// Internal to the scene library: reading scene text files (encodings, line ends, continuation lines),
/// tokens, strict number parsing, and the counted warnings of the loader.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace penumbra::detail {

/// One logical line of a text file and its 1-based number (the first physical line if continued).
struct TextLine {
  int number = 0;
  std::string text;
};

/// The lines of a text file. A UTF-8 byte-order mark is skipped; UTF-16 text with a byte-order mark is
/// converted to UTF-8 (*converted set); line ends may be LF, CRLF or CR alone, mixed. With
/// `continuation`, a backslash ending a line joins it to the next (OBJ/MTL). Throws InputError if the
/// file cannot be read or holds a NUL byte (binary data), naming that line. `lastLine` gets the number
/// of physical lines.
std::vector<TextLine> readLines(const std::string& path, bool continuation, bool* converted = nullptr,
                                int* lastLine = nullptr);

/// The whole file as bytes, UTF-8 (BOM removed, UTF-16 converted). Throws InputError if unreadable.
std::string readText(const std::string& path);

/// Whitespace-separated tokens up to a '#' that starts a token (a comment).
std::vector<std::string> tokens(const std::string& line);

/// The text after the first token, comment removed, trimmed: names that may contain spaces
/// (`usemtl My material`, `newmtl`, `o`, `g`).
std::string restAfterKeyword(const std::string& line);

enum class NumberError { kNone, kNotANumber, kNotFinite };
/// A whole token as a double: decimal or scientific, an optional sign ('+' allowed). Values beyond the
/// double range and "nan"/"inf" are kNotFinite; anything else that is not entirely a number kNotANumber.
std::optional<double> parseDouble(const std::string& token, NumberError* error);

/// Counted warnings: one per kind, in order of first occurrence.
class WarningSink {
 public:
  /// Records one occurrence of `kind`; the first occurrence fixes the file, line and wording
  /// (`singular` and `plural` name what is counted, `what` says what was done: "faces repeat a vertex",
  /// "the repeats removed").
  void add(const std::string& kind, const std::string& file, int line, const std::string& singular,
           const std::string& plural, const std::string& what, int count = 1);
  /// Replaces the parenthesised detail appended to kind's message (e.g. the largest deviation).
  void setDetail(const std::string& kind, const std::string& detail);
  bool has(const std::string& kind) const { return m_index.count(kind) > 0; }
  /// The warnings, each message "<count> <singular|plural>: <what> (<detail>)"; a kind added with an
  /// empty `singular` has just "<what> (<detail>)".
  std::vector<LoadWarning> finish() const;

 private:
  struct Entry {
    LoadWarning w;
    std::string singular, plural, what, detail;
  };
  std::vector<Entry> m_entries;
  std::map<std::string, size_t> m_index;
};

/// Loads an OBJ file and its MTL libraries (obj_load.cpp): polygons and materials, no cameras, no lights
/// list. Repairs are recorded in `warnings` (errors instead when options.strict).
Scene loadObj(const std::string& path, const LoadOptions& options, WarningSink& warnings);

/// Repairs (or, strict, refuses) one face of a model as the OBJ loader does and appends its polygon(s).
void addModelFace(const std::string& path, int line, std::vector<Vec3> v, int material, const std::string& object,
                  const LoadOptions& options, WarningSink& warnings, std::vector<Polygon>& out);

/// Loads a glTF 2.0 file (.gltf or .glb; gltf_load.cpp, through tinygltf): the triangles of every mesh
/// of the default scene under their node transforms, base colours (× the texture and COLOR_0 averaged over
/// the material's triangles) as reflectances, emissive materials as light sources, perspective cameras.
/// No lights list.
Scene loadGltf(const std::string& path, const LoadOptions& options, WarningSink& warnings);

/// Validates the text of a JSON file (depth, syntax) with errors naming the line.
void checkJsonText(const std::string& path, const std::string& text);
/// Throws InputError at the line where the nesting of `text` first exceeds 32 levels.
void checkJsonDepth(const std::string& path, const std::string& text);
/// 1-based line of byte offset `byte` of `text`.
int lineOfByte(const std::string& text, size_t byte);

}  // namespace penumbra::detail
