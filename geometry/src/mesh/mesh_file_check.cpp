// check_declared_sizes: header counts against the file's size. The smallest possible encoding
// of an element bounds its bytes from below (an ASCII OFF vertex "0 0 0\n" is 6 bytes, a face
// at least 2; a PLY element at least 1 byte per property, ASCII or binary; a binary STL
// triangle exactly 50), so a header that promises more than the file can hold is refused
// before anything is allocated.
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "internal/mesh_file_check.hpp"
#include "strata/geometry/error.hpp"

namespace strata::detail {
namespace {

constexpr std::size_t kHeaderBytes = 1 << 16;  // headers are short; counts come in the first lines

std::string head_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string s(kHeaderBytes, '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

bool to_count(const std::string& token, unsigned long long& out) {
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

[[noreturn]] void too_big(const std::string& path, const std::string& what, unsigned long long need,
                          std::uintmax_t size) {
  throw Error("mesh file '" + path + "': the header declares " + what + ", which needs at least " +
              std::to_string(need) + " bytes, but the file has " + std::to_string(size) +
              " (truncated file or wrong header)");
}

// Saturating a * b + c, so that absurd counts cannot wrap around to small numbers.
unsigned long long mul_add(unsigned long long a, unsigned long long b, unsigned long long c) {
  if (b != 0 && a > (~0ULL - c) / b) return ~0ULL;
  return a * b + c;
}

// CGAL resizes each polygon to the corner count k of its face line "k i1 ... ik" before reading
// the indices, so a face that claims more corners than the file has bytes is refused here: the
// lines after the header and the nv vertex lines are faces (OFF files are written a record a line).
// CGAL 5.5's File_scanner_OFF takes the numbers after a COFF vertex's coordinates as its colour
// and reads three of them when there are 2 or fewer than none (a heap overflow found by fuzzing): a colour must have
// 0, 1, 3 or 4 values. `base` is the count of non-colour numbers of a vertex line.
void check_off_colour(const std::string& path, const std::string& line, int base, unsigned long long vertex) {
  std::istringstream words(line);
  int n = 0;
  double x;
  while (words >> x) ++n;
  const int colour = n - base;
  if (colour < 0)  // CGAL computes the colour count unsigned and reads far past the line's numbers
    throw Error("mesh file '" + path + "': vertex " + std::to_string(vertex) + " has " + std::to_string(n) +
                " numbers, fewer than the " + std::to_string(base) + " its coordinates need");
  if (colour == 2 || colour > 4)
    throw Error("mesh file '" + path + "': vertex " + std::to_string(vertex) + " has " + std::to_string(colour) +
                " colour values (COFF expects 0, 1, 3 or 4)");
}

void check_off_corners(const std::string& path, unsigned long long nv, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int header = 0;  // content lines seen of the header: keyword (optional) and counts
  int colour_base = -1;  // numbers before a vertex's colour, -1 unless the keyword has C
  unsigned long long vertices = 0, face = 0;
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (header < 2) {  // "OFF" (possibly with the counts on its line), then the counts
      const bool keyword = first.size() >= 3 && first.compare(first.size() - 3, 3, "OFF") == 0;
      const std::string prefix = keyword ? first.substr(0, first.size() - 3) : std::string();
      if (prefix.find('C') != std::string::npos && prefix.find('n') == std::string::npos)
        colour_base = 3 + (prefix.find('4') != std::string::npos) + 3 * (prefix.find('N') != std::string::npos) +
                      2 * (prefix.find("ST") != std::string::npos);
      std::string more;
      header = keyword && !(words >> more) ? 1 : 2;
      continue;
    }
    if (vertices < nv) {
      if (colour_base >= 0) check_off_colour(path, line, colour_base, vertices);
      ++vertices;
      continue;
    }
    unsigned long long k = 0;
    if (to_count(first, k) && k > size)
      throw Error("mesh file '" + path + "': face " + std::to_string(face) + " declares " + std::to_string(k) +
                  " corners, more than the file's " + std::to_string(size) + " bytes (corrupt file)");
    ++face;
  }
}

void check_off(const std::string& path, const std::string& head, std::uintmax_t size) {
  // Tokens of the header, comments (# to end of line) removed.
  std::istringstream in(head);
  std::vector<std::string> tokens;
  std::string line;
  while (tokens.size() < 8 && std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string w;
    while (tokens.size() < 8 && words >> w) tokens.push_back(w);
  }
  std::size_t i = 0;
  if (i < tokens.size() && tokens[i].size() >= 3 && tokens[i].compare(tokens[i].size() - 3, 3, "OFF") == 0) {
    const bool dimension = tokens[i].find('n') != std::string::npos;  // nOFF: a dimension follows
    ++i;
    if (i < tokens.size() && tokens[i] == "BINARY") return;  // binary counts: CGAL reads them; not checked here
    if (dimension) ++i;
  }
  unsigned long long nv = 0, nf = 0;
  if (i + 1 >= tokens.size() || !to_count(tokens[i], nv) || !to_count(tokens[i + 1], nf)) return;  // CGAL reports it
  const unsigned long long need = mul_add(nv, 6, mul_add(nf, 2, 0));
  if (need > size + 8)
    too_big(path, std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces", need, size);
  check_off_corners(path, nv, size);
}

struct PlyProperty {
  int size = 0;        // bytes of a scalar, or of a list's items
  int count_size = 0;  // bytes of a list's count; 0 for a scalar
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

[[noreturn]] void list_too_long(const std::string& path, const PlyElement& e, unsigned long long i,
                                unsigned long long k) {
  throw Error("mesh file '" + path + "': '" + e.name + "' element " + std::to_string(i) + " has a list of " +
              std::to_string(k) + " items, more than the rest of the file holds (corrupt file)");
}

// CGAL resizes each list (a face's vertex indices) to the count it reads before reading the
// items, so a count beyond the end of the file is refused here, walking the body element by element.
void check_ply_lists(const std::string& path, const std::vector<PlyElement>& elements, const std::string& format,
                     std::streamoff body, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(body);
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  for (const PlyElement& e : elements) {
    bool lists = false;
    for (const auto& p : e.properties) lists |= p.count_size > 0;
    if (!lists) {  // fixed size records: skip them at once
      if (ascii) {
        std::string token;
        for (unsigned long long i = 0; i < e.count * e.properties.size() && in >> token; ++i) {
        }
      } else {
        unsigned long long stride = 0;
        for (const auto& p : e.properties) stride += p.size;
        in.seekg(static_cast<std::streamoff>(std::min<unsigned long long>(mul_add(stride, e.count, 0), size)),
                 std::ios::cur);
      }
      if (!in) return;  // truncated: CGAL reports it
      continue;
    }
    for (unsigned long long i = 0; i < e.count; ++i)
      for (const auto& p : e.properties) {
        if (ascii) {
          std::string token;
          if (!(in >> token)) return;
          if (p.count_size == 0) continue;
          unsigned long long k = 0;
          if (!to_count(token, k)) return;
          if (k > size) list_too_long(path, e, i, k);
          for (unsigned long long j = 0; j < k && in >> token; ++j) {
          }
        } else {
          if (p.count_size == 0) {
            in.seekg(p.size, std::ios::cur);
          } else {
            unsigned char b[8] = {};
            if (!in.read(reinterpret_cast<char*>(b), p.count_size)) return;
            unsigned long long k = 0;
            for (int j = 0; j < p.count_size; ++j) k |= static_cast<unsigned long long>(b[big ? p.count_size - 1 - j : j]) << (8 * j);
            const std::streamoff at = in.tellg();
            if (at < 0 || mul_add(k, p.size, static_cast<unsigned long long>(at)) > size) list_too_long(path, e, i, k);
            in.seekg(static_cast<std::streamoff>(k * p.size), std::ios::cur);
          }
          if (!in) return;
        }
      }
  }
}

void check_ply(const std::string& path, const std::string& head, std::uintmax_t size) {
  std::istringstream in(head);
  std::string line, format, declared;
  std::vector<PlyElement> elements;
  unsigned long long need = 0;
  bool ended = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      words >> format;
    } else if (key == "element") {
      std::string n;
      PlyElement e;
      words >> e.name >> n;
      if (!to_count(n, e.count)) return;  // CGAL reports it
      declared += (declared.empty() ? "" : ", ") + n + " '" + e.name + "' elements";
      elements.push_back(e);
    } else if (key == "property" && elements.empty()) {
      // CGAL 5.5's PLY reader attaches it to elements.back() of an empty vector (found by fuzzing).
      throw Error("mesh file '" + path + "': PLY header has a 'property' line before any 'element' line");
    } else if (key == "property") {
      std::string type;
      words >> type;
      PlyProperty p;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        p.count_size = ply_type_size(count_type);
        p.size = ply_type_size(item_type);
      } else {
        p.size = ply_type_size(type);
      }
      if (p.size == 0 || (type == "list" && p.count_size == 0)) return;  // unknown type: CGAL reports it
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      ended = true;
      break;
    }
  }
  for (const auto& e : elements) need = mul_add(e.count, e.properties.size(), need);  // >= 1 byte a property
  if (need > size) too_big(path, declared, need, size);
  if (!ended) return;
  const std::streamoff body = static_cast<std::streamoff>(in.tellg() < 0 ? head.size() : std::size_t(in.tellg()));
  check_ply_lists(path, elements, format, body, size);
}

void check_stl(const std::string& path, const std::string& head, std::uintmax_t size) {
  // CGAL reads a file as binary STL unless it starts with the word "solid".
  const bool ascii = head.size() >= 6 && head.compare(0, 5, "solid") == 0 &&
                     std::strchr(" \r\n\t", head[5]) != nullptr;
  if (ascii || head.size() < 84) return;
  std::uint32_t n = 0;
  std::memcpy(&n, head.data() + 80, 4);  // little-endian on every platform strata builds on
  const unsigned long long need = mul_add(n, 50, 84);
  if (need > size) too_big(path, std::to_string(n) + " triangles (binary STL)", need, size);
}

}  // namespace

void check_declared_sizes(const std::string& path, const std::string& ext) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error("mesh file '" + path + "': cannot read its size: " + ec.message());
  if (size == 0) throw Error("mesh file '" + path + "' is empty");
  const std::string head = head_of(path);
  if (ext == ".off") check_off(path, head, size);
  else if (ext == ".ply") check_ply(path, head, size);
  else if (ext == ".stl") check_stl(path, head, size);
}

}  // namespace strata::detail
